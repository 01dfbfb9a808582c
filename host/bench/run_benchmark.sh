#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# usage: host/bench/run_benchmark.sh HOST_BUILD_DIR FIRMWARE_ELF|none [OUTPUT_DIR]
#        [--sqp-repeats N] [--peer-repeats N] [--starts N]
# Host SQP against Ipopt and NLopt SLSQP (timings and the robustness table)
# and the firmware in QEMU, in one run; see run_benchmark.py. It runs with
# the interpreter HOST_BUILD_DIR's configuration chose (sailopt-python).
if [ $# -lt 2 ]; then
  sed -n 3,4p "$0" >&2
  exit 2
fi
exec "$1/sailopt-python" "$(dirname "$0")/run_benchmark.py" "$@"
