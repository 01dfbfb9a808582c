#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# The main job's steps, on built trees: solve the paper's problems on the host
# and on the Cortex-M7 in QEMU, cross-check against Ipopt, run both closed
# loops, redraw the figures, the polar diagram and the benchmark report; then
# check that every output file exists and is not empty.
#
# usage: .ci/main-job.sh [--small] HOST_BUILD FIRMWARE_DIR|none REPORT_DIR FIGURES_DIR
#
# .ci/build-and-run.sh runs it at full size. --small (the test main_job_small,
# tests/CMakeLists.txt) runs the same steps on small inputs: a coarse polar,
# one repeat and two robustness starts for the benchmark, and, with
# FIRMWARE_DIR none, no QEMU run (the firmware tests run the images) and the
# controller image's lines from tests/main_job/mpc_firmware_lines.txt.
# The scripts run with the interpreter the host's configuration chose
# (HOST_BUILD/sailopt-python: a python3 that imports matplotlib).
set -eu
small=false
if [ "${1:-}" = --small ]; then
  small=true
  shift
fi
if [ $# -ne 4 ]; then
  sed -n 8p "$0" >&2
  exit 2
fi
host=$1 fw=$2 report=$3 figures=$4
repo=$(cd "$(dirname "$0")/.." && pwd)
sailopt=$host/host/sailopt
py=$host/sailopt-python
mkdir -p "$report" "$figures"
if $small; then
  angles=30:150:60 bench="--sqp-repeats 1 --peer-repeats 1 --starts 2"
else
  angles=0:180:5 bench=""
fi

echo "== sailopt paper (host)"
"$sailopt" paper
echo "== sailopt crosscheck (host, against Ipopt)"
"$sailopt" crosscheck
if [ "$fw" != none ]; then
  echo "== firmware in QEMU (mps2-an500, Cortex-M7)"
  "$repo/cross/qemu-run.sh" "$fw/sailopt_fw.elf"
fi
echo "== sailopt mpc: the channel beat's closed loop (host, SQP and RTI)"
"$sailopt" mpc --json --csv "$report/mpc_host.csv"
"$sailopt" mpc --rti --json
if [ "$fw" != none ]; then
  echo "== the closed loop on the Cortex-M7 in QEMU (last lines; all in $report/mpc_firmware.txt)"
  SAILOPT_QEMU_TIMEOUT=900 "$repo/cross/qemu-run.sh" "$fw/sailopt_mpc_fw.elf" > "$report/mpc_firmware.txt"
  tail -3 "$report/mpc_firmware.txt"
  SAILOPT_QEMU_TIMEOUT=900 "$repo/cross/qemu-run.sh" "$fw/sailopt_mpc_rti_fw.elf" | tail -3
  fw_lines=$report/mpc_firmware.txt fw_elf=$fw/sailopt_fw.elf
else
  fw_lines=$repo/tests/main_job/mpc_firmware_lines.txt fw_elf=none
fi
"$py" "$repo/host/plots/plot_mpc.py" "$report/mpc_host.csv" "$fw_lines" "$figures/mpc_channel_beat.png"
echo "== the paper's figures 4-7, redrawn ($figures)"
"$py" "$repo/host/plots/plot_paper_figures.py" "$sailopt" "$figures"
echo "== the polar diagram: sailopt polar ($figures/polar.png)"
"$sailopt" polar --angles "$angles" --csv "$report/polar.csv"
"$py" "$repo/host/plots/plot_polar.py" "$sailopt" "$figures/polar.png" --angles "$angles"
echo "== benchmark: SQP vs Ipopt and NLopt SLSQP, robustness table, firmware figures from QEMU ($report)"
# shellcheck disable=SC2086
"$repo/host/bench/run_benchmark.sh" "$host" "$fw_elf" "$report" $bench

missing=""
for f in "$report/mpc_host.csv" "$report/polar.csv" "$report/benchmark.md" "$report/benchmark.json" \
  "$figures/mpc_channel_beat.png" "$figures/polar.png" "$figures/polar.json" "$figures/fig4_lift_coefficient.png" \
  "$figures/fig5_trajectory_tack10.png" "$figures/fig6_angles_tack10.png" "$figures/fig7_velocity_tack10.png"; do
  [ -s "$f" ] || missing="$missing $f"
done
if [ -n "$missing" ]; then
  echo "main job: missing or empty:$missing" >&2
  exit 1
fi
echo "main job: every output written"
