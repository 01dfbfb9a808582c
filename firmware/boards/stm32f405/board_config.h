/* SPDX-License-Identifier: BSD-2-Clause */
/* STM32F405RG (Cortex-M4F, single-precision FPU), run in QEMU as the
 * netduinoplus2 board; console on USART1, exit through semihosting. */
#pragma once

/* The QEMU machine that runs the image (cross/qemu-run.sh reads it). */
#define BOARD_QEMU_MACHINE "netduinoplus2"
/* The part's 82 external interrupts (RM0090's vector table of the
 * STM32F405xx: WWDG .. FPU); none is enabled, each points at the handler
 * that reports an unexpected exception. */
#define BOARD_EXTERNAL_INTERRUPTS 82
/* SysTick on the processor clock. QEMU clocks the netduinoplus2's core at
 * 168 MHz whatever RCC says, from its virtual clock, which -icount shift=3
 * advances 8 ns per instruction: 1.344 ticks per instruction, i.e. 125
 * instructions per 168 ticks (checked by firmware_selftest). */
#define BOARD_INSTRUCTIONS_PER_TICK_NUM 125
#define BOARD_INSTRUCTIONS_PER_TICK_DEN 168
