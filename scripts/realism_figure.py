#!/usr/bin/env python3
"""The papers' published errors against omnisim's predictions under their profiles (issue 14).

    /usr/bin/python3 scripts/realism_figure.py out/sweeps docs/images/realism_ratios.png \
        [GAMALLO_SWEEP STUTTGART_SWEEP [VSTEREO_SWEEP]]

Reads the profile cell (cell 0) of out/sweeps/GAMALLO_SWEEP/summary.csv and
out/sweeps/STUTTGART_SWEEP/summary.csv (omnisim merge; by default gamallo_real_sensitivity and
stuttgart_real_sensitivity; docs/results/realism.md uses gamallo_real_reference and
stuttgart_real_reference, whose cell 0 is the profile as it now stands) and draws, for every published
mean the issue names (Gamallo's means and maxima, Stuttgart's combination and omni rows), the
ratio of the prediction to the published value on a log axis, with the factor-1.5 band.

The vertical stereo's row is optional: with out/sweeps/VSTEREO_SWEEP (by default
vstereo_real_sensitivity) present, its cell 0 jobs' grid.csv files (jobs.csv names them) give,
per seed, the mean horizontal error over the cells of the paper's Table 1 that the run saw, against
the paper's mean over its 52 cells (scripts/vstereo_figures.py's PAPER_ROWS; 84.0 mm), as
docs/results/realism.md scores it; without the folder the figure has no vertical stereo row (a
note says so).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from vstereo_figures import LS, PAPER_ROWS, ZS, read_grid  # noqa: E402

# The published values (the papers' tables; docs/results/gamallo.md and stuttgart.md).
GAMALLO = [
    ("position mean", "gamallo.paper.position_error_m.mean", 0.53),
    ("position max", "gamallo.paper.position_error_m.max", 2.42),
    ("heading mean", "gamallo.paper.heading_error_deg.mean", 3.0),
    ("heading max", "gamallo.paper.heading_error_deg.max", 15.0),
]
STUTTGART = [
    ("comb. x", "stuttgart.combination.abs_error.x", 0.012),
    ("comb. z", "stuttgart.combination.abs_error.z", 0.054),
    ("comb. h", "stuttgart.combination.abs_error.h", 0.035),
    ("comb. d", "stuttgart.combination.abs_error.d", 0.053),
    ("comb. phi", "stuttgart.combination.abs_error.phi", 0.30),
    ("comb. h %", "stuttgart.combination.rel_error_pct.h", 16.5),
    ("comb. d %", "stuttgart.combination.rel_error_pct.d", 0.2),
    ("omni x %", "stuttgart.omni.rel_error_pct.x", 45.7),
    ("omni z %", "stuttgart.omni.rel_error_pct.z", 27.4),
    ("omni d %", "stuttgart.omni.rel_error_pct.d", 27.3),
    ("omni phi %", "stuttgart.omni.rel_error_pct.phi", 0.8),
    ("omni avg %", "stuttgart.omni.rel_error_pct.avg", 25.3),
]


def profile_means(path):
    out = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row["cell"] == "0" and row["mean"] != "":
                out[row["metric"]] = (float(row["mean"]), float(row["min"]), float(row["max"]))
    return out


def vstereo_table1(folder):
    """(mean, min, max) over the cell 0 seeds of the mean horizontal error over the paper's Table 1
    cells seen, and the paper's mean over its cells; None when the sweep's folder is absent."""
    jobs_csv = os.path.join(folder, "jobs.csv")
    if not os.path.isdir(folder):
        return None
    if not os.path.exists(jobs_csv):
        sys.exit(f"{jobs_csv}: no such file (a sweep's folder has one)")
    paper_cells = {(L, Z): PAPER_ROWS[Z][LS.index(L)][0]
                   for Z in ZS for L in LS if PAPER_ROWS[Z][LS.index(L)] is not None}
    published = sum(paper_cells.values()) / len(paper_cells)
    per_seed = []
    with open(jobs_csv, newline="") as f:
        for row in csv.DictReader(f):
            if row["cell"] != "0":
                continue
            run = os.path.join(folder, "jobs", row["job"], "out")
            if not os.path.exists(os.path.join(run, "grid.csv")):
                sys.exit(f"{run}/grid.csv: no such file (the job did not finish)")
            cells = read_grid(run)
            seen = [cells[c][0] for c in paper_cells if c in cells]
            if not seen:
                sys.exit(f"{run}/grid.csv: none of the paper's cells seen")
            per_seed.append(sum(seen) / len(seen))
    if not per_seed:
        sys.exit(f"{jobs_csv}: no job of cell 0")
    return (sum(per_seed) / len(per_seed), min(per_seed), max(per_seed), len(per_seed)), published


def main():
    if len(sys.argv) not in (3, 5, 6):
        sys.exit("usage: realism_figure.py SWEEPS_DIR OUT.png [GAMALLO_SWEEP STUTTGART_SWEEP [VSTEREO_SWEEP]]")
    sweeps, out = sys.argv[1], sys.argv[2]
    gamallo, stuttgart = sys.argv[3:5] if len(sys.argv) >= 5 else ("gamallo_real_sensitivity",
                                                                    "stuttgart_real_sensitivity")
    vstereo = sys.argv[5] if len(sys.argv) == 6 else "vstereo_real_sensitivity"
    groups = [("Gamallo et al. (8 seeds)", gamallo, GAMALLO),
              ("RFC Stuttgart (2 seeds)", stuttgart, STUTTGART)]
    labels, ratios, lows, highs, colours = [], [], [], [], []
    for name, folder, items in groups:
        path = os.path.join(sweeps, folder, "summary.csv")
        if not os.path.exists(path):
            sys.exit(f"{path}: no such file (run the sweep and omnisim merge first)")
        means = profile_means(path)
        for label, metric, published in items:
            if metric not in means:
                sys.exit(f"{path}: no metric {metric} in cell 0")
            mean, lo, hi = means[metric]
            labels.append(f"{name.split(' (')[0].split()[0]}: {label}")
            ratios.append(mean / published)
            lows.append(mean / published - lo / published)
            highs.append(hi / published - mean / published)
            colours.append("#1f77b4" if folder.startswith("gamallo") else "#d62728")
    table1 = vstereo_table1(os.path.join(sweeps, vstereo))
    if table1 is None:
        print(f"{os.path.join(sweeps, vstereo)}: absent, so no vertical stereo row")
    else:
        (mean, lo, hi, seeds), published = table1  # the seeds: the range bar
        labels.append("vstereo: Table 1 horiz.")
        ratios.append(mean / published)
        lows.append((mean - lo) / published)
        highs.append((hi - mean) / published)
        colours.append("#9467bd")
        print(f"vstereo: {mean:.1f} mm ({lo:.1f} to {hi:.1f}) against the paper's {published:.1f} mm: "
              f"{mean / published:.2f}")
    fig, ax = plt.subplots(figsize=(9, 6.8))
    y = list(range(len(labels)))[::-1]
    ax.axvspan(1 / 1.5, 1.5, color="#2ca02c", alpha=0.15, label="within a factor of 1.5 (the issue's target)")
    ax.axvline(1.0, color="#2ca02c", lw=1)
    ax.errorbar(ratios, y, xerr=[lows, highs], fmt="none", ecolor="grey", elinewidth=1, capsize=3,
                label="range over the seeds")
    for yi, r, c in zip(y, ratios, colours):
        ax.plot(r, yi, "o", color=c)
    ax.plot([], [], "o", color="#1f77b4", label="Gamallo et al.: the paper's search (gamallo_domus_path_real)")
    ax.plot([], [], "o", color="#d62728", label="RFC Stuttgart: the paper's methods (stuttgart_static_real)")
    if table1 is not None:
        ax.plot([], [], "o", color="#9467bd", label="vertical stereo: the paper's method (vstereo_grid_real)")
    ax.set_xscale("log")
    ax.set_xlim(0.01, 20)
    ax.set_yticks(y)
    ax.set_yticklabels(labels)
    ax.set_xlabel("predicted / published error (log scale; 1 = the paper's real-robot figure)")
    ax.set_title("The papers' own methods under their paper profiles, against the published errors")
    ax.grid(True, axis="x", which="both", alpha=0.3)
    ax.legend(loc="upper center", bbox_to_anchor=(0.4, -0.1), ncol=2, fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=110, metadata={"Software": None})
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
