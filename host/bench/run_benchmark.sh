#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# usage: host/bench/run_benchmark.sh HOST_BUILD_DIR FIRMWARE_ELF|none [OUTPUT_DIR]
#        [--sqp-repeats N] [--peer-repeats N] [--starts N]
# Host SQP against Ipopt and NLopt SLSQP (timings and the robustness table)
# and the firmware in QEMU, in one run; see run_benchmark.py.
exec python3 "$(dirname "$0")/run_benchmark.py" "$@"
