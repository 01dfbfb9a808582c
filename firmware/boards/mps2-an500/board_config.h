/* SPDX-License-Identifier: BSD-2-Clause */
/* QEMU mps2-an500: a Cortex-M7 with a double-precision FPU on an FPGA board
 * model; console and exit through semihosting. */
#pragma once

/* The QEMU machine that runs the image (cross/qemu-run.sh reads it). */
#define BOARD_QEMU_MACHINE "mps2-an500"
/* External interrupts in the vector table: none used (SysTick is a system
 * exception), so none listed. */
#define BOARD_EXTERNAL_INTERRUPTS 0
/* SysTick on the 25 MHz processor clock, which QEMU derives from its virtual
 * clock; with -icount shift=3 that clock advances 8 ns per instruction, so one
 * tick is exactly 5 instructions (checked by firmware_selftest). */
#define BOARD_INSTRUCTIONS_PER_TICK_NUM 5
#define BOARD_INSTRUCTIONS_PER_TICK_DEN 1
