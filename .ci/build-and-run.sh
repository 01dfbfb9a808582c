#!/bin/sh
# The main job: build everything, then solve the paper's problems on the
# host and on the Cortex-M7 in QEMU, cross-check against Ipopt, and redraw
# the paper's figures, the polar diagram and the benchmark report into
# build/report.
set -eu
cd "$(dirname "$0")/.."
.ci/build.sh
echo "== sailopt paper (host)"
build/host/host/sailopt paper
echo "== sailopt crosscheck (host, against Ipopt)"
build/host/host/sailopt crosscheck
echo "== firmware in QEMU (mps2-an500, Cortex-M7)"
cross/qemu-run.sh build/firmware/firmware/sailopt_fw.elf
echo "== the paper's figures 4-7, redrawn (host/plots/figures)"
host/plots/plot_paper_figures.py build/host/host/sailopt host/plots/figures
echo "== the polar diagram: sailopt polar (host/plots/figures/polar.png)"
mkdir -p build/report
build/host/host/sailopt polar --angles 0:180:5 --csv build/report/polar.csv
host/plots/plot_polar.py build/host/host/sailopt host/plots/figures/polar.png --angles 0:180:5
echo "== benchmark: SQP vs Ipopt on this machine, firmware figures from QEMU (build/report)"
host/bench/run_benchmark.sh build/host build/firmware/firmware/sailopt_fw.elf build/report
