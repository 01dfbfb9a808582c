/* SPDX-License-Identifier: BSD-2-Clause */
/* The paper's close-hauled problem through the C API, in storage the program
 * owns (no heap), from the paper's initial guess: the boat's fastest steady
 * run to windward, v_x, and the angles that give it. */
#include <stdio.h>

#include "sailopt.h"

static _Alignas(SAILOPT_STORAGE_ALIGN) unsigned char storage[SAILOPT_CLOSE_HAULED_STORAGE_BYTES];

int main(void) {
  const double deg = 180.0 / 3.14159265358979323846;
  double x[2 * 5]; /* (N + 1) nodes of [gamma, px, py, vx, vy] */
  double u[2];     /* [omega, alpha] */
  sailopt_close_hauled* boat;
  sailopt_result r;
  if (sailopt_close_hauled_init(storage, sizeof storage, &boat) != SAILOPT_OK) return 1;
  (void)sailopt_close_hauled_solve(boat); /* its outcome is also in the result */
  if (sailopt_close_hauled_result(boat, &r) != SAILOPT_OK) return 1;
  if (sailopt_close_hauled_states(boat, x, 10) != SAILOPT_OK) return 1;
  if (sailopt_close_hauled_controls(boat, u, 2) != SAILOPT_OK) return 1;
  printf("%s after %d iterations\n", sailopt_status_string(r.status), r.iterations);
  printf("vmg = %.6f m/s\nvy = %.6f m/s\nalpha = %.6f deg\ngamma = %.6f deg\n", r.vmg, x[9], u[1] * deg, x[5] * deg);
  return r.status == SAILOPT_OK ? 0 : 1;
}
