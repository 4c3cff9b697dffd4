#!/usr/bin/python3
"""The tables and figures of docs/results/stuttgart.md from omnisim runs. Needs Debian's
python3-matplotlib (`apt-get install python3-matplotlib`; run with /usr/bin/python3).

    stuttgart_figures.py tables RUN_DIR              Tables I and II beside the paper's (markdown)
    stuttgart_figures.py kick RUN_DIR IMAGE_DIR      side and top views per method (Figs. 6, 7)
    stuttgart_figures.py decalibrated IMAGE_DIR KNOCK_T TITLE RUN_DIR [TITLE RUN_DIR...]
                                                     bearing and 3D error over time, knock marked,
                                                     one column per run
    stuttgart_figures.py keeper IMAGE_DIR RUN_DIR... save rates of the keeper runs (one per method)

RUN_DIR is an `omnisim run --out` folder (metrics.json, scored.csv, truth.csv).
"""
import csv
import json
import math
import os
import sys

METHODS = ["omni", "perspective", "triangulation", "combination", "tracker"]
LABELS = {"omni": "omni only (ball on the ground)", "perspective": "perspective only (size)",
          "triangulation": "triangulation (skew rays)", "combination": "combination",
          "tracker": "tracker (ours)"}
COLOURS = {"omni": "tab:red", "perspective": "tab:green", "triangulation": "tab:blue",
           "combination": "tab:purple", "tracker": "tab:orange"}
QUANTITIES = ["x", "z", "h", "d", "phi"]
# The paper's Tables I (absolute, m and deg) and II (relative, %), as far as the OCR reads.
PAPER_ABS = {"perspective": [0.361, None, 0.151, 0.07, None],
             "triangulation": [0.18, 0.64, 0.10, 0.68, 0.26],
             "combination": [0.012, 0.054, 0.035, 0.053, 0.30]}
PAPER_REL = {"perspective": [64.8, 6.0, 189.8, 2.4, None, None],
             "omni": [45.7, 27.4, None, 27.3, 0.8, 25.3],
             "triangulation": [None, None, 64.7, None, None, None],
             "combination": [None, None, 16.5, 0.2, None, None]}


def metrics(run):
    with open(os.path.join(run, "metrics.json")) as f:
        return json.load(f)["metrics"]


def scored(run):
    rows = {}
    with open(os.path.join(run, "scored.csv")) as f:
        for r in csv.DictReader(f):
            if r["z"] == "":
                continue
            rows.setdefault(r["name"], []).append(
                {k: float(r[k]) for k in ("t", "x", "y", "z", "truth_x", "truth_y", "truth_z")})
    return rows


def ball_truth(run):
    t, x, y, z = [], [], [], []
    with open(os.path.join(run, "truth.csv")) as f:
        for r in csv.DictReader(f):
            if r["entity"] == "ball":
                t.append(float(r["t"]))
                x.append(float(r["x"]))
                y.append(float(r["y"]))
                z.append(float(r["z"]))
    return t, x, y, z


def fmt(v, digits):
    return "-" if v is None else f"{v:.{digits}f}"


def tables(run, prefix="stuttgart"):
    m = metrics(run)
    print("Table I, mean absolute error (m; phi in degrees): ours (paper)\n")
    print("| method | " + " | ".join(QUANTITIES) + " |")
    print("|---|" + "---|" * len(QUANTITIES))
    for method in METHODS:
        cells = []
        for i, q in enumerate(QUANTITIES):
            digits = 2 if q == "phi" else 3
            ours = m.get(f"{prefix}.{method}.abs_error.{q}")
            paper = PAPER_ABS.get(method, [None] * 5)[i]
            cells.append(fmt(ours, digits) + (f" ({paper:.{digits}f})" if paper is not None else ""))
        print(f"| {method} | " + " | ".join(cells) + " |")
    print("\nTable II, mean relative error (%): ours (paper)\n")
    print("| method | " + " | ".join(QUANTITIES + ["avg"]) + " |")
    print("|---|" + "---|" * (len(QUANTITIES) + 1))
    for method in METHODS:
        cells = []
        for i, q in enumerate(QUANTITIES + ["avg"]):
            ours = m.get(f"{prefix}.{method}.rel_error_pct.{q}")
            paper = PAPER_REL.get(method, [None] * 6)[i]
            cells.append(fmt(ours, 1) + (f" ({paper:.1f})" if paper is not None else ""))
        print(f"| {method} | " + " | ".join(cells) + " |")
    print("\nSamples per method: " + ", ".join(
        f"{method} {int(m.get(prefix + '.' + method + '.count', 0))}" for method in METHODS))


