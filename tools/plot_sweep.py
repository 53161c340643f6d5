#!/usr/bin/python3
"""Plots `htetro experiment --sweep --out DIR`: DIR/sweep.png, the RMS
cross-track error in X and in Y against the disturbance level (mean over
the seeds, bars from the smallest to the largest seed), one line per shape,
from DIR/sweep.csv.

usage: plot_sweep.py DIR
"""
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_common  # noqa: E402,F401  (selects the Agg backend)

import matplotlib.pyplot as plt  # noqa: E402

SHAPES = "ILZOTSJ"


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    d = sys.argv[1]
    runs = {}
    with open(os.path.join(d, "sweep.csv"), newline="") as f:
        for r in csv.DictReader(f):
            key = (r["shape"], int(r["level"]))
            runs.setdefault(key, []).append((float(r["rms_x"]), float(r["rms_y"])))
    levels = sorted({k[1] for k in runs})
    fig, ax = plt.subplots(1, 2, figsize=(10, 4.2), sharey=True)
    for col, name in enumerate(("X", "Y")):
        p = ax[col]
        for s in SHAPES:
            vals = [[v[col] for v in runs.get((s, lv), [])] for lv in levels]
            if not all(vals):
                continue
            mean = [sum(v) / len(v) for v in vals]
            lo = [m - min(v) for m, v in zip(mean, vals)]
            hi = [max(v) - m for m, v in zip(mean, vals)]
            p.errorbar(levels, mean, yerr=[lo, hi], marker="o", ms=4, capsize=3, lw=1.3, label="shape %s" % s)
        p.set_title("RMS %s error against the reference segment" % name)
        p.set_xlabel("disturbance level (x hardware profile)")
        p.set_xticks(levels)
        p.grid(True)
    ax[0].set_ylabel("RMS error [m]")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "sweep.png"), dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main())
