/* SPDX-License-Identifier: BSD-2-Clause */
/* Boot code of every board: the vector table and Reset_Handler, around the
 * board's own set-up and exit (board_port.h). Written in C because C++ may
 * not call main. */
#include <stdint.h>

#include "board_port.h"
#include "memory_map.h"

/* The QEMU machine of the board, in a section that is not loaded:
 * cross/qemu-run.sh reads it to start the right machine. */
__asm__(".pushsection .qemu_machine,\"\",%progbits\n\t.asciz \"" BOARD_QEMU_MACHINE "\"\n\t.popsection");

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
#ifdef __ARM_FP /* compiled for a hardware FPU (-mfpu=..., -mfloat-abi=hard) */
  /* CPACR (0xE000ED88) bits 20-23: full access to CP10 and CP11, the FPU.
   * Nothing before this point may execute an FP instruction; the barriers make
   * the new access rights visible to the instructions that follow. */
  volatile uint32_t* const cpacr = (volatile uint32_t*)0xE000ED88u;
  *cpacr |= 0xFu << 20;
  __asm__ volatile("dsb\n\tisb" ::: "memory");
#endif

  const uint32_t* src = __data_load;
  for (uint32_t* dst = __data_start; dst < __data_end;) {
    *dst++ = *src++;
  }
  for (uint32_t* p = __bss_start; p < __bss_end; ++p) {
    *p = 0;
  }
  stack_paint_below_sp();

  board_port_init();
  __libc_init_array();
  board_port_exit(main());
}

/* Any other exception is a bug (3 = HardFault, e.g. a stack overflow off the
 * bottom of the stack's region; 16 + n = external interrupt n): report its
 * number on the console and end the run as a failure. */
__attribute__((noreturn, used)) static void report_unexpected_exception(uint32_t ipsr) {
  static char text[] = "FAIL: unexpected exception ...\n";
  text[27] = (char)('0' + ipsr / 100 % 10);
  text[28] = (char)('0' + ipsr / 10 % 10);
  text[29] = (char)('0' + ipsr % 10);
  board_port_write(text, sizeof text - 1);
  board_port_exit(1);
}

/* The stack may be what failed, so the report runs on a fresh one. */
__attribute__((naked, noreturn)) static void Unexpected_Handler(void) {
  __asm__ volatile(
      "ldr r0, =__stack_top\n\t"
      "msr msp, r0\n\t"
      "mrs r0, ipsr\n\t"
      "b report_unexpected_exception");
}

/* Entry 0 is the initial stack pointer, the others are handlers (ARMv7-M):
 * 15 system exceptions, then the board's external interrupts. */
typedef union {
  void (*handler)(void);
  uint32_t* stack_top;
} Vector;

enum { kSystemVectors = 16, kVectors = kSystemVectors + BOARD_EXTERNAL_INTERRUPTS };

/* __extension__: GCC's range designator fills the external interrupts. */
__extension__ __attribute__((section(".isr_vector"), used)) static const Vector vector_table[kVectors] = {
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
#if BOARD_EXTERNAL_INTERRUPTS > 0
    [kSystemVectors... kVectors - 1] = {.handler = Unexpected_Handler},
#endif
};
