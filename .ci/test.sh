#!/bin/sh
# Every test: the host tests (model, derivatives, QP, SQP, Ipopt cross-check,
# firmware against host) and the firmware tests (QEMU runs, heap ban, sizes).
set -eu
cd "$(dirname "$0")/.."
.ci/build.sh
ctest --test-dir build/firmware --output-on-failure
ctest --test-dir build/host --output-on-failure -j"$(nproc)"
