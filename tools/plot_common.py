"""Shared helpers of the plot_*.py scripts: read an htetro log CSV."""
import csv

import matplotlib

matplotlib.use("Agg")


def read_log(path):
    """Returns {column: [float, ...]} for an htetro log CSV."""
    with open(path, newline="") as f:
        rows = csv.reader(f)
        header = next(rows)
        cols = {h: [] for h in header}
        for r in rows:
            for h, v in zip(header, r):
                cols[h].append(float(v))
    return cols


def read_course(path):
    """Returns [(x, y)] from a course CSV (x,y,theta; # comments)."""
    pts = []
    with open(path) as f:
        for line in f:
            line = line.strip()
            if not line or line.startswith("#") or line.startswith("x"):
                continue
            x, y, _ = line.split(",")
            pts.append((float(x), float(y)))
    return pts


def parse_waypoints(text):
    """'x,y;x,y;...' -> [(x, y)]."""
    return [tuple(float(v) for v in p.split(",")) for p in text.split(";") if p]


def break_wraps(values_deg, jump=180.0):
    """Inserts NaN where an angle series wraps, so lines do not cross the plot."""
    out = []
    prev = None
    for v in values_deg:
        if prev is not None and abs(v - prev) > jump:
            out.append(float("nan"))
        else:
            out.append(v)
        prev = v
    return out
