/* SPDX-License-Identifier: BSD-2-Clause */
/* The sections of every board (included by boards/<board>/board.ld, which
 * defines the regions FLASH, RAM and STACK_RAM and the part's sizes).
 *
 * firmware/CMakeLists.txt passes __stack_size, __ram_budget and
 * __flash_budget with --defsym; the link fails if stack, .data and .bss
 * together exceed the RAM budget, or the image's flash (everything up to the
 * end of .data's load image) the flash budget, and, through the regions'
 * lengths, if the image does not fit the part. */
ENTRY(Reset_Handler)

SECTIONS
{
  .isr_vector : { KEEP(*(.isr_vector)) } > FLASH

  .text : { *(.text .text.*) } > FLASH
  .rodata : { *(.rodata .rodata.*) } > FLASH

  /* Unwind tables; empty with -fno-exceptions, but newlib expects the bounds. */
  .ARM.extab : { *(.ARM.extab* .gnu.linkonce.armextab.*) } > FLASH
  .ARM.exidx : {
    __exidx_start = .;
    *(.ARM.exidx* .gnu.linkonce.armexidx.*)
    __exidx_end = .;
  } > FLASH

  /* Constructor tables run by newlib's __libc_init_array. */
  .preinit_array : {
    PROVIDE_HIDDEN(__preinit_array_start = .);
    KEEP(*(.preinit_array*))
    PROVIDE_HIDDEN(__preinit_array_end = .);
  } > FLASH
  .init_array : {
    PROVIDE_HIDDEN(__init_array_start = .);
    KEEP(*(SORT(.init_array.*)))
    KEEP(*(.init_array*))
    PROVIDE_HIDDEN(__init_array_end = .);
  } > FLASH
  .fini_array : {
    PROVIDE_HIDDEN(__fini_array_start = .);
    KEEP(*(SORT(.fini_array.*)))
    KEEP(*(.fini_array*))
    PROVIDE_HIDDEN(__fini_array_end = .);
  } > FLASH

  /* Painted at boot; stack_peak_bytes() finds the lowest overwritten word. */
  .stack (NOLOAD) : ALIGN(8) {
    __stack_bottom = .;
    . += __stack_size;
    . = ALIGN(8);
    __stack_top = .;
  } > STACK_RAM

  /* Initial values live in FLASH; Reset_Handler copies them. */
  .data : ALIGN(4) {
    __data_start = .;
    *(.data .data.*)
    . = ALIGN(4);
    __data_end = .;
  } > RAM AT> FLASH
  __data_load = LOADADDR(.data);

  .bss (NOLOAD) : ALIGN(4) {
    __bss_start = .;
    *(.bss .bss.* COMMON)
    . = ALIGN(4);
    __bss_end = .;
  } > RAM

  /* Newlib's names for the end of static data (the start of a heap that is
   * never used: see no_heap.cpp). */
  end = __bss_end;
  __end__ = __bss_end;

  /* Read by board::flash_bytes(): the bytes a programmer writes to flash. */
  __flash_used = __data_load + SIZEOF(.data) - ORIGIN(FLASH);

  ASSERT(__stack_size + (__bss_end - __data_start) <= __ram_budget,
         "RAM budget exceeded: stack + .data + .bss > __ram_budget")
  ASSERT(__flash_used <= __flash_budget,
         "flash budget exceeded: .isr_vector .. .data > __flash_budget")
}
