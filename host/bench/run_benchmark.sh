#!/bin/sh
# usage: host/bench/run_benchmark.sh HOST_BUILD_DIR FIRMWARE_ELF [OUTPUT_DIR]
#        [--sqp-repeats N] [--ipopt-repeats N]
# Host SQP against Ipopt and the firmware in QEMU, in one run; see run_benchmark.py.
exec python3 "$(dirname "$0")/run_benchmark.py" "$@"
