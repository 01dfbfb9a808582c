#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Installs the Debian 12 packages sailopt builds, tests and runs with
# (skipped when all are present). Run as root.
set -eu
# clang: the host builds (.ci/build.sh says why), and the fuzz targets.
packages="cmake make g++ clang pkg-config libeigen3-dev catch2 coinor-libipopt-dev libnlopt-dev
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib
  qemu-system-arm python3 python3-matplotlib"
# ---- begin: reliability: libFuzzer (libclang-rt) for the fuzz targets,
# GMP for the QP target's exact feasibility oracle.
packages="$packages libclang-rt-14-dev libgmp-dev"
# ---- end: reliability
missing=""
for p in $packages; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "installing:$missing"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  # shellcheck disable=SC2086
  apt-get install -y -qq --no-install-recommends $missing
fi
