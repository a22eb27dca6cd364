#!/usr/bin/env python3
"""Fits estimator.memory.coverage_full to coco_bench --coverage-calibration tables.

    python3 bench/memory/fit_coverage_full.py docs/data/coverage_calibration*/coverage_calibration.csv

The memory's miss model says an object in a cell of coverage c was in view with probability
min(1, c / coverage_full), times the detector's rate at full coverage. For each candidate
coverage_full (0.30 .. 1.00) this prints the objects-weighted sum of squared differences
between that model and the tables' rates over the partly covered rows (0 < c < 1; the rate
at full coverage of each table is its own scale), and marks the best. Standard library only.
"""
import csv
import sys


def rows(path):
    out = []
    for r in csv.DictReader(open(path)):
        n = int(r["objects"])
        if n == 0:
            continue
        lo, hi = float(r["coverage_lo"]), float(r["coverage_hi"])
        out.append((lo, hi, n, int(r["detected"])))
    return out


def main(paths):
    if not paths:
        print(__doc__, file=sys.stderr)
        return 2
    tables = []
    for p in paths:
        rs = rows(p)
        full = [r for r in rs if r[1] >= 1.0]
        if not full:
            print(f"fit_coverage_full: {p}: no row at full coverage", file=sys.stderr)
            return 1
        scale = full[0][3] / full[0][2]
        # Coverage is a share of 4 sample points: 0.25, 0.5, 0.75 fall in these bins.
        partial = [((lo + hi) / 2.0 if hi - lo > 0.0 else lo, n, d) for lo, hi, n, d in rs
                   if 0.0 < hi < 1.0]
        quarter = [(round(v * 4) / 4, n, d) for v, n, d in partial]
        tables.append((p, scale, quarter))
    print("coverage_full,weighted_sse")
    best = None
    for k in range(30, 101, 5):
        c = k / 100.0
        sse = 0.0
        for _, scale, pts in tables:
            for v, n, d in pts:
                sse += n * (d / n - scale * min(1.0, v / c)) ** 2
        print(f"{c:.2f},{sse:.2f}")
        if best is None or sse < best[1]:
            best = (c, sse)
    print(f"fit_coverage_full: best coverage_full {best[0]:.2f} over {len(tables)} table(s)",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
