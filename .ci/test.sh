#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Every test: the host tests (model, derivatives, QP, SQP, Ipopt and NLopt
# peers, CLI, controller, firmware against host), the firmware tests (QEMU
# runs, heap ban, sizes), the CLI and peer-free host tests of a host build
# without Ipopt, and the reliability block (marked below): the
# QP's regression tests under ASan + UBSan and the QP and SQP fuzz targets.
set -eu
cd "$(dirname "$0")/.."
jobs=$(nproc)
# Every build first, as one make on all cores (.ci/build.sh --test,
# .ci/builds.mk): the firmware, the host with the reliability block's
# sanitized QP tests (they run below), the host without Ipopt
# (SAILOPT_WITH_IPOPT=OFF, Ipopt installed but not used: only the CLI and the
# peer-free host tests, the cheap part of that configuration, the library
# itself being checked by the full build; by clang at -O0, the test
# executables set their own -O1: it checks that the configuration builds and
# runs, and its CLI tests solve nothing long) and the fuzz targets (run
# alone, below).
.ci/build.sh --test -DSAILOPT_QP_SANITIZE=ON
# On all cores too; the longest tests carry a COST (tests/CMakeLists.txt), so
# that they start first.
# The float-against-double figures are benchmarks (label benchmark), outside
# this command.
ctest --test-dir build/firmware --output-on-failure -j"$jobs" -LE benchmark
# The STM32F405's images; its double images, in software double, are
# benchmarks (firmware/CMakeLists.txt), outside this command.
ctest --test-dir build/firmware-stm32f405 --output-on-failure -j"$jobs" -LE benchmark
ctest --test-dir build/host --output-on-failure -j"$jobs" -E '^qp_sanitized$'
ctest --test-dir build/host-noipopt --output-on-failure -j"$jobs" -R '^(cli\.|structure: |nlopt: )'
# ---- begin: reliability ----------------------------------------------
# The QP's regression tests (the fuzzing reproducers) under ASan + UBSan, their
# own small executable (-O1); the QP and SQP libFuzzer targets (clang, ASan +
# UBSan) for 60 s each, side by side, failing on any finding
# (tests/fuzz/run.sh; the SQP target runs the model, the OCP layer and the
# SQP under the sanitizers too).
echo "== QP regression tests under ASan + UBSan"
ctest --test-dir build/host --output-on-failure -R '^qp_sanitized$'
echo "== fuzz targets (QP, SQP), 60 s each"
tests/fuzz/run.sh --run 60
# ---- end: reliability ------------------------------------------------
