# SPDX-License-Identifier: BSD-2-Clause
# The board's build settings, read by firmware/CMakeLists.txt.
# Console on USART1: newlib's stubs (nosys), so that no semihosting call but
# the exit (port.c) is linked.
set(board_specs --specs=nosys.specs)
# The part's flash (board.ld): what an image may fill.
set(board_flash_bytes 1048576)
# The M4F's code differs from the M7's (double in software): the images may
# fill the part's flash, which the link checks (board.ld).
set(board_has_flash_budgets FALSE)
# The SRAM region of board.ld that holds .data and .bss, bytes (CCM apart).
set(board_ram_bytes 131072)
# The CCM region of board.ld, bytes.
set(board_ccm_bytes 65536)
