#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Builds the fuzz targets (tests/fuzz/fuzz_qp.cpp, fuzz_sqp.cpp) with clang +
# libFuzzer (+ ASan, UBSan) and runs each for SECONDS (default 60) on a fresh
# copy of its seed corpus (corpus_qp/, corpus_sqp/), the two side by side (one
# core each). Exits non-zero if either has a finding (a crash, a failed
# invariant = abort, or a hang beyond 10 s on one input); the reproducer is
# left in build/fuzz/<qp|sqp>/ and the end of the target's log is printed.
#   tests/fuzz/run.sh [SECONDS]          build both, then run both
#   tests/fuzz/run.sh --build [qp|sqp]   build both (or the one named) only
#   tests/fuzz/run.sh --run [SECONDS]    run both as built before
# (.ci/test.sh builds them one each beside its other builds, .ci/builds.mk,
# and runs them alone.)
set -eu
cd "$(dirname "$0")/../.."
phase=all
only=""
case ${1:-} in
  --build)
    phase=build
    shift
    case ${1:-} in qp | sqp) only=$1; shift ;; esac ;;
  --run) phase=run; shift ;;
esac
seconds=${1:-60}
out=build/fuzz
flags="-std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all"
flags="$flags -I lib/include -I . -isystem /usr/include/eigen3"

build() {  # target, extra libraries
  # shellcheck disable=SC2086
  clang++ $flags "tests/fuzz/fuzz_$1.cpp" -o "$out/fuzz_$1" $2
}
run() {  # target
  rm -rf "${out:?}/$1"
  mkdir -p "$out/$1/corpus"
  cp "tests/fuzz/corpus_$1/"* "$out/$1/corpus/"
  cd "$out/$1"
  "../fuzz_$1" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=1024 -print_final_stats=1 corpus >log 2>&1
}
report() {  # target, exit status of its run
  if [ "$2" -eq 0 ]; then
    runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$out/$1/log")
    echo "fuzz_$1: $runs inputs in $seconds s, no finding"
  else
    echo "fuzz_$1: FINDING (exit $2); reproducer in $out/$1/, end of the log:"
    tail -n 40 "$out/$1/log"
  fi
}

mkdir -p "$out"
libs_qp="-lgmpxx -lgmp" libs_sqp=""
case $only in
  qp) build qp "$libs_qp"; exit 0 ;;
  sqp) build sqp "$libs_sqp"; exit 0 ;;
esac
if [ "$phase" != run ]; then
  build qp "$libs_qp" & qp=$!
  build sqp "$libs_sqp" & sqp=$!
  wait $qp
  wait $sqp
fi
[ "$phase" != build ] || exit 0
(run qp) & qp=$!
(run sqp) & sqp=$!
qp_status=0 sqp_status=0
wait $qp || qp_status=$?
wait $sqp || sqp_status=$?
report qp $qp_status
report sqp $sqp_status
[ "$qp_status" -eq 0 ] && [ "$sqp_status" -eq 0 ]
