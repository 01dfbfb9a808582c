/* SPDX-License-Identifier: BSD-2-Clause */
/* The channel beat's controller from C: five control periods in SQP mode,
 * in storage the program owns (no heap). Where a firmware reads its sensors
 * and applies the control, this takes the plan's prediction as the next
 * measurement. docs/c-api.md shows this file. */
#include <stdio.h>
#include <string.h>

#include "sailopt.h"

static _Alignas(SAILOPT_STORAGE_ALIGN) unsigned char storage[SAILOPT_CONTROLLER_STORAGE_BYTES];

int main(void) {
  const double deg = 3.14159265358979323846 / 180.0;
  /* [gamma, px, py, vx, vy, alpha_prev]: close-hauled on starboard at the centre line */
  double state[SAILOPT_CONTROLLER_NX] = {-0.3922 * deg, 0.0, 0.0, 4.6432, 3.8115, 9.6073 * deg};
  double plan[(SAILOPT_CONTROLLER_N + 1) * SAILOPT_CONTROLLER_NX];
  sailopt_controller* mpc;
  sailopt_control c;
  int period;
  if (sailopt_controller_init(storage, sizeof storage, SAILOPT_CONTROLLER_SQP,
                              SAILOPT_CONTROLLER_DEFAULT_MAX_ITERATIONS, &mpc) != SAILOPT_OK) return 1;
  for (period = 0; period < 5; ++period) {
    if (sailopt_controller_set_wind(mpc, -5.0, 0.0) != SAILOPT_OK) return 1; /* measured, m/s */
    if (sailopt_controller_set_state(mpc, state, SAILOPT_CONTROLLER_NX) != SAILOPT_OK) return 1;
    if (sailopt_controller_step(mpc) != SAILOPT_OK) return 1;
    if (sailopt_controller_result(mpc, &c) != SAILOPT_OK) return 1;
    printf("period %d: %s, %d iterations, omega %.5f rad/s, alpha %.5f rad%s\n", period,
           sailopt_control_status_string(c.status), c.iterations, c.control[0], c.control[1],
           c.fallback ? ", fallback" : "");
    if (!c.safe) return 1;
    /* apply c.control here; then the next measurement */
    if (sailopt_controller_states(mpc, plan, sizeof plan / sizeof plan[0]) != SAILOPT_OK) return 1;
    memcpy(state, plan, sizeof state); /* node 0: the state predicted at the next period */
  }
  return 0;
}
