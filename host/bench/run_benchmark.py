#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause
"""One benchmark run on one machine: sailopt's SQP against Ipopt and NLopt
SLSQP on the host (per scenario from the paper's guesses, and the seeded
robustness table), and the firmware image in QEMU, per scenario. Writes
benchmark.md and benchmark.json to OUTPUT_DIR and prints the markdown.

usage: run_benchmark.py HOST_BUILD_DIR FIRMWARE_ELF|none [OUTPUT_DIR]
       [--sqp-repeats N] [--peer-repeats N] [--starts N]
       run_benchmark.py --render BENCHMARK_JSON [OUTPUT_DIR]   (markdown of an earlier run)

FIRMWARE_ELF "none" leaves the firmware columns out. If the phase-profile
image sailopt_profile_fw.elf (firmware option SAILOPT_PHASE_PROFILE) lies
beside FIRMWARE_ELF, it is run too, and the report shows its instructions
per SQP phase for each scenario.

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
TARGETS = {"ipopt": 20.0, "nlopt_slsqp": 5.0}  # sailopt's speed-up targets over each peer
SOLVERS = (("sqp", "sailopt SQP"), ("ipopt", "Ipopt, user settings"),
           ("ipopt_crosscheck", "Ipopt, cross-check settings"), ("nlopt_slsqp", "NLopt SLSQP"))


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


def scenario_lines(text):
    """The firmware's per-scenario lines by scenario (not its summary lines)."""
    return {r["scenario"]: r for r in json_lines(text) if "scenario" in r}


PHASES = (("derivatives", "derivatives (AD of every stage)"), ("condensing", "condensing"),
          ("qp", "QP solves, every attempt"), ("line_search", "line search: NLP evaluations"),
          ("rest", "rest: QP preparation, multipliers, merit, KKT check"))


def phase_table(report):
    """Instructions per SQP phase on the target, one column per scenario."""
    profile = report.get("firmware_phases")
    if not profile:
        return []
    names = [r["scenario"] for r in report["scenarios"] if r["scenario"] in profile]
    out = ["", "Instructions per phase (image sailopt_profile_fw, the same solves with the counter read "
           "around each phase; firmware/phase_profile.hpp):", "",
           "| phase | " + " | ".join(names) + " |", "|---|" + "--:|" * len(names)]
    for key, label in PHASES:
        cells = []
        for n in names:
            total = profile[n]["instructions"]
            v = profile[n]["phases"][key]
            cells.append(f"{v:,} ({100.0 * v / total:.1f}%)")
        out.append(f"| {label} | " + " | ".join(cells) + " |")
    out.append("| total | " + " | ".join(f"{profile[n]['instructions']:,}" for n in names) + " |")
    out.append("| QP attempts (of them non-convex, repeated) | " + " | ".join(
        f"{profile[n]['phases']['qp_calls']} ({profile[n]['phases']['qp_non_convex']})" for n in names) + " |")
    out.append("| QP instructions in the non-convex attempts | " + " | ".join(
        f"{profile[n]['phases']['qp_non_convex_instructions']:,}" for n in names) + " |")
    return out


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


def fmt_evals(e):
    f, d = e["function_evaluations"], e["derivative_evaluations"]
    return "n/a" if f < 0 else f"{f} / {d}"


def timing_table(report):
    out = [
        "| scenario | solver | status | iter. | f,c / derivative evals | objective | median wall [us] "
        "| median CPU [us] | wall / SQP | CPU / SQP | stationarity | feasibility | complementarity |",
        "|---|---|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|",
    ]
    for r in report["scenarios"]:
        sqp = r["sqp"]
        for key, label in SOLVERS:
            e, k = r[key], r[key]["kkt"]
            out.append(
                f"| {r['scenario']} | {label} | {e['status']} | {e['iterations']} | {fmt_evals(e)} "
                f"| {e['objective']:.10f} | {e['median_wall_us']:,.0f} | {e['median_cpu_us']:,.0f} "
                f"| {e['median_wall_us'] / sqp['median_wall_us']:.1f}x "
                f"| {e['median_cpu_us'] / sqp['median_cpu_us']:.1f}x "
                f"| {k['stationarity']:.1e} | {k['feasibility']:.1e} | {k['complementarity']:.1e} |")
    return out


def targets(report):
    out = []
    for key, target in TARGETS.items():
        for r in report["scenarios"]:
            cpu = r[key]["median_cpu_us"] / r["sqp"]["median_cpu_us"]
            wall = r[key]["median_wall_us"] / r["sqp"]["median_wall_us"]
            verdict = "met" if min(cpu, wall) >= target else f"MISSED (by a factor {target / min(cpu, wall):.1f})"
            out.append(f"- {r['scenario']}: sailopt's SQP is {cpu:.1f}x (CPU) / {wall:.1f}x (wall) faster "
                       f"than {key}; target {target:g}x: {verdict}.")
    ch = next((r for r in report["scenarios"] if r["scenario"] == "close-hauled"), None)
    if ch:
        per = {k: ch[k]["median_cpu_us"] / max(ch[k]["iterations"], 1) for k in ("sqp", "nlopt_slsqp")}
        out += ["", f"Close-hauled is 12 variables and 10 equalities, so per-iteration overhead decides: "
                f"sailopt takes {ch['sqp']['iterations']} iterations of {per['sqp']:.0f} us CPU each "
                f"(condensing, the exact RK4 Hessian by AD, its QP), SLSQP {ch['nlopt_slsqp']['iterations']} "
                f"of {per['nlopt_slsqp']:.0f} us (a BFGS update and a small LSQ subproblem). The SQP's "
                "advantage there is its iteration count only; structure exploitation has nothing to gain "
                "on one interval. On tack7 SLSQP's time is that of a run to another local optimum "
                "(its objective in the table)."]
    return out


