#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Runs a Cortex-M firmware ELF in QEMU, on the machine the image names in its
# .qemu_machine section (firmware/startup.c: mps2-an500 or netduinoplus2).
# The image writes its output to QEMU's console (semihosting or a UART, both
# on stdout with -nographic) and ends the run through semihosting: the
# script exits with main's return value.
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
machine=$(arm-none-eabi-objcopy --dump-section .qemu_machine=/dev/stdout "$elf" /dev/null 2>/dev/null | tr -d '\000') || true
if [ -z "$machine" ]; then
  echo "$0: $elf names no QEMU machine (no .qemu_machine section)" >&2
  exit 2
fi
exec timeout --kill-after=5 "${SAILOPT_QEMU_TIMEOUT:-120}" \
  qemu-system-arm -M "$machine" -nographic \
  -semihosting-config enable=on,target=native \
  -icount shift=3 -kernel "$elf" "$@"
