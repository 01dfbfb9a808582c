#!/bin/sh
# Every test: the host tests (model, derivatives, QP, SQP, Ipopt and NLopt
# peers, CLI, controller, firmware against host), the firmware tests (QEMU
# runs, heap ban, sizes), the CLI and peer-free host tests of a host build
# without Ipopt, and the reliability block (issue 17, marked below): the
# QP's regression tests under ASan + UBSan and the QP and SQP fuzz targets.
set -eu
cd "$(dirname "$0")/.."
# The host build has the reliability block's sanitized QP tests too, built
# with the rest on both cores (not alone on one, afterwards); they run below.
.ci/build.sh -DSAILOPT_QP_SANITIZE=ON
# The fuzz targets (reliability block, below) are built beside the firmware
# tests (QEMU, one core) and the host tests; they are run alone, below.
tests/fuzz/run.sh --build >build/fuzz-build.log 2>&1 & fuzz_build=$!
ctest --test-dir build/firmware --output-on-failure
ctest --test-dir build/host --output-on-failure -j"$(nproc)" -E '^qp_sanitized$'
# The host without Ipopt (SAILOPT_WITH_IPOPT=OFF, Ipopt installed but not
# used): only the CLI and the peer-free host tests are built, the cheap part
# of that configuration (the library itself is checked by the full build),
# at -O0 (the test executables set their own -O1): it checks that the
# configuration builds and runs, and its CLI tests solve nothing long.
cmake -S . -B build/host-noipopt -DCMAKE_BUILD_TYPE=Debug -DCMAKE_CXX_FLAGS_DEBUG=-O0 -DCMAKE_C_FLAGS_DEBUG=-O0 \
  -DSAILOPT_WITH_IPOPT=OFF >/dev/null
cmake --build build/host-noipopt --target sailopt_cli sailopt_host_tests -j"$(nproc)"
ctest --test-dir build/host-noipopt --output-on-failure -R '^(cli\.|structure: |nlopt: )'
# ---- begin: reliability (issue 17) -------------------------------------
# The QP's regression tests (the fuzzing reproducers) under ASan + UBSan, their
# own small executable (-O1); the QP and SQP libFuzzer targets (clang, ASan +
# UBSan) for 60 s each, side by side, failing on any finding
# (tests/fuzz/run.sh; the SQP target runs the model, the OCP layer and the
# SQP under the sanitizers too).
echo "== QP regression tests under ASan + UBSan"
ctest --test-dir build/host --output-on-failure -R '^qp_sanitized$'
echo "== fuzz targets (QP, SQP), 60 s each"
wait $fuzz_build || { cat build/fuzz-build.log; exit 1; }
tests/fuzz/run.sh --run 60
# ---- end: reliability (issue 17) ---------------------------------------