def kick(run, images, prefix="stuttgart.kick", t0=0.4, t1=3.95):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = scored(run)
    tt, tx, ty, tz = ball_truth(run)
    sel = [i for i, t in enumerate(tt) if t0 <= t <= t1]
    robot_x = -3.0
    for view, ylabel in (("side", "height of the ball's centre (m)"), ("top", "lateral position y (m)")):
        fig, axes = plt.subplots(len(METHODS), 1, figsize=(8, 2.1 * len(METHODS)), sharex=True)
        for ax, method in zip(axes, METHODS):
            r = [e for e in rows.get(f"{prefix}.{method}", []) if t0 <= e["t"] <= t1]
            ax.plot([tx[i] - robot_x for i in sel], [(tz if view == "side" else ty)[i] for i in sel],
                    color="black", lw=1.2, label="truth")
            if r:
                ax.plot([e["x"] - robot_x for e in r], [e["z"] if view == "side" else e["y"] for e in r],
                        "-o", ms=2.5, lw=0.7, color=COLOURS[method], label=LABELS[method])
            rms = metrics(run).get(f"{prefix}.{method}.rms_3d_m")
            ax.set_title(f"{LABELS[method]}: 3D RMS {rms:.3f} m" if rms is not None else LABELS[method],
                         fontsize=9, loc="left")
            ax.set_ylabel(ylabel if method == "triangulation" else "")
            ax.grid(alpha=0.3)
            if view == "side":
                ax.set_ylim(-0.1, 2.0)
            else:
                ax.set_ylim(-0.8, 0.8)
        axes[-1].set_xlabel("distance ahead of the robot (m)")
        axes[-1].set_xlim(0, 8)
        fig.suptitle(f"stuttgart_kick, first chip ({view} view): estimates at their frames' stamps", fontsize=10)
        fig.tight_layout()
        out = os.path.join(images, f"stuttgart_kick_{view}.png")
        fig.savefig(out, dpi=110)
        print(out)
    same_frames(rows, prefix)


def same_frames(rows, prefix):
    """The tracker's 3D RMS on exactly the stamps each other method is scored at."""
    def error(e):
        return math.dist((e["x"], e["y"], e["z"]), (e["truth_x"], e["truth_y"], e["truth_z"]))
    tracker = {e["t"]: error(e) for e in rows.get(f"{prefix}.tracker", [])}
    print("\n| method | frames | its 3D RMS (m) | the tracker's on those frames (m) |")
    print("|---|---|---|---|")
    for method in METHODS:
        if method == "tracker":
            continue
        mine = [(e["t"], error(e)) for e in rows.get(f"{prefix}.{method}", [])]
        common = [(t, e) for t, e in mine if t in tracker]
        if not common:
            continue
        rms = math.sqrt(sum(e * e for _, e in common) / len(common))
        rms_tracker = math.sqrt(sum(tracker[t] ** 2 for t, _ in common) / len(common))
        print(f"| {method} | {len(common)} | {rms:.3f} | {rms_tracker:.3f} |")


def bearing_errors(run, prefix, method, robot):
    """(t, bearing error deg, 3D error m) of every scored row of PREFIX.METHOD."""
    out = []
    for e in scored(run).get(f"{prefix}.{method}", []):
        b = math.degrees(math.remainder(math.atan2(e["y"] - robot[1], e["x"] - robot[0]) -
                                        math.atan2(e["truth_y"] - robot[1], e["truth_x"] - robot[0]), 2 * math.pi))
        out.append((e["t"], b, math.dist((e["x"], e["y"], e["z"]), (e["truth_x"], e["truth_y"], e["truth_z"]))))
    return out


