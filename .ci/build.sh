#!/bin/sh
# Configures and builds both trees: the Cortex-M7 firmware (build/firmware)
# and the host (build/host: library checks, sailopt CLI, tests, Ipopt
# cross-check), the host tests knowing where the firmware image is.
# Arguments are added to the host's configuration (.ci/test.sh:
# -DSAILOPT_QP_SANITIZE=ON).
set -eu
cd "$(dirname "$0")/.."
.ci/packages.sh
jobs=$(nproc)
cmake --preset firmware >/dev/null
cmake --build build/firmware -j"$jobs"
cmake --preset host -DSAILOPT_FIRMWARE_ELF="$PWD/build/firmware/firmware/sailopt_fw.elf" \
  -DSAILOPT_MPC_FIRMWARE_ELF="$PWD/build/firmware/firmware/sailopt_mpc_fw.elf" "$@" >/dev/null
cmake --build build/host -j"$jobs"
