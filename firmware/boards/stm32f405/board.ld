/* SPDX-License-Identifier: BSD-2-Clause */
/* Memory map of the STM32F405RG (RM0090, section 2.3, "Memory map"; the
 * datasheet DS8626's memory map): 1 MiB of flash at 0x08000000 (aliased at 0
 * when BOOT0 is low, so the core fetches the vector table from flash),
 * 128 KiB of SRAM at 0x20000000 (SRAM1 112 KiB + SRAM2 16 KiB, one contiguous range) and 64 KiB
 * of core-coupled memory (CCM) at 0x10000000.
 *
 * What goes where, and why:
 *  - code, constants and .data's initial values: flash;
 *  - the stack, then .data and .bss (the solvers' and controllers' static
 *    workspaces): SRAM. DMA reaches SRAM (a UART transmit buffer must live
 *    there), and the stack at its bottom makes an overflow run below
 *    0x20000000, a reserved range on the part and unmapped in QEMU, where it
 *    faults instead of corrupting data;
 *  - CCM: the output section .ccm, for CPU-only data an image places there
 *    with __attribute__((section(".ccm"))) (zero-initialised by nobody: the
 *    owner initialises it). Only the CPU reaches CCM, on the D-bus: no DMA, no
 *    instruction fetch, and no contention with DMA traffic in SRAM, so it
 *    suits a stack or a solver's workspace. This project's images leave it
 *    empty because QEMU's netduinoplus2 has no CCM (its SRAM is one 192 KiB
 *    block at 0x20000000; `info mtree` in QEMU's monitor). On the part,
 *    REGION_ALIAS("STACK_RAM", CCM) below moves the stack there and frees
 *    SRAM for data (docs/embedded.md).
 * The lengths are the part's: the link fails if an image does not fit. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x08000000, LENGTH = 1024K
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 128K
  CCM   (rw)  : ORIGIN = 0x10000000, LENGTH = 64K
}
REGION_ALIAS("STACK_RAM", RAM);

__part_ram_bytes = LENGTH(RAM) + LENGTH(CCM);
__part_flash_bytes = LENGTH(FLASH);

SECTIONS
{
  .ccm (NOLOAD) : { *(.ccm .ccm.*) } > CCM
}

INCLUDE sections.ld
