#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause
"""The channel beat's closed loop: track in the channel with bow and sail
arrows and the wind, and the firmware's instructions per step.

usage: plot_mpc.py HOST_CSV FIRMWARE_LINES OUT_PNG
HOST_CSV from `sailopt mpc --csv`, FIRMWARE_LINES the output of sailopt_mpc_fw.elf."""
import csv, json, math, sys

try:
    import matplotlib
except ImportError:
    sys.exit(f"plot_mpc: no matplotlib for {sys.executable}; "
             "install python3-matplotlib, or run it with build/host/sailopt-python")

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def draw_track(ax, rows, lo, hi):
    """The part of the track with lo <= p_x < hi: channel, track, tack starts,
    every 5th step's bow (green), sail chord (orange) and true wind (cyan)."""
    part = [r for r in rows if lo <= float(r["px"]) < hi]
    ax.axhline(20, color="k", lw=1.5)
    ax.axhline(-20, color="k", lw=1.5, label="channel |p_y| = W/2")
    ax.plot([float(r["px"]) for r in part], [float(r["py"]) for r in part], "b-", lw=1, label="track (host)")
    tacks = [r for r in part if r["tack_start"] == "1"]
    ax.plot([float(r["px"]) for r in tacks], [float(r["py"]) for r in tacks], "rx", ms=7,
            label="tack start taken by the optimiser")
    for r in part[::5]:
        x, y = float(r["px"]), float(r["py"])
        heading = math.atan2(float(r["vy"]), float(r["vx"])) + float(r["gamma"])
        ax.arrow(x, y, 4 * math.cos(heading), 4 * math.sin(heading), color="g", width=0.25, length_includes_head=True)
        # The sail's chord from the mast aft: the apparent wind s = w - v
        # turned by the angle of attack alpha (positive on starboard, v_y > 0).
        s = math.atan2(float(r["wind_y"]) - float(r["vy"]), float(r["wind_x"]) - float(r["vx"]))
        chord = s + float(r["alpha"])
        ax.plot([x, x + 3 * math.cos(chord)], [y, y + 3 * math.sin(chord)], color="orange", lw=2)
    for r in part[::20]:
        ax.arrow(float(r["px"]), 26, 1.2 * float(r["wind_x"]), 1.2 * float(r["wind_y"]), color="c", width=0.2)
    ax.plot([], [], "g-", label="bow"); ax.plot([], [], "-", color="orange", label="sail chord (mast to leech)")
    ax.plot([], [], "c-", label="true wind (x1.2 s)")
    ax.set_xlim(lo - 8, hi + 8); ax.set_ylim(-24, 32)
    ax.set_ylabel("p_y (m)"); ax.set_aspect("equal")


def main(host_csv, fw_lines, out_png):
    rows = list(csv.DictReader(open(host_csv)))
    steps = [json.loads(l) for l in open(fw_lines) if l.startswith('{"step"')]
    end = max(float(r["px"]) for r in rows)
    fig, axes = plt.subplots(3, 1, figsize=(13, 10), gridspec_kw={"height_ratios": [1.2, 1.2, 1]})
    draw_track(axes[0], rows, -5, end / 2)
    draw_track(axes[1], rows, end / 2, end + 1)
    axes[0].legend(fontsize=7, loc="upper center", ncol=6, bbox_to_anchor=(0.5, 1.35))
    axes[1].set_xlabel("p_x (m), upwind")
    bx = axes[2]
    bx.plot([s["step"] for s in steps], [s["instructions"] / 1e6 for s in steps], "r.", ms=3, label="SQP step")
    bx.axhline(3, color="k", ls="--", label="budget 3 M")
    bx.set_xlabel("control step (0.3 s)"); bx.set_ylabel("instructions (M), Cortex-M7 QEMU"); bx.legend()
    fig.tight_layout(); fig.savefig(out_png, dpi=110)
    print(out_png)


if __name__ == "__main__":
    main(*sys.argv[1:4])
