/* SPDX-License-Identifier: BSD-2-Clause */
/* Prints the storage each C API handle needs, as the README's table: the
 * header's constants, which init checks against sizeof of the C++ objects. */
#include <stdio.h>

#include "sailopt.h"

int main(void) {
  printf("| handle | N | storage constant | bytes |\n|---|--:|---|--:|\n");
  printf("| `sailopt_close_hauled` | %d | `SAILOPT_CLOSE_HAULED_STORAGE_BYTES` | %d |\n", SAILOPT_CLOSE_HAULED_N,
         SAILOPT_CLOSE_HAULED_STORAGE_BYTES);
  printf("| `sailopt_tack7` | %d | `SAILOPT_TACK7_STORAGE_BYTES` | %d |\n", SAILOPT_TACK7_N,
         SAILOPT_TACK7_STORAGE_BYTES);
  printf("| `sailopt_tack10` | %d | `SAILOPT_TACK10_STORAGE_BYTES` | %d |\n", SAILOPT_TACK10_N,
         SAILOPT_TACK10_STORAGE_BYTES);
  printf("| `sailopt_controller` (SQP or RTI) | %d | `SAILOPT_CONTROLLER_STORAGE_BYTES` | %d |\n", SAILOPT_CONTROLLER_N,
         SAILOPT_CONTROLLER_STORAGE_BYTES);
  printf("| `sailopt_f32_close_hauled` | %d | `SAILOPT_F32_CLOSE_HAULED_STORAGE_BYTES` | %d |\n", SAILOPT_CLOSE_HAULED_N,
         SAILOPT_F32_CLOSE_HAULED_STORAGE_BYTES);
  printf("| `sailopt_f32_tack7` | %d | `SAILOPT_F32_TACK7_STORAGE_BYTES` | %d |\n", SAILOPT_TACK7_N,
         SAILOPT_F32_TACK7_STORAGE_BYTES);
  printf("| `sailopt_f32_tack10` | %d | `SAILOPT_F32_TACK10_STORAGE_BYTES` | %d |\n", SAILOPT_TACK10_N,
         SAILOPT_F32_TACK10_STORAGE_BYTES);
  printf("| every handle: alignment | | `SAILOPT_STORAGE_ALIGN` | %d |\n", SAILOPT_STORAGE_ALIGN);
  return 0;
}
