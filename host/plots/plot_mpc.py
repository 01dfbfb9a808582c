#!/usr/bin/env python3
"""The channel beat's closed loop: track in the channel with bow and sail
arrows and the wind, and the firmware's instructions per step.

usage: plot_mpc.py HOST_CSV FIRMWARE_LINES OUT_PNG
HOST_CSV from `sailopt mpc --csv`, FIRMWARE_LINES the output of sailopt_mpc_fw.elf."""
import csv, json, math, sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def main(host_csv, fw_lines, out_png):
    rows = list(csv.DictReader(open(host_csv)))
    steps = [json.loads(l) for l in open(fw_lines) if l.startswith('{"step"')]
    px = [float(r["px"]) for r in rows]
    py = [float(r["py"]) for r in rows]
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(11, 8), gridspec_kw={"height_ratios": [2, 1]})
    ax.plot(px, py, "b-", lw=1, label="track (host)")
    tacks = [r for r in rows if r["tack_start"] == "1"]
    ax.plot([float(r["px"]) for r in tacks], [float(r["py"]) for r in tacks], "rx", ms=6,
            label="tack start taken by the optimiser")
    ax.axhline(20, color="k", lw=1.5)
    ax.axhline(-20, color="k", lw=1.5, label="channel |p_y| = W/2")
    for r in rows[::10]:
        x, y = float(r["px"]), float(r["py"])
        heading = math.atan2(float(r["vy"]), float(r["vx"])) + float(r["gamma"])
        ax.arrow(x, y, 4 * math.cos(heading), 4 * math.sin(heading), color="g", width=0.15)
        # The sail's chord from the mast aft: the apparent wind s = w - v
        # turned by the angle of attack alpha (positive on starboard, v_y > 0).
        s = math.atan2(float(r["wind_y"]) - float(r["vy"]), float(r["wind_x"]) - float(r["vx"]))
        chord = s + float(r["alpha"])
        ax.arrow(x, y, 3 * math.cos(chord), 3 * math.sin(chord), color="orange", width=0.1)
        ax.arrow(x, y + 25, 1.2 * float(r["wind_x"]), 1.2 * float(r["wind_y"]), color="c", width=0.1)
    ax.plot([], [], "g-", label="bow"); ax.plot([], [], "-", color="orange", label="sail chord (mast to leech)")
    ax.plot([], [], "c-", label="true wind")
    ax.set_xlabel("p_x (m), upwind"); ax.set_ylabel("p_y (m)"); ax.set_aspect("equal"); ax.legend(fontsize=7, loc="lower right")
    bx.plot([s["step"] for s in steps], [s["instructions"] / 1e6 for s in steps], "r.", ms=3)
    bx.axhline(3, color="k", ls="--", label="budget 3 M")
    bx.set_xlabel("control step (0.3 s)"); bx.set_ylabel("instructions (M), Cortex-M7 QEMU"); bx.legend()
    fig.tight_layout(); fig.savefig(out_png, dpi=110)
    print(out_png)


if __name__ == "__main__":
    main(*sys.argv[1:4])
