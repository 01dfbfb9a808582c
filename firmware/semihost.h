/* SPDX-License-Identifier: BSD-2-Clause */
/* ARM semihosting (Thumb: BKPT 0xAB), the channel through which an image in
 * QEMU ends the run with an exit status (every board) and writes its output
 * (mps2-an500). On a part with no debugger attached BKPT faults: only the
 * boards' port.c use it. */
#pragma once
#include <stdint.h>

enum {
  kSemihostOpen = 0x01,         /* arg: {name, mode, name length}; returns a handle */
  kSemihostWrite = 0x05,        /* arg: {handle, data, length} */
  kSemihostExitExtended = 0x20, /* arg: uint32_t[2] = {reason, status} */
  kSemihostApplicationExit = 0x20026 /* reason ADP_Stopped_ApplicationExit */
};

static inline uint32_t semihost_call(uint32_t op, const void* arg) {
  uint32_t result;
  __asm__ volatile(
      "mov r0, %1\n\t"
      "mov r1, %2\n\t"
      "bkpt 0xab\n\t"
      "mov %0, r0"
      : "=r"(result)
      : "r"(op), "r"(arg)
      : "r0", "r1", "memory");
  return result;
}

/* Ends the QEMU process with `status` as its exit status. */
__attribute__((noreturn)) static inline void semihost_exit(int status) {
  const uint32_t block[2] = {kSemihostApplicationExit, (uint32_t)status};
  semihost_call(kSemihostExitExtended, block);
  for (;;) {
  }
}
