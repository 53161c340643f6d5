#!/usr/bin/python3
"""Plots one shape transformation from a TransformLog CSV (htetro experiment
--reshape --plot-dir, htetro sim --reshape --plot): (a) the block outlines
(squares of side l, rotated) at several instants of each hinge move, (b) the
true hinge angles and the firmware's estimate against time, (c) the limit
switches and magnets of sets 0..6 against time (stepped).

usage: plot_transform.py CSV PNG [--side METRES] [--title TEXT]
"""
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_common  # noqa: E402  (selects the Agg backend)

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Polygon  # noqa: E402

PHASE_DONE = 4
SNAPSHOTS_PER_MOVE = 4  # instants drawn per move, its start and end included
SETS = 7


def parse_args(argv):
    if len(argv) < 3:
        return None
    opts = {"csv": argv[1], "png": argv[2], "side": 0.25, "title": ""}
    k = 3
    while k < len(argv):
        if argv[k] == "--side" and k + 1 < len(argv):
            opts["side"] = float(argv[k + 1])
        elif argv[k] == "--title" and k + 1 < len(argv):
            opts["title"] = argv[k + 1]
        else:
            return None
        k += 2
    return opts


def moves(c):
    """[(first row, last row)] of each hinge move: a move starts where the
    phase leaves idle/done and ends at the next done (or the log's end)."""
    out = []
    start = None
    n = len(c["t"])
    for i in range(n):
        p = int(c["phase"][i])
        running = 0 < p < PHASE_DONE
        if running and start is None:
            start = max(i - 1, 0)
        elif not running and start is not None:
            out.append((start, i))
            start = None
    if start is not None:
        out.append((start, n - 1))
    return out


def square(x, y, theta_deg, side):
    h = side / 2
    c, s = math.cos(math.radians(theta_deg)), math.sin(math.radians(theta_deg))
    return [(x + c * dx - s * dy, y + s * dx + c * dy) for dx, dy in ((-h, -h), (h, -h), (h, h), (-h, h))]


def draw_blocks(ax, c, side, spans):
    colors = ["tab:blue", "tab:orange", "tab:green", "tab:red"]
    instants = []
    for m, (a, b) in enumerate(spans):
        for k in range(SNAPSHOTS_PER_MOVE):
            instants.append((m, a + (b - a) * k // (SNAPSHOTS_PER_MOVE - 1), k))
    if not instants:
        instants = [(0, 0, SNAPSHOTS_PER_MOVE - 1)]
    last_row = len(c["t"]) - 1
    for m, i, k in instants:
        final = k == SNAPSHOTS_PER_MOVE - 1
        for blk in range(4):
            pts = square(c["x%d" % (blk + 1)][i], c["y%d" % (blk + 1)][i], c["theta%d" % (blk + 1)][i], side)
            fill = final and m == len(spans) - 1
            ax.add_patch(Polygon(pts, closed=True, fill=fill, alpha=0.35 if fill else 1.0,
                                 edgecolor=colors[blk], facecolor=colors[blk],
                                 linewidth=1.6 if final else 0.7, linestyle="-" if final else ":"))
    # The start shape, dashed grey, and block numbers at the end.
    for blk in range(4):
        pts = square(c["x%d" % (blk + 1)][0], c["y%d" % (blk + 1)][0], c["theta%d" % (blk + 1)][0], side)
        ax.add_patch(Polygon(pts, closed=True, fill=False, edgecolor="grey", linestyle="--", linewidth=1.0))
        ax.text(c["x%d" % (blk + 1)][last_row], c["y%d" % (blk + 1)][last_row], str(blk + 1), ha="center",
                va="center", fontsize=10, weight="bold", color=colors[blk])
    xs = [c["x%d" % (b + 1)][i] for b in range(4) for i in range(len(c["t"]))]
    ys = [c["y%d" % (b + 1)][i] for b in range(4) for i in range(len(c["t"]))]
    ax.set_xlim(min(xs) - side, max(xs) + side)
    ax.set_ylim(min(ys) - side, max(ys) + side)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title("(a) blocks: start dashed grey, %d instants per move dotted,\nend of each move solid, final filled"
                 % SNAPSHOTS_PER_MOVE, fontsize=9)
    ax.plot([], [], color="grey", linestyle="--", label="start")
    for blk in range(4):
        ax.plot([], [], color=colors[blk], label="block %d" % (blk + 1))
    ax.legend(loc="best", fontsize=7)
    ax.grid(True, alpha=0.3)


def draw_hinges(ax, c, spans):
    t = c["t"]
    for k, col in enumerate(["tab:purple", "tab:brown", "tab:cyan"]):
        ax.plot(t, c["h%d" % (k + 1)], color=col, label="h%d true" % (k + 1))
    # The estimate is of the moving hinge only: drawn during the moves.
    est = [float("nan")] * len(t)
    for a, b in spans:
        for i in range(a + 1, b + 1):
            est[i] = c["estimate"][i]
    ax.plot(t, est, color="black", linestyle="--", linewidth=1.0, label="estimate (moving hinge)")
    for a, b in spans:
        ax.axvspan(t[a], t[b], color="0.92", zorder=0)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("hinge angle [deg]")
    ax.set_yticks(range(0, 181, 45))
    ax.set_title("(b) hinge angles (moves shaded)", fontsize=9)
    ax.legend(loc="best", fontsize=7)
    ax.grid(True, alpha=0.4)


def draw_sets(ax, c):
    t = c["t"]
    for k in range(SETS):
        base = 2 * k
        sw = [base + 0.8 * ((int(v) >> k) & 1) for v in c["switches"]]
        mg = [base + 0.1 + 0.8 * ((int(v) >> k) & 1) for v in c["magnets"]]
        ax.step(t, mg, where="post", color="tab:red", linewidth=1.2, label="magnet on" if k == 0 else None)
        ax.step(t, sw, where="post", color="tab:blue", linewidth=1.2, linestyle="--",
                label="switch closed" if k == 0 else None)
    ax.set_yticks([2 * k + 0.45 for k in range(SETS)])
    ax.set_yticklabels(["set %d" % k for k in range(SETS)])
    ax.set_ylim(-0.5, 2 * SETS)
    ax.set_xlabel("time [s]")
    ax.set_title("(c) limit switches and magnets (high = closed / on)", fontsize=9)
    ax.legend(loc="upper right", fontsize=7)
    ax.grid(True, axis="x", alpha=0.4)


def main():
    opts = parse_args(sys.argv)
    if opts is None:
        print(__doc__, file=sys.stderr)
        return 2
    c = plot_common.read_log(opts["csv"])
    if not c.get("t"):
        print("plot_transform.py: %s: no rows" % opts["csv"], file=sys.stderr)
        return 2
    spans = moves(c)
    fig = plt.figure(figsize=(14, 5.5))
    gs = fig.add_gridspec(1, 3, width_ratios=[1.1, 1.2, 1.2])
    draw_blocks(fig.add_subplot(gs[0]), c, opts["side"], spans)
    draw_hinges(fig.add_subplot(gs[1]), c, spans)
    draw_sets(fig.add_subplot(gs[2]), c)
    title = opts["title"] or os.path.basename(opts["csv"])
    fig.suptitle("hTetro transformation " + title)
    fig.tight_layout()
    fig.savefig(opts["png"], dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
