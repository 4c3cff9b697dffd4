#!/usr/bin/env python3
"""The MSL match (scenario msl_match) as one picture: the field from the run's world.json, each
robot's true path in its team's colour (cyan or magenta, keepers dashed), the ball's path in
orange with its restarts and the kicks' starts; below, each robot's distance to the ball over
time. docs/benchmarks.md, "The match", shows it.

    omnisim run msl_match --out out/msl_match
    /usr/bin/python3 scripts/msl_match_figure.py out/msl_match --out docs/images/msl_match.png
"""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "report"))
import omnisim_report as report  # noqa: E402  (the run's files, read and checked as the report does)

TEAM_COLOURS = {"cyan": "#0aa5c8", "magenta": "#c2188b"}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("run")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    plt = report.load_matplotlib()
    from matplotlib.patches import Polygon, Wedge

    world = report.read_world_map(os.path.join(args.run, "world.json"))
    truth_path = os.path.join(args.run, "truth.csv")
    _, rows = report.read_csv(truth_path, ("t", "entity", "x", "y"))
    tracks = {}
    for n, r in enumerate(rows, start=2):
        tracks.setdefault(r["entity"], []).append(
            tuple(report.number(r[c], truth_path, n, c) for c in ("t", "x", "y")))
    metrics = report.read_metrics(os.path.join(args.run, "metrics.json"))

    fig, (ax, axd) = plt.subplots(2, 1, figsize=(10, 10.5), gridspec_kw={"height_ratios": [3, 1.2]})
    for shape in world["shapes"]:
        colour = shape.get("colour", "#999999")
        if "ring" in shape:
            ring = shape["ring"]
            ax.add_patch(Wedge(ring["centre"][:2], ring["outer_m"], 0, 360, width=ring["outer_m"] - ring["inner_m"],
                               color=colour, lw=0, zorder=1))
        elif len(shape["polygon"]) >= 3:
            ax.add_patch(Polygon(shape["polygon"], closed=True, facecolor=colour, edgecolor="none", zorder=1))
    robots = [e["name"] for e in world["entities"] if e.get("kind") == "robot"]
    labelled = set()
    for name in robots:
        team = name.split("_")[0]
        colour = TEAM_COLOURS.get(team, "0.3")
        keeper = name.endswith("_1")
        label = None
        if (team, keeper) not in labelled:
            label = "%s %s (true path)" % (team, "keeper" if keeper else "players")
            labelled.add((team, keeper))
        points = [(p[1], p[2]) for p in tracks.get(name, [])]
        report.plot_runs(ax, points, label, color=colour, lw=1.6, ls="--" if keeper else "-", zorder=4)
        if points:
            ax.plot([points[-1][0]], [points[-1][1]], "o", color=colour, mec="0.1", ms=7, zorder=5)
    ball = [(p[1], p[2]) for p in tracks.get("ball", [])]
    report.plot_runs(ax, ball, "ball (true path; it restarts on the centre spot)", color="#ff8c00", lw=2.2, zorder=6)
    ax.set_xlim(-7.0, 7.0)
    ax.set_ylim(-5.0, 5.0)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, alpha=0.3)
    ax.set_title("msl_match, seed %s: %g kicks, %g goals, %g outs in %g s (robots' last places: dots)"
                 % (metrics["seed"],
                    report_metric(metrics, "match.kicks"), report_metric(metrics, "match.goals_total"),
                    report_metric(metrics, "match.outs"), tracks["ball"][-1][0] if "ball" in tracks else 0))
    ax.legend(loc="upper left", fontsize=8, framealpha=0.9)

    ball_at = {p[0]: (p[1], p[2]) for p in tracks.get("ball", [])}
    for name in robots:
        colour = TEAM_COLOURS.get(name.split("_")[0], "0.3")
        ts, ds = [], []
        for t, x, y in tracks.get(name, []):
            if t in ball_at:
                ts.append(t)
                ds.append(math.hypot(x - ball_at[t][0], y - ball_at[t][1]))
        axd.plot(ts, ds, color=colour, lw=1, alpha=0.8)
    axd.set_xlabel("simulation time t (s)")
    axd.set_ylabel("distance to the ball (m)")
    axd.set_ylim(bottom=0)
    axd.grid(True, alpha=0.3)
    axd.set_title("every robot's distance to the ball (cyan and magenta)", fontsize=10)
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print("wrote %s" % args.out)
    return 0


def report_metric(metrics, name):
    values = metrics.get("metrics", metrics) if isinstance(metrics, dict) else {}
    value = values.get(name)
    return value if isinstance(value, (int, float)) else float("nan")


if __name__ == "__main__":
    sys.exit(main())
