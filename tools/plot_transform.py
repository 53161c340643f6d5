#!/usr/bin/python3
"""Plots one shape transformation from a TransformLog CSV (htetro experiment
--reshape --plot-dir, htetro sim --reshape --plot): top row, one panel per
hinge move with the block outlines (squares of side l, rotated, world frame)
at its start, two instants between and its end; bottom row, the true hinge
angles and the firmware's estimate against time, and the limit switches and
magnets of sets 0..6 against time (stepped).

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


COLORS = ["tab:blue", "tab:orange", "tab:green", "tab:red"]


def block_limits(c, side):
    xs = [v for b in range(4) for v in c["x%d" % (b + 1)]]
    ys = [v for b in range(4) for v in c["y%d" % (b + 1)]]
    return (min(xs) - side, max(xs) + side), (min(ys) - side, max(ys) + side)


def outline(ax, c, i, blk, side, **kw):
    pts = square(c["x%d" % (blk + 1)][i], c["y%d" % (blk + 1)][i], c["theta%d" % (blk + 1)][i], side)
    ax.add_patch(Polygon(pts, closed=True, **kw))


def draw_move(ax, c, side, span, number, limits):
    """One move: its start dashed, instants between dotted, its end filled."""
    a, b = span
    for blk in range(4):
        outline(ax, c, a, blk, side, fill=False, edgecolor=COLORS[blk], linestyle="--", linewidth=1.0)
        for k in range(1, SNAPSHOTS_PER_MOVE - 1):
            i = a + (b - a) * k // (SNAPSHOTS_PER_MOVE - 1)
            outline(ax, c, i, blk, side, fill=False, edgecolor=COLORS[blk], linestyle=":", linewidth=0.9)
        outline(ax, c, b, blk, side, fill=True, alpha=0.35, edgecolor=COLORS[blk], facecolor=COLORS[blk],
                linewidth=1.5)
        ax.text(c["x%d" % (blk + 1)][b], c["y%d" % (blk + 1)][b], str(blk + 1), ha="center", va="center",
                fontsize=10, weight="bold", color=COLORS[blk])
    h = int(c["move_hinge"][b])
    col = "h%d" % (h + 1)
    ax.set_title("move %d: hinge %d, %.0f -> %.0f deg\n(%.1f-%.1f s)"
                 % (number, h + 1, c[col][a], c[col][b], c["t"][a], c["t"][b]), fontsize=9)
    ax.set_xlim(*limits[0])
    ax.set_ylim(*limits[1])
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, alpha=0.3)


def legend_entries(ax):
    """(handles, labels) explaining the block outlines of a move panel."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    h = [Line2D([], [], color="grey", linestyle="--"), Line2D([], [], color="grey", linestyle=":"),
         Patch(facecolor="grey", alpha=0.35)]
    labels = ["move start", "%d instants between" % (SNAPSHOTS_PER_MOVE - 2), "move end"]
    for blk in range(4):
        h.append(Line2D([], [], color=COLORS[blk], linewidth=3))
        labels.append("block %d" % (blk + 1))
    return h, labels


def draw_hinges(ax, c, spans):
    t = c["t"]
    for k, col in enumerate(["tab:purple", "tab:brown", "tab:cyan"]):
        ax.plot(t, c["h%d" % (k + 1)], color=col, label="h%d true" % (k + 1))
    # The estimate is of the moving hinge only: drawn during the moves.
    est = [float("nan")] * len(t)
    for a, b in spans:
        for i in range(a + 1, b):
            est[i] = c["estimate"][i]
    ax.plot(t, est, color="black", linestyle="--", linewidth=1.0, label="estimate (moving hinge)")
    for m, (a, b) in enumerate(spans):
        ax.axvspan(t[a], t[b], color="0.88" if m % 2 == 0 else "0.95", zorder=0)
        ax.text((t[a] + t[b]) / 2, 187, "move %d" % (m + 1), ha="center", va="bottom", fontsize=8)
    ax.set_ylim(-8, 200)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("hinge angle [deg]")
    ax.set_yticks(range(0, 181, 45))
    ax.set_title("hinge angles: plant truth and firmware estimate", fontsize=9)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=4, fontsize=8)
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
    ax.set_title("limit switches and magnets per set (high = closed / on)", fontsize=9)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2, fontsize=8)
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
    if not spans:
        spans = [(0, len(c["t"]) - 1)]
    n = len(spans)
    limits = block_limits(c, opts["side"])
    if n == 1:  # one row: the move, the hinges, the sets
        fig = plt.figure(figsize=(17, 5.8))
        gs = fig.add_gridspec(1, 3, width_ratios=[1.0, 1.1, 1.1])
        ax = fig.add_subplot(gs[0])
        draw_move(ax, c, opts["side"], spans[0], 1, limits)
        ax.legend(*legend_entries(ax), loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=4, fontsize=8)
        draw_hinges(fig.add_subplot(gs[1]), c, spans)
        draw_sets(fig.add_subplot(gs[2]), c)
    else:  # top row one panel per move; bottom row the hinges and the sets
        cols = 2 * n
        fig = plt.figure(figsize=(4.6 * n + 2, 9))
        gs = fig.add_gridspec(2, cols, height_ratios=[1.0, 0.9])
        for m, span in enumerate(spans):
            ax = fig.add_subplot(gs[0, 2 * m:2 * m + 2])
            draw_move(ax, c, opts["side"], span, m + 1, limits)
        ax.legend(*legend_entries(ax), loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8, borderaxespad=0)
        draw_hinges(fig.add_subplot(gs[1, :n]), c, spans)
        draw_sets(fig.add_subplot(gs[1, n:]), c)
    title = opts["title"] or os.path.basename(opts["csv"])
    fig.suptitle("hTetro transformation " + title)
    fig.tight_layout()
    fig.savefig(opts["png"], dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
