/* SPDX-License-Identifier: BSD-2-Clause */
/* What each board provides (boards/<board>/port.c and board_config.h) to the
 * startup code and board support shared by all boards (startup.c, board.cpp).
 * A new board is a folder with these two files and its board.ld. */
#pragma once
#include <stddef.h>

#include "board_config.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Clocks and console, after .data and .bss are set up, before constructors. */
void board_port_init(void);
/* Writes `length` bytes to the console, returning when they are handed over. */
void board_port_write(const char* text, size_t length);
/* Ends the run with `status` (0: success). In QEMU this is the one use of
 * semihosting that every board keeps: it makes QEMU exit with the status. */
__attribute__((noreturn)) void board_port_exit(int status);

#ifdef __cplusplus
}
#endif
