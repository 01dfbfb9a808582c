#!/bin/sh
# Every test: the host tests (model, derivatives, QP, SQP, Ipopt cross-check,
# firmware against host) and the firmware tests (QEMU runs, heap ban, sizes);
# then the QP tests under ASan + UBSan (their own small executable, -O1) and
# the QP fuzz target for 60 s (clang + libFuzzer), which fails on a finding.
set -eu
cd "$(dirname "$0")/.."
.ci/build.sh
ctest --test-dir build/firmware --output-on-failure
ctest --test-dir build/host --output-on-failure -j"$(nproc)"
echo "== QP tests under ASan + UBSan"
cmake -S . -B build/host -DSAILOPT_QP_SANITIZE=ON >/dev/null
cmake --build build/host --target sailopt_qp_tests_sanitized -j"$(nproc)"
ctest --test-dir build/host --output-on-failure -R '^qp_sanitized$'
echo "== QP fuzzing (libFuzzer, 60 s)"
tests/fuzz/run.sh 60
