# SPDX-License-Identifier: BSD-2-Clause
# The board's build settings, read by firmware/CMakeLists.txt.
# Console over semihosting: newlib's rdimon syscalls, as QEMU's semihosting
# expects them.
set(board_specs --specs=rdimon.specs)
# The code region of board.ld: what an image without a budget may fill.
set(board_flash_bytes 4194304)
# The flash budgets below are measured on this board's code.
set(board_has_flash_budgets TRUE)
# The RAM region of board.ld that holds .data and .bss, bytes.
set(board_ram_bytes 4194304)
