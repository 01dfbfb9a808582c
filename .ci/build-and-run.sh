#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# The main job: build everything, then solve the paper's problems on the
# host and on the Cortex-M7 in QEMU, cross-check against Ipopt, and redraw
# the paper's figures, the polar diagram and the benchmark report into
# build/report.
set -eu
cd "$(dirname "$0")/.."
.ci/build.sh
jobs=$(nproc)
cmake --build build/firmware --target sailopt_profile_fw -j"$jobs"
cmake --build build/host --target sailopt_bench bench_qp -j"$jobs"
echo "== sailopt paper (host)"
build/host/host/sailopt paper
echo "== sailopt crosscheck (host, against Ipopt)"
build/host/host/sailopt crosscheck
echo "== firmware in QEMU (mps2-an500, Cortex-M7)"
cross/qemu-run.sh build/firmware/firmware/sailopt_fw.elf
echo "== sailopt mpc: the channel beat's closed loop (host, SQP and RTI)"
mkdir -p build/report
build/host/host/sailopt mpc --json --csv build/report/mpc_host.csv
build/host/host/sailopt mpc --rti --json
echo "== the closed loop on the Cortex-M7 in QEMU (last lines; all in build/report/mpc_firmware.txt)"
SAILOPT_QEMU_TIMEOUT=900 cross/qemu-run.sh build/firmware/firmware/sailopt_mpc_fw.elf > build/report/mpc_firmware.txt
tail -3 build/report/mpc_firmware.txt
SAILOPT_QEMU_TIMEOUT=900 cross/qemu-run.sh build/firmware/firmware/sailopt_mpc_rti_fw.elf | tail -3
host/plots/plot_mpc.py build/report/mpc_host.csv build/report/mpc_firmware.txt host/plots/figures/mpc_channel_beat.png
echo "== the paper's figures 4-7, redrawn (host/plots/figures)"
host/plots/plot_paper_figures.py build/host/host/sailopt host/plots/figures
echo "== the polar diagram: sailopt polar (host/plots/figures/polar.png)"
mkdir -p build/report
build/host/host/sailopt polar --angles 0:180:5 --csv build/report/polar.csv
host/plots/plot_polar.py build/host/host/sailopt host/plots/figures/polar.png --angles 0:180:5
echo "== benchmark: SQP vs Ipopt and NLopt SLSQP, robustness table, firmware figures from QEMU (build/report)"
host/bench/run_benchmark.sh build/host build/firmware/firmware/sailopt_fw.elf build/report
