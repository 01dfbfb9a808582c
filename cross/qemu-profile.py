#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause
"""Instructions per function of a firmware image in QEMU (any board).

    build/host/sailopt-python cross/qemu-profile.py IMAGE.elf [--from SYMBOL] [--top N]

Runs the image with cross/qemu-run.sh and QEMU's `-d in_asm,exec,nochain`
log: every translated block with its instructions, every block executed
(no chaining, so each execution is logged). A function's count is the sum
over its blocks of executions times the block's length; the total matches
the board's instruction counter to within a fraction of a percent (a block
cut short by an interrupt counts whole). --from starts counting at the first
block of the first function whose (mangled) name contains SYMBOL, e.g.
`Li10ELNS_9Manoeuvre` for tack10 in sailopt_fw. The log (about 1 GB for
sailopt_fw) goes to a temporary file that is removed at the end.
"""
import argparse
import collections
import os
import re
import subprocess
import sys
import tempfile

TRACE = re.compile(r"\[[0-9a-f]+/([0-9a-f]+)/")


def count(log, marker):
    """Instructions per function name (mangled) from the log."""
    block_length = {}
    executions = collections.Counter()
    names = {}
    start = None  # the block being read from an IN: listing
    counting = marker is None
    with open(log, errors="replace") as f:
        for line in f:
            if line.startswith("IN:"):
                start = None
            elif line.startswith("0x") and ":" in line[:12]:
                pc = int(line[:10], 16)
                if start is None:
                    start, block_length[pc] = pc, 0
                block_length[start] += 1
            else:
                start = None
                m = TRACE.search(line) if line.startswith("Trace") else None
                if m is None:
                    continue
                name = line.rsplit("] ", 1)[-1].strip()
                counting = counting or marker in name
                if counting:
                    pc = int(m.group(1), 16)
                    executions[pc] += 1
                    names[pc] = name
    per_function = collections.Counter()
    for pc, n in executions.items():
        per_function[names[pc]] += n * block_length.get(pc, 1)
    return per_function


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("elf")
    parser.add_argument("--from", dest="marker", help="start at the first function whose name contains this")
    parser.add_argument("--top", type=int, default=30, help="functions to print (default 30)")
    args = parser.parse_args()
    runner = os.path.join(os.path.dirname(os.path.abspath(__file__)), "qemu-run.sh")
    with tempfile.TemporaryDirectory() as tmp:
        log = os.path.join(tmp, "qemu.log")
        env = dict(os.environ, SAILOPT_QEMU_TIMEOUT=os.environ.get("SAILOPT_QEMU_TIMEOUT", "900"))
        subprocess.run([runner, args.elf, "-d", "in_asm,exec,nochain", "-D", log],
                       stdout=subprocess.DEVNULL, env=env, check=True)
        per_function = count(log, args.marker)
    total = sum(per_function.values())
    top = per_function.most_common(args.top)
    demangled = subprocess.run(["c++filt"], input="\n".join(n for n, _ in top), capture_output=True,
                               text=True, check=True).stdout.splitlines()
    print(f"{total:>12,}  100.0%  total")
    for (_, n), name in zip(top, demangled):
        print(f"{n:>12,}  {100.0 * n / total:5.1f}%  {name[:160]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
