#!/usr/bin/python3
"""Plots `htetro experiment --follower --out DIR`: DIR/follower.png, the
paper's segment tracker against the continuous follower on the paper's
course (shape O, each at its default cruise speed): the true centroid paths
with the waypoints and the continuous follower's planned path (left), and the
speed profiles over time, true and planned (right). Reads
DIR/follower_traces.csv and DIR/follower_plan.csv.

usage: plot_follower.py DIR
"""
import csv
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_common  # noqa: E402,F401  (selects the Agg backend)

import matplotlib.pyplot as plt  # noqa: E402

# The paper's course (host/src/course.cpp, default_course()).
WAYPOINTS = [(0.0, 0.0), (0.0, 1.2), (0.5, 1.2), (0.8, 2.5), (0.3, 2.5), (0.0, 5.0)]


def speeds(rows, window=0.2):
    """Centroid speed [m/s] by central differences over +-window/2 s."""
    t = [r[0] for r in rows]
    out = []
    j0 = j1 = 0
    for k, tk in enumerate(t):
        while t[j0] < tk - window / 2:
            j0 += 1
        while j1 + 1 < len(t) and t[j1 + 1] <= tk + window / 2:
            j1 += 1
        dt = t[j1] - t[j0]
        if dt <= 0:
            out.append(0.0)
            continue
        out.append(math.hypot(rows[j1][1] - rows[j0][1], rows[j1][2] - rows[j0][2]) / dt)
    return out


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    d = sys.argv[1]
    tracks = {}
    with open(os.path.join(d, "follower_traces.csv"), newline="") as f:
        for r in csv.DictReader(f):
            tracks.setdefault(r["follower"], []).append((float(r["t_s"]), float(r["x_m"]), float(r["y_m"])))
    with open(os.path.join(d, "follower_plan.csv"), newline="") as f:
        plan = [(float(r["t_s"]), float(r["x_m"]), float(r["y_m"]), float(r["v_mps"])) for r in csv.DictReader(f)]
    style = {"segments": ("tab:orange", "segment tracker (paper)"), "continuous": ("tab:blue", "continuous follower")}
    fig, (ax_p, ax_v) = plt.subplots(1, 2, figsize=(12, 6), gridspec_kw={"width_ratios": [1, 1.6]})
    ax_p.plot([p[1] for p in plan], [p[2] for p in plan], color="0.6", lw=3, alpha=0.6, label="continuous: planned path")
    for name, rows in tracks.items():
        color, label = style.get(name, ("k", name))
        ax_p.plot([r[1] for r in rows], [r[2] for r in rows], color=color, lw=1.2, label=label)
        v = speeds(rows)
        ax_v.plot([r[0] for r in rows], v, color=color, lw=1.0,
                  label="%s: %.1f s" % (label, rows[-1][0] if rows else 0.0))
    ax_v.plot([p[0] for p in plan], [p[3] for p in plan], color="0.4", ls="--", lw=1.0,
              label="continuous: planned v(t) (Track time only)")
    ax_p.plot([w[0] for w in WAYPOINTS], [w[1] for w in WAYPOINTS], "k+", ms=10, mew=1.5, label="waypoints")
    ax_p.set_aspect("equal")
    ax_p.set_xlabel("x [m]")
    ax_p.set_ylabel("y [m]")
    ax_p.set_title("true centroid paths, shape O")
    ax_p.legend(loc="lower right", fontsize=8)
    ax_p.grid(alpha=0.3)
    ax_v.set_xlabel("t [s]")
    ax_v.set_ylabel("centroid speed [m/s]")
    ax_v.set_title("speed profiles (true: 0.2 s central differences)")
    ax_v.legend(loc="upper right", fontsize=8)
    ax_v.grid(alpha=0.3)
    fig.tight_layout()
    out = os.path.join(d, "follower.png")
    fig.savefig(out, dpi=110)
    print(out)
    return 0


if __name__ == "__main__":
    sys.exit(main())
