#!/bin/sh
# SPDX-License-Identifier: BSD-2-Clause
# Builds the C consumer with pkg-config and a C compiler alone:
#   PKG_CONFIG_PATH=<prefix>/lib/pkgconfig sh pkgconfig.sh <output file>
set -eu
cc -std=c11 -Wall -Wextra -Werror "$(dirname "$0")/main.c" $(pkg-config --cflags --libs sailopt) -o "$1"
