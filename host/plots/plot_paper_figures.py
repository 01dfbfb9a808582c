#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause
"""Figures 4-7 of the paper (Wierer, "Modelling and Optimal Control of a
Sailboat") from sailopt's own solutions.

usage: plot_paper_figures.py SAILOPT_BINARY OUTPUT_DIR

Runs `SAILOPT_BINARY solve tack10 --csv ...` and the same for tack7, and
writes into OUTPUT_DIR:
  fig4_lift_coefficient.png      C_L by (13) and (14), computed here
  fig5_trajectory_SCENARIO.png   p_x, p_y with bow and sail direction arrows
  fig6_angles_SCENARIO.png       alpha, gamma (deg) and omega (deg/s)
  fig7_velocity_SCENARIO.png     v_x, v_y and |v| (m/s)
plus the CSV files it plotted. Needs only Python 3 and matplotlib (Debian:
python3-matplotlib); run it with build/host/sailopt-python, the
interpreter CMake found with matplotlib.
"""
import csv
import math
import os
import subprocess
import sys

try:
    import matplotlib
except ImportError:
    sys.exit(f"plot_paper_figures: no matplotlib for {sys.executable}; "
             "install python3-matplotlib, or run it with build/host/sailopt-python")

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SCENARIOS = ("tack10", "tack7")
THRESHOLD_DEG = 12.0  # phi_t, (27)


def lift_linear(phi):
    """(13): C_L = 2 pi phi 10/12, phi in radians."""
    return 2.0 * math.pi * phi * 10.0 / 12.0


def lift_stall(phi, phi_t=math.radians(THRESHOLD_DEG)):
    """(14): (13) with stall terms; the exponent is in degrees."""
    per_degree = 360.0 / (2.0 * math.pi)
    return (lift_linear(phi) - math.exp((phi - phi_t) * per_degree)
            + math.exp((-phi - phi_t) * per_degree))


def read_csv(path):
    """Columns of sailopt's CSV as lists of floats (None where empty)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {key: [float(r[key]) if r[key] != "" else None for r in rows] for key in rows[0]}


def solve(sailopt, scenario, out_dir):
    path = os.path.join(out_dir, f"{scenario}.csv")
    subprocess.run([sailopt, "solve", scenario, "--csv", path], check=True,
                   stdout=subprocess.DEVNULL)
    return read_csv(path)


def save(fig, out_dir, name):
    path = os.path.join(out_dir, name)
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    print(path)


def fig4(out_dir):
    deg = [-30.0 + 0.1 * k for k in range(601)]
    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.plot(deg, [lift_linear(math.radians(d)) for d in deg], label="(13): $2\\pi\\phi\\cdot10/12$")
    ax.plot(deg, [lift_stall(math.radians(d)) for d in deg], label="(14): with stall terms")
    for x in (-THRESHOLD_DEG, THRESHOLD_DEG):
        ax.axvline(x, color="gray", linestyle=":", linewidth=1)
    ax.set_ylim(-3.5, 3.5)  # (14) grows like exp(phi in degrees) beyond the threshold
    ax.set_xlim(-30, 30)
    ax.set_xlabel("angle of attack $\\phi$ [deg]")
    ax.set_ylabel("lift coefficient $C_L$ [-]")
    ax.set_title(f"sailopt: lift coefficient, threshold angle $\\phi_t$ = {THRESHOLD_DEG:g} deg")
    ax.grid(True, alpha=0.3)
    ax.legend()
    save(fig, out_dir, "fig4_lift_coefficient.png")


def unit(x, y):
    n = math.hypot(x, y)
    return x / n, y / n


def fig5(d, scenario, out_dir):
    px, py = d["px"], d["py"]
    # Bow direction: the velocity direction turned by gamma (counter-clockwise
    # positive, the same convention as the sail's angle of attack in the CSV).
    bow = []
    for vx, vy, g in zip(d["vx"], d["vy"], d["gamma"]):
        ux, uy = unit(vx, vy)
        bow.append((math.cos(g) * ux - math.sin(g) * uy, math.sin(g) * ux + math.cos(g) * uy))
    sail = [(sx, sy) for sx, sy in zip(d["sail_x"], d["sail_y"]) if sx is not None]
    span = max(max(px) - min(px), max(py) - min(py))
    length = 0.07 * span  # arrow length carries no meaning (paper, Fig. 5)
    aspect = (max(py) - min(py)) / (max(px) - min(px))
    fig, ax = plt.subplots(figsize=(9, min(9.0, 1.5 + 9 * aspect)))
    ax.plot(px, py, "k.-", label="trajectory $p$")
    arrows = dict(angles="xy", scale_units="xy", scale=1, width=0.004)
    ax.quiver(px, py, [b[0] * length for b in bow], [b[1] * length for b in bow],
              color="tab:blue", label="bow direction", **arrows)
    ax.quiver(px[:len(sail)], py[:len(sail)], [s[0] * length for s in sail],
              [s[1] * length for s in sail], color="tab:red", label="sail direction", **arrows)
    ax.set_aspect("equal")
    ax.margins(0.12)
    ax.set_xlabel("$p_x$ [m] (against the wind: +x)")
    ax.set_ylabel("$p_y$ [m]")
    ax.set_title(f"sailopt: spatial trajectory, {scenario} (N = {len(px) - 1})")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")
    save(fig, out_dir, f"fig5_trajectory_{scenario}.png")


def held(t, u):
    """A piecewise-constant control (None at the last node) as step data."""
    values = [v for v in u if v is not None]
    return t[:len(values) + 1], values + values[-1:]


def fig6(d, scenario, out_dir):
    t = d["t"]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.step(*held(t, [math.degrees(a) if a is not None else None for a in d["alpha"]]),
            where="post", label="$\\alpha$ [deg]")
    ax.plot(t, [math.degrees(g) for g in d["gamma"]], "o-", label="$\\gamma$ [deg]")
    ax.step(*held(t, [math.degrees(w) if w is not None else None for w in d["omega"]]),
            where="post", label="$\\omega$ [deg/s]")
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("angle [deg], rate [deg/s]")
    ax.set_title(f"sailopt: angle of attack, bow direction and its rate, {scenario}")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")
    save(fig, out_dir, f"fig6_angles_{scenario}.png")


def fig7(d, scenario, out_dir):
    t = d["t"]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    ax.plot(t, d["vx"], "o-", label="$v_x$")
    ax.plot(t, d["vy"], "s-", label="$v_y$")
    ax.plot(t, [math.hypot(x, y) for x, y in zip(d["vx"], d["vy"])], "^-", label="$|v|$")
    ax.axhline(0.0, color="gray", linewidth=0.8)
    ax.set_xlabel("time t [s]")
    ax.set_ylabel("velocity [m/s]")
    ax.set_title(f"sailopt: boat velocity, {scenario}")
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best")
    save(fig, out_dir, f"fig7_velocity_{scenario}.png")


def main(argv):
    if len(argv) != 3:
        sys.stderr.write(__doc__)
        return 2
    sailopt, out_dir = argv[1], argv[2]
    os.makedirs(out_dir, exist_ok=True)
    fig4(out_dir)
    for scenario in SCENARIOS:
        d = solve(sailopt, scenario, out_dir)
        fig5(d, scenario, out_dir)
        fig6(d, scenario, out_dir)
        fig7(d, scenario, out_dir)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
