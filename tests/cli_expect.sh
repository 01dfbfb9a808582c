#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Runs the CLI and checks its exit status and its stderr: exactly LINES
# lines (default 1: "non-zero with a one-line message on stderr"),
# the first matching an extended regular expression.
#   cli_expect.sh STATUS PATTERN [--lines N] [--stdout FILE | --no-stdout] -- COMMAND [ARG...]
# --no-stdout: stdout must stay empty (e.g. no solve ran before the error).
set -u
status=$1 pattern=$2
shift 2
want_lines=1 out="" no_stdout=0
while [ "$1" != "--" ]; do
  case $1 in
    --lines) want_lines=$2; shift 2 ;;
    --stdout) out=$2; shift 2 ;;
    --no-stdout) no_stdout=1; shift ;;
    *) echo "cli_expect.sh: bad option $1"; exit 2 ;;
  esac
done
shift
err=$(mktemp)
captured=$(mktemp)
"$@" >"${out:-$captured}" 2>"$err"
got=$?
lines=$(wc -l <"$err")
fail=0
[ "$got" -eq "$status" ] || { echo "exit status $got, expected $status"; fail=1; }
[ "$lines" -eq "$want_lines" ] || { echo "stderr has $lines lines, expected $want_lines"; fail=1; }
head -n 1 "$err" | grep -Eq -- "$pattern" || { echo "stderr does not match '$pattern'"; fail=1; }
if [ "$no_stdout" -eq 1 ] && [ -s "$captured" ]; then echo "stdout is not empty"; fail=1; fi
echo "stderr: $(cat "$err")"
rm -f "$err" "$captured"
exit $fail