def robustness_table(report):
    out = [
        "| set | starts | sailopt SQP | Ipopt (user) | NLopt SLSQP | best-known vmg | reached it: SQP / Ipopt / SLSQP |",
        "|---|--:|--:|--:|--:|--:|--:|",
    ]
    for r in report["robustness"]:
        cells = [f"{100 * r[k]['converged_fraction']:.1f}%" for k in ("sqp", "ipopt", "nlopt_slsqp")]
        best = " / ".join(f"{100 * r[k]['best_fraction']:.1f}%" for k in ("sqp", "ipopt", "nlopt_slsqp"))
        out.append(f"| {r['set']} | {r['starts']} | {' | '.join(cells)} | {r['best_known_vmg']:.6f} | {best} |")
    out += ["", "Failure statuses per set and solver (count):", ""]
    for r in report["robustness"]:
        for k in ("sqp", "ipopt", "nlopt_slsqp"):
            counts = ", ".join(f"{n} {c}" for n, c in sorted(r[k]["status_counts"].items()))
            out.append(f"- {r['set']}, {k}: {counts}")
    return out


def firmware_table(report):
    img = report.get("firmware_image")
    if not img:
        return ["Firmware: not run (FIRMWARE_ELF none)."]
    out = ["| scenario | FW status | FW iter. | FW instructions | FW stack peak [B] |", "|---|---|--:|--:|--:|"]
    for r in report["scenarios"]:
        fw = r.get("firmware") or {}
        out.append(f"| {r['scenario']} | {fw.get('status', 'missing')} | {fw.get('iterations', '-')} "
                   f"| {fw.get('instructions', 0):,} | {fw.get('stack_peak_bytes', 0):,} |")
    out += ["", f"Firmware image: flash {img['flash_bytes']:,} B (.isr_vector .text .rodata .ARM.exidx "
            f".init_array .fini_array .data ...), static RAM {img['static_ram_bytes']:,} B (.data + .bss), "
            f"stack reserved {img['stack_reserved_bytes']:,} B. QEMU run ended with "
            f"{report['firmware_verdict']}. Instructions (QEMU -icount), not cycles."]
    return out + phase_table(report)


def markdown(report):
    m = report["machine"]
    load0, load1 = m["load_average_1_5_15"], report["load_average_at_end_1_5_15"]
    out = [
        "## sailopt benchmark",
        "",
        f"Machine: {m['cpu']}, {m['cores']} cores, {m['os']}; load average "
        f"{' / '.join(str(x) for x in load0)} (1/5/15 min) at the start, "
        f"{' / '.join(str(x) for x in load1)} at the end.  ",
        f"Date: {report['date']}. Host build: {m['host_build_type']}, {m['compiler']}. "
        f"{m['qemu']}. Source: git {m['git_commit']}. Ipopt {m['ipopt']}, NLopt {m['nlopt']} (Debian).",
        "",
        "All solvers on the same NLP object with the same exact first derivatives (Ipopt also the "
        "same exact Hessian, with the OCP's sparsity; SLSQP builds its own BFGS Hessian), from the "
        "paper's initial guesses, in one run. Time per solve around the whole solver call as a user "
        "makes it (Ipopt: creating its application and setting options; NLopt: creating its "
        "optimiser); median over the repeats, wall clock and CPU time of the solving thread "
        f"(SQP {report['repeats']['sqp']} repeats, peers {report['repeats']['peers']}). KKT "
        "residuals by one independent function on the dense NLP (host/kkt.hpp), unscaled infinity "
        "norms; for SLSQP, which returns no multipliers, at least-squares multipliers of its active "
        "set (host/nlopt_solver.hpp). The SQP does not count its evaluations (n/a).",
        "",
        "Settings. Ipopt, user: its defaults (tol 1e-8, mu_init 0.1, bound_relax_factor 1e-8, "
        "acceptable exit), except tack10: mu_init 1e-2, because with the default its iterates "
        "diverge from appendix B (Maximum_Iterations_Exceeded after 3000 iterations, measured); 1e-2 "
        "is not used elsewhere (it takes close-hauled to another KKT point). Ipopt, cross-check: tol 1e-10, mu_init as above, "
        "bound_relax_factor 0, no acceptable exit (compares KKT points digit by digit). NLopt SLSQP: "
        "ftol_rel 1e-12, xtol_rel 1e-10, constraint tolerance 1e-10 per row (reaches the SQP's "
        "objective to 12 digits on close-hauled and tack10; from appendix B it takes tack7 to another "
        "local optimum at every tolerance tried). sailopt SQP: SqpSettings defaults.",
        "",
    ]
    out += timing_table(report)
    out += ["", "Targets, the smaller of the CPU and wall ratios:", ""] + targets(report)
    if max(load0[0], load1[0]) > m["cores"]:
        out += ["", "The load average exceeded the core count: wall times include waiting for a CPU, "
                "and a long solve waits more often than a short one. The CPU-time ratio is the "
                "steadier figure."]
    out += ["", "### Robustness", "",
            f"{report['robustness'][0]['starts']} seeded starts per set (seed "
            f"{report['robustness'][0]['seed']}): the paper's controls perturbed by up to +-50% of each "
            "bound's half-width (host/multistart.hpp's perturbation), states re-simulated "
            "(\"consistent\"); \"infeasible start\": the same starts with z0's velocities also scaled "
            "by 1 +- 30%, not re-simulated (host/multistart.hpp's robustness_options, the sets of "
            "tests/robustness). Converged = the solver reports success (SQP: solved; "
            "Ipopt: Solve_Succeeded or Solved_To_Acceptable_Level; SLSQP: SUCCESS, FTOL_REACHED or "
            "XTOL_REACHED) and the independent check on the dense NLP (host/kkt.hpp) agrees: for the "
            "peers the constraint violation <= 1e-6; for sailopt's SQP every KKT residual within its "
            "tolerances (stationarity 1e-8, feasibility and complementarity 1e-9), a stricter test. "
            "Reached the best-known optimum: converged with |vmg - best| <= 1e-5 m/s. Same settings "
            "as above.",
            ""]
    out += robustness_table(report)
    out += ["", "### Firmware", ""] + firmware_table(report)
    out += ["", "Commands:", ""]
    out += [f"    {c}" for c in report["commands"]]
    return "\n".join(out) + "\n"