def decalibrated(images, knock_t, runs, prefix="stuttgart.decalibrated", robot=(-3.0, 0.0)):
    """runs: [(title, run_dir), ...], one column each."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, len(runs), figsize=(6 * len(runs), 6), sharex=True, squeeze=False)
    for col, (title, run) in enumerate(runs):
        print(f"== {title} ({run})")
        for method in METHODS:
            rows = bearing_errors(run, prefix, method, robot)
            if not rows:
                continue
            t = [r[0] for r in rows]
            axes[0][col].plot(t, [r[1] for r in rows], ".", ms=2, color=COLOURS[method], label=LABELS[method])
            axes[1][col].plot(t, [r[2] for r in rows], ".", ms=2, color=COLOURS[method])
            before = [abs(r[1]) for r in rows if r[0] < knock_t]
            after = [abs(r[1]) for r in rows if r[0] >= knock_t]
            err_b = [r[2] for r in rows if r[0] < knock_t]
            err_a = [r[2] for r in rows if r[0] >= knock_t]
            line = (f"{method:13s} |bearing error| before the knock {sum(before) / max(1, len(before)):.2f} deg, "
                    f"after {sum(after) / max(1, len(after)):.2f} deg; 3D error before "
                    f"{sum(err_b) / max(1, len(err_b)):.3f} m, after {sum(err_a) / max(1, len(err_a)):.3f} m")
            if method == "perspective":
                # The first time after the knock from which every bearing error stays under 0.3 deg.
                later = [r for r in rows if r[0] >= knock_t]
                bad = [r[0] for r in later if abs(r[1]) >= 0.3]
                recovered = max(bad) if bad else knock_t
                line += (f"; under 0.3 deg from t = {recovered:.2f} s on ({recovered - knock_t:.2f} s after the knock)"
                         if bad != [r[0] for r in later] else "; never back under 0.3 deg")
            print(line)
        for ax in axes[:, col]:
            ax.axvline(knock_t, color="grey", ls="--", lw=1)
            ax.grid(alpha=0.3)
        axes[0][col].set_title(title, fontsize=10)
        axes[0][col].set_ylim(-4, 4)
        axes[1][col].set_ylim(0, 1.0)
        axes[1][col].set_xlabel("time (s); the front camera is knocked 3 deg at the dashed line")
    axes[0][0].set_ylabel("bearing error (deg)")
    axes[1][0].set_ylabel("3D error (m)")
    axes[0][0].legend(fontsize=7, loc="upper left", ncol=2)
    fig.tight_layout()
    out = os.path.join(images, "stuttgart_decalibrated.png")
    fig.savefig(out, dpi=100)
    print(out)


def keeper(images, runs):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    names, rates = [], []
    for run in runs:
        m = metrics(run)
        for method in METHODS:
            key = f"stuttgart.keeper.{method}.save_rate"
            if key in m:
                names.append(method)
                rates.append(100 * m[key])
                print(f"{method}: save rate {100 * m[key]:.0f} % ({int(m.get(f'stuttgart.keeper.{method}.saved', 0))}"
                      f" of {int(m.get(f'stuttgart.keeper.{method}.on_target', 0))} on target)")
    fig, ax = plt.subplots(figsize=(7, 3.2))
    bars = ax.bar(names, rates, color=[COLOURS[n] for n in names])
    ax.bar_label(bars, fmt="%.0f %%", label_type="center", color="white", fontsize=9)
    ax.set_ylabel("on-target shots saved (%)")
    ax.set_ylim(0, 100)
    ax.axhline(80, color="grey", ls="--", lw=1)
    ax.text(-0.45, 96, "dashed: the target with the tracker, 80 %", ha="left", va="top", fontsize=8, color="grey")
    ax.grid(axis="y", alpha=0.3)
    ax.set_title("stuttgart_keeper: the keeper driven by each estimate, 50 shots", fontsize=10)
    fig.tight_layout()
    out = os.path.join(images, "stuttgart_keeper.png")
    fig.savefig(out, dpi=110)
    print(out)


def main(argv):
    if len(argv) >= 2 and argv[0] == "tables":
        tables(argv[1], argv[2] if len(argv) > 2 else "stuttgart")
    elif len(argv) == 3 and argv[0] == "kick":
        kick(argv[1], argv[2])
    elif len(argv) >= 4 and argv[0] == "decalibrated" and len(argv) % 2 == 1:
        decalibrated(argv[1], float(argv[2]), [(argv[k], argv[k + 1]) for k in range(3, len(argv), 2)])
    elif len(argv) >= 3 and argv[0] == "keeper":
        keeper(argv[1], argv[2:])
    else:
        print(__doc__, file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
