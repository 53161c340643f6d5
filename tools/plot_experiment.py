#!/usr/bin/python3
"""Plots `htetro experiment --out DIR`: DIR/trajectories.png (the seven
trajectories against the reference, paper Fig. 7 style), DIR/steering.png
(steering angles) and DIR/wheels.png (wheel rates), from DIR/<shape>.csv and
DIR/course.csv.

usage: plot_experiment.py DIR
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_common import break_wraps, read_course, read_log  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402

SHAPES = "ILZOTSJ"
COLORS = ["tab:blue", "tab:orange", "tab:green", "tab:red"]


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    d = sys.argv[1]
    course = read_course(os.path.join(d, "course.csv"))
    logs = {s: read_log(os.path.join(d, s + ".csv")) for s in SHAPES
            if os.path.exists(os.path.join(d, s + ".csv"))}

    fig, ax = plt.subplots(1, len(logs), figsize=(2.3 * len(logs), 6), sharey=True)
    for p, (s, g) in zip(ax, logs.items()):
        p.plot([q[0] for q in course], [q[1] for q in course], "k--", lw=1, label="reference")
        p.plot([q[0] for q in course[1:]], [q[1] for q in course[1:]], "rx", ms=7, mew=2, label="waypoints")
        p.plot(g["x"], g["y"], "b-", lw=1.3, label="centroid")
        p.set_title("shape %s" % s)
        p.set_xlabel("X [m]")
        p.set_xlim(-0.3, 1.1)
        p.set_aspect("equal", adjustable="box")
        p.grid(True)
    ax[0].set_ylabel("Y [m]")
    ax[0].legend(fontsize=7, loc="upper right")
    fig.suptitle("Trajectories of the seven shapes against the reference (default disturbed simulation)")
    fig.tight_layout()
    fig.savefig(os.path.join(d, "trajectories.png"), dpi=110)
    plt.close(fig)

    for name, title, ylabel, series in (
        ("steering.png", "Steering angles (solid: true beta_i, dashed: target beta_i,d)", "steering angle [deg]",
         lambda g, i: (break_wraps([math.degrees(v) for v in g["beta%d" % i]]), break_wraps([math.degrees(v) for v in g["beta%d_d" % i]]))),
        ("wheels.png", "Wheel rates (solid: left, dotted: right)", "wheel rate [rad/s]",
         lambda g, i: (g["wl%d" % i], g["wr%d" % i])),
    ):
        fig, ax = plt.subplots(len(logs), 1, figsize=(12, 2.0 * len(logs)), sharex=True)
        for p, (s, g) in zip(ax, logs.items()):
            for i in range(1, 5):
                a, b = series(g, i)
                p.plot(g["t"], a, color=COLORS[i - 1], lw=1, label="module %d" % i)
                p.plot(g["t"], b, color=COLORS[i - 1], lw=0.8, ls="--" if name == "steering.png" else ":")
            p.set_ylabel(ylabel, fontsize=8)
            p.set_title("shape %s" % s, fontsize=9)
            p.grid(True)
        ax[0].legend(fontsize=7, ncol=4, loc="upper right")
        ax[-1].set_xlabel("t [s]")
        fig.suptitle(title)
        fig.tight_layout()
        fig.savefig(os.path.join(d, name), dpi=100)
        plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
