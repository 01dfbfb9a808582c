/* SPDX-License-Identifier: BSD-2-Clause */
/* Boot code for QEMU mps2-an500 (Cortex-M7, double-precision FPU): the vector
 * table and Reset_Handler. Written in C because C++ may not call main. */
#include <stdint.h>

#include "memory_map.h"
#include "semihost.h"

int main(void);
void __libc_init_array(void);
void SysTick_Handler(void); /* board.cpp: counts SysTick wraps */

/* __libc_init_array calls _init, which crti.o would provide; the images link
 * with -nostartfiles and run constructors from .init_array alone. */
void _init(void) {}

/* Static destructors never run: the image ends in Reset_Handler, not through
 * exit(). So the compiler's registrations are dropped here, rather than kept
 * in newlib's exit-handler tables; __dso_handle would come from crtbegin.o. */
void* __dso_handle;
int __cxa_atexit(void (*destructor)(void*), void* object, void* dso) {
  (void)destructor;
  (void)object;
  (void)dso;
  return 0;
}

__attribute__((noreturn)) void Reset_Handler(void) {
  /* CPACR (0xE000ED88) bits 20-23: full access to CP10 and CP11, the FPU.
   * Nothing before this point may execute an FP instruction; the barriers make
   * the new access rights visible to the instructions that follow. */
  volatile uint32_t* const cpacr = (volatile uint32_t*)0xE000ED88u;
  *cpacr |= 0xFu << 20;
  __asm__ volatile("dsb\n\tisb" ::: "memory");

  const uint32_t* src = __data_load;
  for (uint32_t* dst = __data_start; dst < __data_end;) {
    *dst++ = *src++;
  }
  for (uint32_t* p = __bss_start; p < __bss_end; ++p) {
    *p = 0;
  }
  stack_paint_below_sp();

  __libc_init_array();
  semihost_exit(main());
}

/* Any other exception is a bug (3 = HardFault, e.g. a stack overflow off the
 * bottom of RAM): report its number on stderr and end the run as a failure. */
__attribute__((noreturn, used)) static void report_unexpected_exception(uint32_t ipsr) {
  static char text[] = "FAIL: unexpected exception ..\n";
  text[27] = (char)('0' + ipsr / 10 % 10);
  text[28] = (char)('0' + ipsr % 10);
  semihost_call(kSemihostWrite0, text);
  semihost_exit(1);
}

/* The stack may be what failed, so the report runs on a fresh one. */
__attribute__((naked, noreturn)) static void Unexpected_Handler(void) {
  __asm__ volatile(
      "ldr r0, =__stack_top\n\t"
      "msr msp, r0\n\t"
      "mrs r0, ipsr\n\t"
      "b report_unexpected_exception");
}

/* Entry 0 is the initial stack pointer, the others are handlers (ARMv7-M). */
typedef union {
  void (*handler)(void);
  uint32_t* stack_top;
} Vector;

__attribute__((section(".isr_vector"), used)) static const Vector vector_table[16] = {
    {.stack_top = __stack_top},
    {.handler = Reset_Handler},
    {.handler = Unexpected_Handler}, /* NMI */
    {.handler = Unexpected_Handler}, /* HardFault */
    {.handler = Unexpected_Handler}, /* MemManage */
    {.handler = Unexpected_Handler}, /* BusFault */
    {.handler = Unexpected_Handler}, /* UsageFault */
    {0},
    {0},
    {0},
    {0},
    {.handler = Unexpected_Handler}, /* SVCall */
    {.handler = Unexpected_Handler}, /* DebugMonitor */
    {0},
    {.handler = Unexpected_Handler}, /* PendSV */
    {.handler = SysTick_Handler},
};
