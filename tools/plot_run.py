#!/usr/bin/python3
"""Plots one `htetro sim` log: trajectory, errors, steering angles, wheel rates.

usage: plot_run.py LOG.csv OUT.png [--title TEXT] [--waypoints "x,y;x,y;..."]
The waypoints (start first) draw the reference straight segments.
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_common import break_wraps, parse_waypoints, read_log  # noqa: E402

import matplotlib.pyplot as plt  # noqa: E402

COLORS = ["tab:blue", "tab:orange", "tab:green", "tab:red"]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("log")
    ap.add_argument("out")
    ap.add_argument("--title", default="htetro sim")
    ap.add_argument("--waypoints", default="")
    a = ap.parse_args()
    d = read_log(a.log)
    t = d["t"]
    fig, ax = plt.subplots(2, 2, figsize=(13, 9))
    fig.suptitle(a.title)

    p = ax[0][0]
    if a.waypoints:
        w = parse_waypoints(a.waypoints)
        p.plot([q[0] for q in w], [q[1] for q in w], "k--", lw=1, label="reference segments")
        p.plot([q[0] for q in w[1:]], [q[1] for q in w[1:]], "rx", ms=9, mew=2, label="waypoints")
    p.plot(d["x"], d["y"], "b-", lw=1.5, label="centroid (true)")
    p.plot(d["pose_x"], d["pose_y"], ".", color="0.6", ms=1, label="tracker estimate")
    p.set_xlabel("X [m]")
    p.set_ylabel("Y [m]")
    p.set_aspect("equal", adjustable="box")
    p.set_title("trajectory")
    p.grid(True)
    p.legend(fontsize=8)

    p = ax[0][1]
    p.plot(t, [v * 100 for v in d["ex"]], label="cross-track error X")
    p.plot(t, [v * 100 for v in d["ey"]], label="cross-track error Y")
    slip = [max(d["slip%d" % i][k] for i in range(1, 5)) * 100 for k in range(len(t))]
    p.plot(t, slip, color="0.5", lw=0.8, label="max module slip speed [cm/s]")
    p.set_xlabel("t [s]")
    p.set_ylabel("error [cm] / slip [cm/s]")
    p.set_title("position error against the reference segment, and slip")
    p.grid(True)
    p.legend(fontsize=8)

    p = ax[1][0]
    for i in range(1, 5):
        c = COLORS[i - 1]
        p.plot(t, break_wraps([math.degrees(v) for v in d["beta%d" % i]]), color=c, lw=1.2, label="beta%d (true)" % i)
        p.plot(t, break_wraps([math.degrees(v) for v in d["beta%d_d" % i]]), color=c, lw=0.8, ls="--",
               label="beta%d_d" % i)
    p.set_xlabel("t [s]")
    p.set_ylabel("steering angle [deg]")
    p.set_title("steering angles (solid: true, dashed: target)")
    p.grid(True)
    p.legend(fontsize=7, ncol=4)

    p = ax[1][1]
    for i in range(1, 5):
        c = COLORS[i - 1]
        p.plot(t, d["wl%d" % i], color=c, lw=1, label="wl%d" % i)
        p.plot(t, d["wr%d" % i], color=c, lw=1, ls=":", label="wr%d" % i)
    p.set_xlabel("t [s]")
    p.set_ylabel("wheel rate [rad/s]")
    p.set_title("wheel rates (actual; solid left, dotted right)")
    p.grid(True)
    p.legend(fontsize=7, ncol=4)

    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
