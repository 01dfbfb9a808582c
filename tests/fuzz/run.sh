#!/bin/sh
# Builds the QP fuzz target with clang + libFuzzer (+ ASan, UBSan) and runs it
# for SECONDS (default 60) on a copy of the seed corpus. Exits non-zero on a
# finding (crash, failed invariant = abort, or a hang beyond 10 s per input);
# the reproducer is left in build/fuzz/.
#   tests/fuzz/run.sh [SECONDS]
set -eu
cd "$(dirname "$0")/../.."
seconds=${1:-60}
out=build/fuzz
mkdir -p "$out/corpus_qp"
cp tests/fuzz/corpus_qp/* "$out/corpus_qp/"
clang++ -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all \
  -I lib/include -isystem /usr/include/eigen3 tests/fuzz/fuzz_qp.cpp -o "$out/fuzz_qp"
cd "$out"
./fuzz_qp -max_total_time="$seconds" -timeout=10 -rss_limit_mb=1024 -print_final_stats=1 corpus_qp
