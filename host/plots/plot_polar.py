#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause
"""The boat's polar diagram from `sailopt polar --json`.

usage: plot_polar.py SAILOPT_BINARY OUTPUT_PNG [POLAR ARGUMENTS...]

Runs `SAILOPT_BINARY polar POLAR ARGUMENTS --json`, writes its JSON beside
the PNG (same name, .json) and draws boat speed against true wind angle on
polar axes (0 deg: the wind ahead, at the top; the starboard half, as a
sailor draws it), one curve per wind speed, the best-VMG points upwind and
downwind marked. Needs only Python 3 and matplotlib (Debian:
python3-matplotlib); run it with build/host/sailopt-python, the
interpreter CMake found with matplotlib.
"""
import json
import math
import os
import subprocess
import sys

try:
    import matplotlib
except ImportError:
    sys.exit(f"plot_polar: no matplotlib for {sys.executable}; "
             "install python3-matplotlib, or run it with build/host/sailopt-python")

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def run_polar(sailopt, args):
    """The sweep's JSON; the command's own exit status is kept."""
    done = subprocess.run([sailopt, "polar", *args, "--json"], capture_output=True, text=True)
    sys.stderr.write(done.stderr)
    return json.loads(done.stdout), done.returncode


def curves(points):
    """{wind: [(twa_deg, speed)]} of the solved points, angles ascending."""
    by_wind = {}
    for p in points:
        if p["status"] == "solved":
            by_wind.setdefault(p["wind"], []).append((p["twa_deg"], p["speed"]))
    return {w: sorted(c) for w, c in by_wind.items()}


def draw(polar, path):
    fig = plt.figure(figsize=(7, 7))
    ax = fig.add_subplot(projection="polar")
    ax.set_theta_zero_location("N")
    ax.set_theta_direction(-1)
    ax.set_thetamin(0)
    ax.set_thetamax(180)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, (wind, curve) in enumerate(sorted(curves(polar["points"]).items())):
        c = colours[k % len(colours)]
        ax.plot([math.radians(a) for a, _ in curve], [s for _, s in curve], color=c,
                label=f"{wind:g} m/s")
        for key, marker in (("best_upwind", "^"), ("best_downwind", "v")):
            for b in polar[key]:
                if b["wind"] == wind and b["speed"] is not None:
                    ax.plot([math.radians(b["twa_deg"])], [b["speed"]], marker, color=c, markersize=9,
                            markeredgecolor="black")
    ax.plot([], [], "^", color="grey", markeredgecolor="black", label="best VMG upwind")
    ax.plot([], [], "v", color="grey", markeredgecolor="black", label="best VMG downwind")
    ax.set_xlabel("true wind angle (deg); radius: boat speed (m/s)")
    ax.set_title("Polar diagram: best steady boat speed (sailopt, paper model with errata)")
    ax.legend(loc="lower left", bbox_to_anchor=(0.0, 0.0), fontsize=8, title="true wind")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    sailopt, png = sys.argv[1], sys.argv[2]
    os.makedirs(os.path.dirname(os.path.abspath(png)), exist_ok=True)
    polar, status = run_polar(sailopt, sys.argv[3:])
    with open(os.path.splitext(png)[0] + ".json", "w") as f:
        json.dump(polar, f, indent=1)
    draw(polar, png)
    print(png)
    return status


if __name__ == "__main__":
    sys.exit(main())
