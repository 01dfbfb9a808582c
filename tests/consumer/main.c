/* SPDX-License-Identifier: BSD-2-Clause */
/* sailopt from C: the paper's tack10 through the C API, in storage the
 * program owns (no heap), from the paper's initial guess. */
#include <stdio.h>

#include "sailopt.h"

static _Alignas(SAILOPT_STORAGE_ALIGN) unsigned char storage[SAILOPT_TACK10_STORAGE_BYTES];

int main(void) {
  sailopt_tack10* tack;
  sailopt_result r;
  double states[(SAILOPT_TACK10_N + 1) * SAILOPT_NX]; /* [gamma, px, py, vx, vy] per node */
  if (sailopt_tack10_init(storage, sizeof storage, &tack) != SAILOPT_OK) return 1;
  if (sailopt_tack10_set_wind(tack, -5.0, 0.0) != SAILOPT_OK) return 1; /* m/s, the paper's (26) */
  const sailopt_status status = sailopt_tack10_solve(tack);
  if (sailopt_tack10_result(tack, &r) != SAILOPT_OK) return 1;
  if (sailopt_tack10_states(tack, states, sizeof states / sizeof states[0]) != SAILOPT_OK) return 1;
  printf("tack10: %s, %d iterations, vmg %.4f m/s, stationarity %.1e, final px %.3f m\n",
         sailopt_status_string(status), r.iterations, r.vmg, r.stationarity,
         states[SAILOPT_TACK10_N * SAILOPT_NX + 1]);
  return status == SAILOPT_OK ? 0 : 1;
}
