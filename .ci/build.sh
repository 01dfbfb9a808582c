#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Configures and builds the trees: the firmware of both boards
# (build/firmware, the Cortex-M7; build/firmware-stm32f405) and the host
# (build/host: library checks, sailopt CLI, tests, Ipopt cross-check), the
# host tests knowing where the firmware images are (the Cortex-M7's, and the
# STM32F405's float images). The host trees are compiled by clang: it
# instantiates the library's fixed-size Eigen templates in about a third of
# g++'s CPU time, and its programs run as fast (`sailopt_bench`: 118 / 540 /
# 696 us per paper solve against g++'s 124 / 589 / 764 us). g++ still
# compiles the library: the firmware (arm-none-eabi-g++) and the
# installed-package consumer test, which builds with the system's default
# compiler.
# Arguments are added to the host's configuration (.ci/test.sh:
# -DSAILOPT_QP_SANITIZE=ON). With --test first (.ci/test.sh), it also
# configures the host build without Ipopt (build/host-noipopt) and builds its
# CLI and peer-free tests and the fuzz targets. The trees are configured side
# by side (a configuration is one process) and built by one make
# (.ci/builds.mk), all sharing nproc job slots.
set -eu
cd "$(dirname "$0")/.."
test_builds=false
if [ "${1:-}" = --test ]; then
  test_builds=true
  shift
fi
.ci/packages.sh
jobs=$(nproc)
fw=$PWD/build/firmware/firmware
cmake --preset firmware >/dev/null & firmware=$!
cmake --preset firmware-stm32f405 >/dev/null & stm32=$!  # the STM32F405 board's images
cmake --preset host -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DSAILOPT_FIRMWARE_ELF="$fw/sailopt_fw.elf" \
  -DSAILOPT_MPC_FIRMWARE_ELF="$fw/sailopt_mpc_fw.elf" \
  -DSAILOPT_FLOAT_FIRMWARE_DIR="$PWD/build/firmware-stm32f405/firmware" "$@" >/dev/null & host=$!
targets="firmware firmware-stm32f405 host"
if $test_builds; then
  # The host without Ipopt (SAILOPT_WITH_IPOPT=OFF, Ipopt installed but not
  # used), at -O0 (the test executables set their own -O1).
  cmake -S . -B build/host-noipopt -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O0 -DCMAKE_C_FLAGS_DEBUG=-O0 \
    -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ -DSAILOPT_WITH_IPOPT=OFF >/dev/null & noipopt=$!
  wait $noipopt
  targets="$targets noipopt fuzz_qp fuzz_sqp"
fi
wait $firmware
wait $stm32
wait $host
# shellcheck disable=SC2086
make --no-print-directory -f .ci/builds.mk -j"$jobs" $targets
