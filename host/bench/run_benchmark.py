#!/usr/bin/env python3
"""One benchmark run on one machine: sailopt's SQP against Ipopt on the host,
and the firmware image in QEMU, per scenario. Writes benchmark.md and
benchmark.json to OUTPUT_DIR and prints the markdown.

usage: run_benchmark.py HOST_BUILD_DIR FIRMWARE_ELF [OUTPUT_DIR]
       [--sqp-repeats N] [--ipopt-repeats N]

HOST_BUILD_DIR is the CMake build of the host (it holds host/sailopt_bench:
`cmake --build HOST_BUILD_DIR --target sailopt_bench`). OUTPUT_DIR defaults
to build/report. Needs Python 3, QEMU (cross/qemu-run.sh) and
arm-none-eabi-size; no other packages.
"""
import argparse
import datetime
import json
import os
import platform
import shlex
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FLASH_SECTIONS = (".isr_vector", ".text", ".rodata", ".ARM.extab", ".ARM.exidx",
                  ".preinit_array", ".init_array", ".fini_array", ".data")  # as firmware/size_report.cmake
TARGET_RATIO = 20.0


def run(cmd, commands):
    """Runs cmd, records it, returns its stdout; stops on failure."""
    commands.append(shlex.join(cmd))
    done = subprocess.run(cmd, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"run_benchmark: `{shlex.join(cmd)}` failed ({done.returncode}):\n{done.stderr}")
    return done.stdout


def first_line(cmd):
    try:
        return subprocess.run(cmd, capture_output=True, text=True).stdout.splitlines()[0].strip()
    except (OSError, IndexError):
        return "unknown"


def machine(host_build):
    cpu = "unknown"
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    os_name = platform.system()
    if os.path.exists("/etc/os-release"):
        with open("/etc/os-release") as f:
            fields = dict(line.rstrip("\n").split("=", 1) for line in f if "=" in line)
        os_name = fields.get("PRETTY_NAME", os_name).strip('"')
    build_type = "unknown"
    cache = os.path.join(host_build, "CMakeCache.txt")
    if os.path.exists(cache):
        with open(cache) as f:
            for line in f:
                if line.startswith("CMAKE_BUILD_TYPE:"):
                    build_type = line.split("=", 1)[1].strip()
    commit = first_line(["git", "-C", REPO, "rev-parse", "--short", "HEAD"])
    if first_line(["git", "-C", REPO, "status", "--porcelain", "--untracked-files=no"]) != "unknown":
        commit += " (with uncommitted changes)"
    return {
        "cpu": cpu,
        "cores": os.cpu_count(),
        "os": f"{os_name}, Linux {platform.release()}",
        "load_average_1_5_15": [round(x, 2) for x in os.getloadavg()],
        "host_build_type": build_type,
        "compiler": first_line(["c++", "--version"]),
        "qemu": first_line(["qemu-system-arm", "--version"]),
        "git_commit": commit,
    }


def json_lines(text):
    return [json.loads(line) for line in text.splitlines() if line.startswith("{")]


def image_size(elf, commands):
    sections = {}
    for line in run(["arm-none-eabi-size", "-A", elf], commands).splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[0].startswith(".") and parts[1].isdigit():
            sections[parts[0]] = int(parts[1])
    return {
        "flash_bytes": sum(sections.get(s, 0) for s in FLASH_SECTIONS),
        "static_ram_bytes": sections.get(".data", 0) + sections.get(".bss", 0),
        "stack_reserved_bytes": sections.get(".stack", 0),
    }