def render(json_path, out_dir):
    """Re-renders benchmark.md from a benchmark.json of an earlier run (no new measurement)."""
    with open(json_path) as f:
        report = json.load(f)
    md = markdown(report)
    with open(os.path.join(out_dir, "benchmark.md"), "w") as f:
        f.write(md)
    sys.stdout.write(md)


def main():
    if len(sys.argv) >= 3 and sys.argv[1] == "--render":
        render(sys.argv[2], sys.argv[3] if len(sys.argv) > 3 else os.path.dirname(sys.argv[2]))
        return
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("host_build")
    p.add_argument("elf")
    p.add_argument("out_dir", nargs="?", default=os.path.join("build", "report"))
    p.add_argument("--sqp-repeats", type=int, default=101)
    p.add_argument("--peer-repeats", type=int, default=11)
    p.add_argument("--starts", type=int, default=200)
    a = p.parse_args()
    bench = os.path.join(a.host_build, "host", "sailopt_bench")
    if not os.access(bench, os.X_OK):
        sys.exit(f"run_benchmark: no {bench}; build it: cmake --build {a.host_build} --target sailopt_bench")
    if a.elf != "none" and not os.path.exists(a.elf):
        sys.exit(f"run_benchmark: no firmware image {a.elf}")

    commands = [shlex.join(["host/bench/run_benchmark.sh"] + sys.argv[1:])]
    report = {"date": datetime.datetime.now().astimezone().isoformat(timespec="seconds"),
              "machine": machine(a.host_build), "commands": commands,
              "repeats": {"sqp": a.sqp_repeats, "peers": a.peer_repeats}}
    report["machine"]["ipopt"] = first_line(["pkg-config", "--modversion", "ipopt"])
    report["machine"]["nlopt"] = first_line(["pkg-config", "--modversion", "nlopt"])
    host = json_lines(run([bench, "--sqp-repeats", str(a.sqp_repeats),
                           "--peer-repeats", str(a.peer_repeats)], commands))
    report["robustness"] = json_lines(run([bench, "--robustness", str(a.starts)], commands))
    if a.elf != "none":
        fw_out = run([os.path.join(REPO, "cross", "qemu-run.sh"), a.elf], commands)
        firmware = scenario_lines(fw_out)
        tail = [line.strip() for line in fw_out.splitlines() if line.strip() in ("DONE", "PASS", "FAIL")]
        report["firmware_verdict"] = " ".join(tail) or "no DONE line"
        report["firmware_image"] = image_size(a.elf, commands)
        for r in host:
            r["firmware"] = firmware.get(r["scenario"])
        profile_elf = os.path.join(os.path.dirname(a.elf), "sailopt_profile_fw.elf")
        if os.path.exists(profile_elf):
            report["firmware_phases"] = scenario_lines(
                run([os.path.join(REPO, "cross", "qemu-run.sh"), profile_elf], commands))
    report["scenarios"] = host
    report["load_average_at_end_1_5_15"] = [round(x, 2) for x in os.getloadavg()]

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
