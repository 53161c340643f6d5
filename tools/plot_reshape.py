#!/usr/bin/python3
"""Plots `htetro experiment --reshape --out DIR`: DIR/reshape.png, the robot
time and the anchor (block 2) drift of every transition as 7x7 maps (row:
from shape, column: to shape; a failed transition is marked X), from
DIR/reshape.csv.

usage: plot_reshape.py DIR
"""
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_common  # noqa: E402,F401  (selects the Agg backend)

import matplotlib.pyplot as plt  # noqa: E402

ORDER = "ILZOTSJ"


def grid(rows, col):
    g = [[float("nan")] * 7 for _ in ORDER]
    for r in rows:
        g[ORDER.index(r["from"])][ORDER.index(r["to"])] = float(r[col])
    return g


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    d = sys.argv[1]
    with open(os.path.join(d, "reshape.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    panels = [("seconds", "transformation time [s]", "%.1f", "viridis"),
              ("drift_mm", "anchor (block 2) drift [mm]", "%.2f", "magma_r")]
    fig, axes = plt.subplots(1, len(panels), figsize=(12, 5.2))
    for ax, (col, label, fmt, cmap) in zip(axes, panels):
        g = grid(rows, col)
        im = ax.imshow(g, cmap=cmap)
        fig.colorbar(im, ax=ax, fraction=0.046, pad=0.04, label=label)
        finite = [v for line in g for v in line if v == v]
        mid = (min(finite) + max(finite)) / 2 if finite else 0.0
        for r in rows:
            i, j = ORDER.index(r["from"]), ORDER.index(r["to"])
            v = float(r[col])
            text = (fmt % v) if r["ok"] == "1" else "X"
            light = (v < mid) if cmap == "viridis" else (v > mid)
            ax.text(j, i, text, ha="center", va="center", fontsize=8, color="white" if light else "black")
        ax.set_xticks(range(7))
        ax.set_xticklabels(list(ORDER))
        ax.set_yticks(range(7))
        ax.set_yticklabels(list(ORDER))
        ax.set_xlabel("to shape")
        ax.set_ylabel("from shape")
        ax.set_title(label)
    ok = sum(1 for r in rows if r["ok"] == "1")
    fig.suptitle("hTetro shape transitions in the simulator: %d of %d completed" % (ok, len(rows)))
    fig.tight_layout()
    fig.savefig(os.path.join(d, "reshape.png"), dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