def markdown(report):
    m, img = report["machine"], report["firmware_image"]
    out = [
        "## sailopt benchmark",
        "",
        f"Machine: {m['cpu']}, {m['cores']} cores, {m['os']}; load average at start "
        f"{' / '.join(str(x) for x in m['load_average_1_5_15'])} (1/5/15 min).  ",
        f"Date: {report['date']}. Host build: {m['host_build_type']}, {m['compiler']}. "
        f"{m['qemu']}. Source: git {m['git_commit']}.",
        "",
        "Host: median wall time per solve of sailopt's SQP and of Ipopt (cold start), both from the "
        "paper's initial guess on the same NLP, and the process CPU time per solve (mean; for Ipopt "
        "including each solve's application setup). Firmware: one cold SQP solve per scenario on the "
        "Cortex-M7 image in QEMU (mps2-an500); instructions (QEMU -icount), not cycles.",
        "",
        "| scenario | N | SQP iter. | SQP median [us] | Ipopt iter. | Ipopt median [us] "
        "| Ipopt/SQP wall | Ipopt/SQP CPU | vmg SQP / Ipopt [m/s] | FW status | FW iter. "
        "| FW instructions | FW stack peak [B] |",
        "|---|--:|--:|--:|--:|--:|--:|--:|--:|---|--:|--:|--:|",
    ]
    for r in report["scenarios"]:
        s, i, fw = r["sqp"], r["ipopt"], r.get("firmware") or {}
        out.append(
            f"| {r['scenario']} | {r['N']} | {s['iterations']} | {s['median_us']:.0f} "
            f"| {i['iterations']} | {i['median_us']:.0f} | {r['time_ratio']:.1f}x "
            f"| {i['cpu_us'] / s['cpu_us']:.1f}x | {s['vmg']:.4f} / {i['vmg']:.4f} "
            f"| {fw.get('status', 'missing')} | {fw.get('iterations', '-')} "
            f"| {fw.get('instructions', 0):,} | {fw.get('stack_peak_bytes', 0):,} |")
    worst = min(report["scenarios"], key=lambda r: r["time_ratio"])
    worst_cpu = min(report["scenarios"], key=lambda r: r["ipopt"]["cpu_us"] / r["sqp"]["cpu_us"])
    busy = m["load_average_1_5_15"][0] > m["cores"]
    out += [
        "",
        f"Firmware image: flash {img['flash_bytes']:,} B (.isr_vector .text .rodata .ARM.exidx "
        f".init_array .fini_array .data ...), static RAM {img['static_ram_bytes']:,} B (.data + .bss), "
        f"stack reserved {img['stack_reserved_bytes']:,} B. QEMU run ended with "
        f"{report['firmware_verdict']}.",
        "",
        f"Target: sailopt at least {TARGET_RATIO:g}x faster than Ipopt per solve. Smallest measured "
        f"wall-time ratio: {worst['time_ratio']:.1f}x ({worst['scenario']}); smallest CPU-time ratio: "
        f"{worst_cpu['ipopt']['cpu_us'] / worst_cpu['sqp']['cpu_us']:.1f}x ({worst_cpu['scenario']}).",
        "",
    ]
    if busy:
        out += [
            "The load average exceeded the core count: wall times include waiting for a CPU, and a "
            "long solve waits more often than a short one. The CPU-time ratio is the steadier figure.",
            "",
        ]
    out += [
        "Commands:",
        "",
    ]
    out += [f"    {c}" for c in report["commands"]]
    return "\n".join(out) + "\n"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("host_build")
    p.add_argument("elf")
    p.add_argument("out_dir", nargs="?", default=os.path.join("build", "report"))
    p.add_argument("--sqp-repeats", type=int, default=101)
    p.add_argument("--ipopt-repeats", type=int, default=11)
    a = p.parse_args()
    bench = os.path.join(a.host_build, "host", "sailopt_bench")
    if not os.access(bench, os.X_OK):
        sys.exit(f"run_benchmark: no {bench}; build it: cmake --build {a.host_build} --target sailopt_bench")
    if not os.path.exists(a.elf):
        sys.exit(f"run_benchmark: no firmware image {a.elf}")

    commands = [shlex.join(["host/bench/run_benchmark.sh"] + sys.argv[1:])]
    report = {"date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
              "machine": machine(a.host_build), "commands": commands}
    host = json_lines(run([bench, "--sqp-repeats", str(a.sqp_repeats),
                           "--ipopt-repeats", str(a.ipopt_repeats)], commands))
    fw_out = run([os.path.join(REPO, "cross", "qemu-run.sh"), a.elf], commands)
    firmware = {r["scenario"]: r for r in json_lines(fw_out)}
    tail = [line.strip() for line in fw_out.splitlines() if line.strip() in ("DONE", "PASS", "FAIL")]
    report["firmware_verdict"] = " ".join(tail) or "no DONE line"
    report["firmware_image"] = image_size(a.elf, commands)
    for r in host:
        r["firmware"] = firmware.get(r["scenario"])
    report["scenarios"] = host

    os.makedirs(a.out_dir, exist_ok=True)
    md = markdown(report)
    with open(os.path.join(a.out_dir, "benchmark.md"), "w") as f:
        f.write(md)
    with open(os.path.join(a.out_dir, "benchmark.json"), "w") as f:
        json.dump(report, f, indent=2)
        f.write("\n")
    sys.stdout.write(md)
    print(f"\nwrote {os.path.join(a.out_dir, 'benchmark.md')} and benchmark.json")


if __name__ == "__main__":
    main()
