/* SPDX-License-Identifier: BSD-2-Clause */
/* Memory map of QEMU's mps2-an500 (Cortex-M7): 4 MiB for code at 0 (the
 * vector table sits at 0), 4 MiB of RAM at 0x20000000. One RAM: the stack
 * comes first in it (sections.ld), so an overflow runs off the bottom of RAM
 * and faults instead of corrupting .data/.bss. */
MEMORY
{
  FLASH (rx)  : ORIGIN = 0x00000000, LENGTH = 4M
  RAM   (rwx) : ORIGIN = 0x20000000, LENGTH = 4M
}
REGION_ALIAS("STACK_RAM", RAM);

__part_ram_bytes = LENGTH(RAM);
__part_flash_bytes = LENGTH(FLASH);

INCLUDE sections.ld
