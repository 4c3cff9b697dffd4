#!/usr/bin/python3
"""The tables and figures of docs/results/vstereo.md from omnisim runs. Needs Debian's
python3-matplotlib (`apt-get install python3-matplotlib`; run with /usr/bin/python3).

    vstereo_figures.py grid RUN_DIR [IMAGE_DIR]      Table 1 beside the paper's (markdown, stdout)
                                                     and the heat maps docs/images/vstereo_grid_*.png
    vstereo_figures.py drive RUN_DIR [IMAGE_DIR]     the loci of vision, dead reckoning and truth
                                                     (Fig. 10), distance and direction to the
                                                     obstacle over time (Figs. 11, 12), and the
                                                     drive's final error and closest approach
    vstereo_figures.py singular RUN_DIR [IMAGE_DIR]  the path with eq. (2)'s singular frames and
                                                     the pose errors along it
    vstereo_figures.py obstacles RUN_DIR [IMAGE_DIR] the objects found and matched per object (top
                                                     view) and each object's expected, detected,
                                                     hidden (vstereo_obstacles; prints the table)

RUN_DIR is an `omnisim run --out` folder (metrics.json, scored.csv, truth.csv, grid.csv).
IMAGE_DIR defaults to docs/images.
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

LS = [200, 400, 600, 800, 1000, 1200, 1400, 1600, 1800]
ZS = [0, 100, 200, 300, 400, 500, 600, 700]
# The paper's Table 1 (mm): (Z, L) -> (mean horizontal error, mean vertical error); absent: '-'.
PAPER_ROWS = {
    700: [None] * 6 + [(42.9, -54.4), (113.6, -13.9), (40.5, -37.7)],
    600: [None] * 4 + [(57.3, -88.6), (136.5, 1.6), (143.3, 15.0), (104.2, -2.1), (25.9, -31.0)],
    500: [None] * 3 + [(123.2, -25.6), (170.5, 34.1), (148.4, 28.9), (111.4, 19.3), (69.5, 5.7),
                       (36.4, -6.4)],
    400: [None] * 3 + [(187.7, 30.0), (124.1, 11.9), (125.6, 33.5), (73.2, 13.3), (73.6, 8.5),
                       (43.4, -0.4)],
    300: [None] * 2 + [(146.5, 31.3), (129.4, 9.1), (93.3, 10.2), (114.8, 35.1), (85.3, 32.2),
                       (92.5, 17.4), (53.7, 4.5)],
    200: [None, (115.6, 26.8), (101.5, 22.1), (98.2, 15.3), (70.2, 13.3), (87.0, 36.5), (56.5, 22.6),
          (63.4, 23.1), (32.6, 16.0)],
    100: [None, (73.6, 16.4), (73.0, 23.2), (82.8, 24.6), (62.0, 26.9), (94.9, 48.6), (50.7, 41.5),
          (42.1, 36.7), (46.1, 20.5)],
    0: [(77.0, 22.6), (59.2, 17.2), (48.7, 15.1), (74.8, 29.8), (53.6, 20.0), (63.8, 39.1), (61.9, 45.1),
        (65.4, 37.7), (49.2, 35.1)],
}
SINGULAR_RADIUS = math.hypot(2.010, 1.000)
BALL_RADIUS = 0.075
BODY_HALF_DIAGONAL = math.hypot(0.20, 0.20)  # the 0.40 x 0.40 m footprint


def paper(L, Z):
    return PAPER_ROWS[Z][LS.index(L)]


def read_grid(run):
    cells = {}
    with open(os.path.join(run, "grid.csv")) as f:
        for r in csv.DictReader(f):
            if int(r["count"]) > 0:
                cells[(int(r["L_mm"]), int(r["Z_mm"]))] = (float(r["horizontal_error_mm"]),
                                                           float(r["vertical_error_mm"]), int(r["count"]))
    return cells


def grid(run, images):
    cells = read_grid(run)
    print("Ours (mm; horizontal / vertical, n = pairs x azimuths) beside the paper's, `-` not seen by both:\n")
    print("| Z \\ L | " + " | ".join(str(L) for L in LS) + " |")
    print("|---|" + "---|" * len(LS))
    reported = seen = half = 0
    for Z in reversed(ZS):
        row = []
        for L in LS:
            ours = cells.get((L, Z))
            p = paper(L, Z)
            o = "%.1f/%.1f" % ours[:2] if ours else "-"
            q = "%.1f/%.1f" % p if p else "-"
            mark = ""
            if p:
                reported += 1
                if ours:
                    seen += 1
                    if ours[0] <= 0.5 * p[0]:
                        half += 1
                    else:
                        mark = " **!**"
            row.append("%s<br>(%s)%s" % (o, q, mark))
        print("| %d | %s |" % (Z, " | ".join(row)))
    print("\nEach cell: ours, then (the paper's); **!**: seen by both here, but the horizontal error above"
          " half the paper's.")
    print("\nPaper cells seen here: %d of %d; within half the paper's horizontal error: %d of %d." %
          (seen, reported, half, reported))
    extra = sorted(k for k in cells if not paper(*k))
    print("Cells seen here but not in the paper: %s." % (", ".join("L%d_Z%d" % k for k in extra) or "none"))
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    for ax, title, value in [
            (axes[0], "horizontal error, ours (mm)", lambda L, Z: cells[(L, Z)][0] if (L, Z) in cells else None),
            (axes[1], "horizontal error, paper (mm)", lambda L, Z: paper(L, Z)[0] if paper(L, Z) else None),
            (axes[2], "vertical error, ours (mm)", lambda L, Z: cells[(L, Z)][1] if (L, Z) in cells else None)]:
        data = [[value(L, Z) if value(L, Z) is not None else float("nan") for L in LS] for Z in ZS]
        vmax = 200 if "horizontal" in title else 60
        vmin = 0 if "horizontal" in title else -60
        cmap = "viridis" if "horizontal" in title else "coolwarm"
        im = ax.imshow(data, origin="lower", cmap=cmap, vmin=vmin, vmax=vmax, aspect="auto")
        for i, Z in enumerate(ZS):
            for j, L in enumerate(LS):
                v = value(L, Z)
                ax.text(j, i, "-" if v is None else "%.0f" % v, ha="center", va="center", fontsize=7,
                        color="black" if v is None else "white")
        ax.set_xticks(range(len(LS)))
        ax.set_xticklabels([str(L) for L in LS])
        ax.set_yticks(range(len(ZS)))
        ax.set_yticklabels([str(Z) for Z in ZS])
        ax.set_xlabel("L (mm)")
        ax.set_ylabel("Z (mm)")
        ax.set_title(title)
        fig.colorbar(im, ax=ax)
    fig.tight_layout()
    out = os.path.join(images, "vstereo_grid_table1.png")
    fig.savefig(out, dpi=110)
    print("\nwrote " + out)


def read_scored(run):
    rows = {}
    with open(os.path.join(run, "scored.csv")) as f:
        for r in csv.DictReader(f):
            rows.setdefault(r["name"], []).append(r)
    return rows


def read_truth(run, entity):
    with open(os.path.join(run, "truth.csv")) as f:
        return [(float(r["t"]), float(r["x"]), float(r["y"]), float(r["yaw"]))
                for r in csv.DictReader(f) if r["entity"] == entity]


def truth_at(track, t):
    best = min(track, key=lambda s: abs(s[0] - t))
    return best


def drive(run, images):
    scored = read_scored(run)
    robot = read_truth(run, "stereo_robot")
    ball = read_truth(run, "ball")[0]
    with open(os.path.join(run, "metrics.json")) as f:
        metrics = json.load(f)["metrics"]
    fig, ax = plt.subplots(figsize=(9, 4.5))
    ax.plot([s[1] for s in robot], [s[2] for s in robot], "k-", label="truth")
    for name, style, label in [("vstereo.fused", "b.", "vision (vstereo.fused)"),
                               ("vstereo.odometry", "r.", "dead reckoning"),
                               ("vstereo.paper", "g+", "eq. (2) (vstereo.paper)")]:
        rows = scored.get(name, [])
        ax.plot([float(r["x"]) for r in rows], [float(r["y"]) for r in rows], style, ms=3, label=label)
    obs = scored.get("vstereo.obstacle", [])
    ax.plot([float(r["x"]) for r in obs], [float(r["y"]) for r in obs], "x", color="orange", ms=4,
            label="obstacle (eq. (1))")
    ax.add_patch(plt.Circle((ball[1], ball[2]), BALL_RADIUS, color="orange", alpha=0.6))
    for x, y in [(-2.01, -1), (-2.01, 1), (2.01, 1), (2.01, -1)]:
        ax.plot(x, y, "ks", ms=6)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("vstereo_drive: loci (the paper's Fig. 10)")
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    out = os.path.join(images, "vstereo_drive_loci.png")
    fig.savefig(out, dpi=110)
    # Distance and direction to the obstacle from the robot's true pose, estimated and true.
    ts, d_est, d_true, a_est, a_true = [], [], [], [], []
    for r in obs:
        t = float(r["t"])
        _, x, y, yaw = truth_at(robot, t)
        ex, ey = float(r["x"]) - x, float(r["y"]) - y
        tx, ty = float(r["truth_x"]) - x, float(r["truth_y"]) - y
        ts.append(t)
        d_est.append(math.hypot(ex, ey))
        d_true.append(math.hypot(tx, ty))
        a_est.append(math.degrees(math.atan2(ey, ex) - yaw))
        a_true.append(math.degrees(math.atan2(ty, tx) - yaw))
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8))
    axes[0].plot(ts, d_est, "b.", label="eq. (1)")
    axes[0].plot(ts, d_true, "k-", label="truth")
    axes[0].set_xlabel("t (s)")
    axes[0].set_ylabel("distance L to the obstacle (m)")
    axes[0].set_title("Fig. 11: distance")
    axes[0].legend()
    axes[1].plot(ts, a_est, "b.", label="eq. (1)")
    axes[1].plot(ts, a_true, "k-", label="truth")
    axes[1].set_xlabel("t (s)")
    axes[1].set_ylabel("direction to the obstacle (deg, robot frame)")
    axes[1].set_title("Fig. 12: direction")
    axes[1].legend()
    fig.tight_layout()
    out2 = os.path.join(images, "vstereo_drive_obstacle.png")
    fig.savefig(out2, dpi=110)
    centre = min(math.hypot(s[1] - ball[1], s[2] - ball[2]) for s in robot)
    final = math.hypot(robot[-1][1] - 1.5, robot[-1][2] - 0.0)
    print("final error (truth, m): %.4f (control.goal_error_m %.4f)" % (final, metrics["control.goal_error_m"]))
    print("closest approach, centre to the ball's centre (truth, m): %.3f; to its surface: %.3f; "
          "body (half-diagonal %.3f m) to surface, a lower bound: %.3f" %
          (centre, centre - BALL_RADIUS, BODY_HALF_DIAGONAL, centre - BALL_RADIUS - BODY_HALF_DIAGONAL))
    if d_est:
        err = [abs(a - b) for a, b in zip(d_est, d_true)]
        print("obstacle distance error (m): mean %.4f, max %.4f over %d pairs, L from %.2f to %.2f m" %
              (sum(err) / len(err), max(err), len(err), min(d_true), max(d_true)))
    print("wrote " + out + ", " + out2)


def singular(run, images):
    scored = read_scored(run)
    robot = read_truth(run, "stereo_robot")
    fig, axes = plt.subplots(1, 2, figsize=(13, 4.6))
    ax = axes[0]
    th = [2 * math.pi * k / 360 for k in range(361)]
    ax.plot([SINGULAR_RADIUS * math.cos(t) for t in th], [SINGULAR_RADIUS * math.sin(t) for t in th], "m--",
            lw=1, label="singular circle")
    ax.plot([s[1] for s in robot], [s[2] for s in robot], "k-", label="truth")
    paper_t = {round(float(r["t"]), 3) for r in scored.get("vstereo.paper", [])}
    lsq = scored.get("vstereo.lsq", [])
    sing = [r for r in lsq if round(float(r["t"]), 3) not in paper_t]
    ax.plot([float(r["truth_x"]) for r in sing], [float(r["truth_y"]) for r in sing], "rx", ms=4,
            label="eq. (2) singular (or < 4 posts)")
    for x, y in [(-2.01, -1), (-2.01, 1), (2.01, 1), (2.01, -1)]:
        ax.plot(x, y, "ks", ms=6)
    ax.set_aspect("equal")
    ax.set_xlim(-2.7, 0.5)
    ax.set_ylim(-1.4, 1.4)
    ax.legend(fontsize=7)
    ax.set_title("vstereo_singular: path")
    ax = axes[1]
    for name, style in [("vstereo.paper", "g+"), ("vstereo.lsq", "b."), ("vstereo.fused", "k-")]:
        rows = scored.get(name, [])
        ax.plot([float(r["t"]) for r in rows], [1000 * float(r["position_error"]) for r in rows], style, ms=3,
                label=name)
    ax.set_yscale("log")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("position error (mm)")
    ax2 = ax.twinx()
    ax2.plot([s[0] for s in robot], [math.hypot(s[1], s[2]) - SINGULAR_RADIUS for s in robot], "m--", lw=1)
    ax2.set_ylabel("distance from the circle (m)", color="m")
    ax.legend(fontsize=7, loc="lower left")
    ax.set_title("errors along the path")
    fig.tight_layout()
    out = os.path.join(images, "vstereo_singular.png")
    fig.savefig(out, dpi=110)
    print("wrote " + out)


def obstacles(run, images, prefix="vstereo.objects_run"):
    scored = read_scored(run)
    robot = read_truth(run, "stereo_robot")
    with open(os.path.join(run, "metrics.json")) as f:
        metrics = json.load(f)["metrics"]
    objects = sorted({k[len(prefix) + 1:].split(".")[0] for k in metrics
                      if k.startswith(prefix + ".") and k.endswith(".expected") and k.count(".") == 3})
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    fig, (ax, bar) = plt.subplots(1, 2, figsize=(12, 4.8), gridspec_kw={"width_ratios": [1.6, 1]})
    ax.plot([r[1] for r in robot], [r[2] for r in robot], color="black", lw=1.5, label="stereo robot (truth)")
    for i, name in enumerate(objects):
        rows = scored.get(prefix + "." + name, [])
        c = colours[i % len(colours)]
        track = read_truth(run, name)
        if track:
            ax.plot([r[1] for r in track], [r[2] for r in track], color=c, lw=1, alpha=0.5)
        if rows:
            ax.plot([float(r["truth_x"]) for r in rows], [float(r["truth_y"]) for r in rows], "o", ms=9,
                    mfc="none", color=c, alpha=0.4)
            ax.plot([float(r["x"]) for r in rows], [float(r["y"]) for r in rows], ".", ms=4, color=c,
                    label=f"{name}: found (dots), its centre (circles)")
        elif track:
            ax.plot([], [], color=c, label=f"{name}: never found")
    for x, y in [(2.01, 1.0), (2.01, -1.0), (-2.01, 1.0), (-2.01, -1.0)]:
        ax.plot(x, y, "s", color="grey", ms=5)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="lower left")
    ax.set_title("matched detections, world frame (grey squares: the posts)", fontsize=9)
    expected = [metrics.get(f"{prefix}.{o}.expected", 0) for o in objects]
    detected = [metrics.get(f"{prefix}.{o}.detected", 0) for o in objects]
    hidden = [metrics.get(f"{prefix}.{o}.hidden", 0) for o in objects]
    xs = range(len(objects))
    bar.bar([x - 0.27 for x in xs], expected, width=0.27, label="expected (in range, in sight)", color="#bbbbbb")
    bar.bar(list(xs), detected, width=0.27, label="detected", color="#2a7fbf")
    bar.bar([x + 0.27 for x in xs], hidden, width=0.27, label="hidden behind a nearer object", color="#e08a2c")
    bar.set_xticks(list(xs))
    bar.set_xticklabels(objects)
    bar.set_ylabel("frame pairs")
    bar.legend(fontsize=7)
    bar.set_title(f"false detections: {metrics.get(prefix + '.false', 0):.0f} in "
                  f"{metrics.get(prefix + '.frames', 0):.0f} frame pairs", fontsize=9)
    fig.tight_layout()
    out = os.path.join(images, "vstereo_obstacles.png")
    fig.savefig(out, dpi=110)
    print("| object | expected | detected | detection rate | hidden | mean error of the found (m) |")
    print("|---|---|---|---|---|---|")
    for o, e, d, h in zip(objects, expected, detected, hidden):
        rate = metrics.get(f"{prefix}.{o}.detection_rate")
        err = metrics.get(f"{prefix}.{o}.position_error_m.mean")
        print(f"| {o} | {e:.0f} | {d:.0f} | {'-' if rate is None else f'{rate:.2f}'} | {h:.0f} | "
              f"{'-' if err is None else f'{err:.3f}'} |")
    print(f"false: {metrics.get(prefix + '.false', 0):.0f} ({metrics.get(prefix + '.false_per_frame', 0):.2f} per "
          f"frame pair); all found: {metrics.get(prefix + '.position_error_m.mean', float('nan')):.3f} m mean")
    print(out)


def main(argv):
    if len(argv) < 3 or argv[1] not in ("grid", "drive", "singular", "obstacles"):
        sys.exit(__doc__)
    images = argv[3] if len(argv) > 3 else "docs/images"
    {"grid": grid, "drive": drive, "singular": singular, "obstacles": obstacles}[argv[1]](argv[2], images)


if __name__ == "__main__":
    main(sys.argv)
