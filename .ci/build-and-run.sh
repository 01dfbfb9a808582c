#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# The main job: build everything, then solve the paper's problems on the
# host and on the Cortex-M7 in QEMU, cross-check against Ipopt, and redraw
# the paper's figures, the polar diagram and the benchmark report into
# build/report (the steps: .ci/main-job.sh, which the test main_job_small
# runs at small size).
set -eu
cd "$(dirname "$0")/.."
.ci/build.sh
jobs=$(nproc)
cmake --build build/firmware --target sailopt_profile_fw -j"$jobs"
cmake --build build/host --target sailopt_bench bench_qp -j"$jobs"
.ci/main-job.sh build/host build/firmware/firmware build/report host/plots/figures
