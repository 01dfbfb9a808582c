#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Runs a Cortex-M7 firmware ELF in QEMU (mps2-an500). Semihosting carries the
# output and the exit status: the script exits with main's return value.
# -icount shift=3 makes the virtual clock follow the instruction count (8 ns per
# instruction), so SysTick-based instruction counts are the same on every run.
# A hung image is killed after SAILOPT_QEMU_TIMEOUT seconds (default 120) and
# the script then exits 124.
set -eu
if [ $# -lt 1 ]; then
  echo "usage: $0 firmware.elf [extra qemu args]" >&2
  exit 2
fi
elf=$1
shift
exec timeout --kill-after=5 "${SAILOPT_QEMU_TIMEOUT:-120}" \
  qemu-system-arm -M mps2-an500 -nographic \
  -semihosting-config enable=on,target=native \
  -icount shift=3 -kernel "$elf" "$@"
