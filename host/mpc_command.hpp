// sailopt mpc [--rti] [--json] [--csv FILE]: the 120 s closed loop of the
// channel beat (SPEC.md, interface contract round 2).
#pragma once

namespace sailopt_host {

// argv[0] is "mpc"; returns the exit status.
int command_mpc(int argc, char** argv);

}  // namespace sailopt_host
