/* SPDX-License-Identifier: BSD-2-Clause */
/* mps2-an500: QEMU's semihosting carries the console and the exit status. */
#include "board_port.h"

#include <stdint.h>

#include "semihost.h"

/* SYS_WRITE0 would go to QEMU's stderr; a file opened as ":tt" for writing is
 * QEMU's stdout. */
static uint32_t console;

void board_port_init(void) {
  static const char kName[] = ":tt";
  enum { kModeWrite = 4 }; /* fopen mode "w" */
  const uint32_t args[3] = {(uint32_t)kName, kModeWrite, sizeof(kName) - 1};
  console = semihost_call(kSemihostOpen, args);
}

void board_port_write(const char* text, size_t length) {
  const uint32_t args[3] = {console, (uint32_t)text, (uint32_t)length};
  semihost_call(kSemihostWrite, args);
}

void board_port_exit(int status) { semihost_exit(status); }
