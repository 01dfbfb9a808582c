// SPDX-License-Identifier: BSD-2-Clause
// sailopt mpc [--rti] [--json] [--csv FILE]: the 120 s closed loop of the
// channel beat.
#pragma once

namespace sailopt_host {

// argv[0] is "mpc"; returns the exit status.
int command_mpc(int argc, char** argv);

}  // namespace sailopt_host
