/* SPDX-License-Identifier: BSD-2-Clause */
/* Symbols of the linker scripts (sections.ld, boards/<board>/board.ld) and the stack paint, shared by startup.c (C) and
 * board.cpp (C++). */
#pragma once
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif
extern uint32_t __data_start[], __data_end[];
extern const uint32_t __data_load[];
extern uint32_t __bss_start[], __bss_end[];
extern uint32_t __stack_bottom[], __stack_top[];
/* Absolute symbols (--defsym): their addresses are the values, in bytes. */
extern const char __ram_budget[], __flash_used[], __part_ram_bytes[], __part_flash_bytes[];
#ifdef __cplusplus
}
#endif

/* Not a repeated byte, so it is unlikely to occur in live data. */
static const uint32_t kStackPaint = 0x5A11C0DEu;

/* Fills the stack from its bottom up to the current stack pointer with
 * kStackPaint. The stores are volatile so the compiler cannot turn the loop
 * into a memset call, whose own frame would lie in the painted area. */
static inline void stack_paint_below_sp(void) {
  uint32_t* sp;
  __asm__ volatile("mov %0, sp" : "=r"(sp));
  for (volatile uint32_t* p = __stack_bottom; p < sp; ++p) {
    *p = kStackPaint;
  }
}
