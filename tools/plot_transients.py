#!/usr/bin/python3
"""Plots `htetro experiment --transients --out DIR`: DIR/transients.png, the
lambda rule against the ICR path per shape (commanded non-concurrency of the
random core transients; on the paper's course the non-concurrency of the set
that reaches the wheels, true module slip and course time), from
DIR/transients.csv.

usage: plot_transients.py DIR
"""
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import plot_common  # noqa: E402,F401  (selects the Agg backend)

import matplotlib.pyplot as plt  # noqa: E402


def main():
    if len(sys.argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    d = sys.argv[1]
    with open(os.path.join(d, "transients.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    shapes = []
    for r in rows:
        if r["shape"] not in shapes:
            shapes.append(r["shape"])
    rules = [("lambda", "lambda rule", "tab:orange"), ("icr-path", "ICR path", "tab:blue")]
    panels = [("core_max_m", "max commanded non-concurrency [m]\n(random transients)", True),
              ("course_residual_max_m", "max non-concurrency reaching\nthe wheels [m] (paper's course)", True),
              ("slip_rms", "RMS module slip [m/s]\n(paper's course)", False),
              ("slip_max", "max module slip [m/s]\n(paper's course)", False),
              ("course_time_s", "course time [s]", False)]
    fig, axes = plt.subplots(1, len(panels), figsize=(3.8 * len(panels), 4))
    width = 0.38
    for ax, (col, label, log) in zip(axes, panels):
        for k, (rule, name, color) in enumerate(rules):
            vals = []
            for s in shapes:
                v = [float(r[col]) for r in rows if r["shape"] == s and r["rule"] == rule]
                vals.append(v[0] if v else 0.0)
            if log:
                vals = [max(v, 1e-12) for v in vals]
            ax.bar([i + (k - 0.5) * width for i in range(len(shapes))], vals, width, label=name, color=color)
        ax.set_xticks(range(len(shapes)))
        ax.set_xticklabels(shapes)
        ax.set_xlabel("shape")
        ax.set_title(label, fontsize=10)
        if log:
            ax.set_yscale("log")
        ax.grid(True, axis="y", alpha=0.4)
    axes[0].legend(loc="best", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "transients.png"), dpi=110)
    return 0


if __name__ == "__main__":
    sys.exit(main())
