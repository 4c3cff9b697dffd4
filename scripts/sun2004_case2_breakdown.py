#!/usr/bin/env python3
"""Breaks down the forced Case II estimates of a sun2004_grid run (docs/results/sun2004.md).

usage: scripts/sun2004_case2_breakdown.py out/sun2004_grid/scored.csv

Counts the estimates within 0.25 m, those that are the mirror image of the truth across the
goals' axis (y -> -y, within 0.5 m: the wrong one of Case II's two candidates), and the rest.
"""
import csv
import math
import sys


def main(path):
    rows = [r for r in csv.DictReader(open(path)) if r["name"] == "sun2004.forced.case_II"]
    if not rows:
        sys.exit(f"{path}: no sun2004.forced.case_II rows (run sun2004_grid first)")
    near = mirror = other = 0
    errors = []
    for r in rows:
        tx, ty, x, y = (float(r[k]) for k in ("truth_x", "truth_y", "x", "y"))
        e = float(r["position_error"])
        errors.append(e)
        if e <= 0.25:
            near += 1
        elif math.hypot(x - tx, y + ty) < 0.5:
            mirror += 1
        else:
            other += 1
    errors.sort()
    print(f"{len(rows)} estimates: {near} within 0.25 m, {mirror} the mirror image across the "
          f"goals' axis, {other} off by more (median {errors[len(errors) // 2]:.3f} m)")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
