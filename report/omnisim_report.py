#!/usr/bin/env python3
"""omnisim's reports and plots (docs/reports.md), drawn with matplotlib.

omnisim calls this script; it is not meant to be run by hand, but it can be:

    omnisim_report.py run RUN_DIR --out report.html [--data-root ROOT]
    omnisim_report.py sweep SWEEP_DIR --out report.html [--data-root ROOT]
    omnisim_report.py plots SWEEP_DIR --metric NAME [--metric NAME ...]
    omnisim_report.py sun2004-k K.csv --out k_plot.png          (omnisim sun2004-view)
    omnisim_report.py gamallo-errors IMAGES.csv --out PNG --title T   (docs/results/gamallo.md)
    omnisim_report.py gamallo-sweep IMAGES.csv --out PNG --title T

`run` and `sweep` write one self-contained HTML page (every image inline as a data: URI); the
sweep's page links the pages of its worst jobs, written into the folder REPORT_jobs/ beside it.
`plots` draws each metric of DIR/summary.csv against each swept parameter with its 95 %
intervals into DIR/plots/ (`omnisim merge`). Every file is written to a temporary name and
renamed into place, so nothing half-written is left.

Exit codes: 0 ok, 2 bad input (the message names the file, the line where there is one, and
the rule), 4 internal error (matplotlib missing), 5 the output could not be written.
"""

import argparse
import base64
import csv
import html
import io
import json
import math
import os
import re
import shutil
import sys
import tempfile

EXIT_BAD_INPUT = 2
EXIT_INTERNAL = 4
EXIT_OUTPUT = 5

RUN_FILES = ("truth.csv", "estimates.csv", "metrics.json")  # what makes a folder a run
WORST_JOBS = 5  # the sweep page's worst jobs, each with its own run page
FRAMES_PER_CAMERA = 4  # sample frames shown per camera

PAPERS = {  # scenario name prefix -> (results doc, the paper)
    "sun2004_": ("sun2004.md", "Sun et al. 2004, conical mirror"),
    "gamallo_": ("gamallo.md", "Gamallo et al., fisheye on museum ceiling lights"),
    "stuttgart_": ("stuttgart.md", "RFC Stuttgart, hyperbolic + perspective stereo"),
    "vstereo_": ("vstereo.md", "vertical omni stereo"),
}


class BadInput(Exception):
    """Input that breaks a rule: FILE[:LINE]: RULE."""

    def __init__(self, file, rule, line=None):
        where = file if line is None else "%s:%d" % (file, line)
        super().__init__("%s: %s" % (where, rule))


class OutputError(Exception):
    pass


def load_matplotlib():
    """matplotlib with the Agg backend and byte-stable output, or exit 4 with what is missing."""
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except Exception as e:  # ImportError, or a broken install
        sys.stderr.write(
            "omnisim: the plots need matplotlib for %s (%s), which failed to import: %s\n"
            "  install it: apt-get install python3-matplotlib (scripts/setup.sh does)\n"
            % (sys.executable, sys.version.split()[0], e))
        sys.exit(EXIT_INTERNAL)
    matplotlib.rcParams.update({
        "svg.hashsalt": "omnisim",
        "figure.dpi": 100,
        "savefig.dpi": 100,
        "font.size": 10,
        "axes.grid": True,
        "grid.alpha": 0.3,
        "figure.constrained_layout.use": True,
    })
    return plt


def png_bytes(fig, plt):
    """The figure as PNG bytes, byte for byte the same for the same figure (no date, no version)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()


def data_uri(png):
    return "data:image/png;base64," + base64.b64encode(png).decode("ascii")


# ---------------------------------------------------------------------------------------------
# Reading the inputs, strictly


def read_json(path):
    """A JSON file's value, or BadInput naming its line where it is not JSON."""
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)
    except json.JSONDecodeError as e:
        raise BadInput(path, "not valid JSON: %s (column %d)" % (e.msg, e.colno), e.lineno)
    except UnicodeDecodeError as e:
        raise BadInput(path, "not UTF-8 text: %s" % e)


def read_metrics(path):
    """metrics.json: {"scenario": str, "seed": int, "metrics": {name: number or null}}."""
    if not os.path.isfile(path):
        raise BadInput(path, "missing: a run folder holds the metrics.json that `omnisim run` writes")
    doc = read_json(path)
    if not isinstance(doc, dict):
        raise BadInput(path, "must be a JSON object with scenario, seed and metrics")
    for key, kind, what in (("scenario", str, "a string"), ("seed", int, "a whole number"),
                            ("metrics", dict, "an object of metric names to numbers")):
        if key not in doc:
            raise BadInput(path, "%s: missing (must be %s)" % (key, what))
        if not isinstance(doc[key], kind) or isinstance(doc[key], bool):
            raise BadInput(path, "%s: must be %s" % (key, what))
    for name, value in doc["metrics"].items():
        if value is not None and (isinstance(value, bool) or not isinstance(value, (int, float))):
            raise BadInput(path, "metrics.%s: must be a number or null, but it is %r" % (name, value))
    return doc


def read_csv(path, required):
    """The rows of a CSV file as dicts; its header must hold the `required` columns."""
    if not os.path.isfile(path):
        raise BadInput(path, "missing")
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.reader(f)
        try:
            header = next(reader)
        except StopIteration:
            raise BadInput(path, "empty: the first line must be the header")
        missing = [c for c in required if c not in header]
        if missing:
            raise BadInput(path, "the header lacks the column(s) %s" % ", ".join(missing), 1)
        rows = []
        for n, fields in enumerate(reader, start=2):
            if len(fields) != len(header):
                raise BadInput(path, "%d fields, but the header has %d" % (len(fields), len(header)), n)
            rows.append(dict(zip(header, fields)))
    return header, rows


def number(text, path, line, column):
    try:
        v = float(text)
    except ValueError:
        raise BadInput(path, "%s: must be a number, but it is '%s'" % (column, text), line)
    return v


def read_yaml(path):
    """A YAML file (the scenario) or None where PyYAML or the file is missing."""
    try:
        import yaml
    except ImportError:
        return None
    try:
        with open(path, encoding="utf-8") as f:
            return yaml.safe_load(f)
    except (OSError, yaml.YAMLError):
        return None


# ---------------------------------------------------------------------------------------------
# Writing, atomically


def write_atomically(path, text):
    folder = os.path.dirname(os.path.abspath(path))
    try:
        fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".tmp-", dir=folder)
    except OSError as e:
        raise OutputError("--out %s: cannot write there: %s" % (path, e.strerror))
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            f.write(text)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except OSError as e:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise OutputError("--out %s: cannot write it: %s" % (path, e.strerror))


def write_bytes_atomically(path, data):
    folder = os.path.dirname(os.path.abspath(path))
    try:
        fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".tmp-", dir=folder)
        with os.fdopen(fd, "wb") as f:
            f.write(data)
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except OSError as e:
        raise OutputError("cannot write %s: %s" % (path, e.strerror))


# ---------------------------------------------------------------------------------------------
# HTML

STYLE = """
body { font-family: sans-serif; margin: 2em auto; max-width: 1100px; color: #222; }
h1 { font-size: 1.6em; } h2 { font-size: 1.25em; border-bottom: 1px solid #ccc; margin-top: 2em; }
table { border-collapse: collapse; margin: 0.5em 0; font-size: 0.9em; }
th, td { border: 1px solid #ccc; padding: 2px 8px; text-align: left; }
td.num { text-align: right; font-family: monospace; }
tr.missed td { background: #fdd; } tr.ok td.result { background: #dfd; }
img { max-width: 100%; border: 1px solid #ddd; }
figure { display: inline-block; margin: 0.5em; vertical-align: top; }
figcaption { font-size: 0.85em; max-width: 520px; overflow-wrap: anywhere; }
figure img { max-width: 520px; }
pre { background: #f6f6f6; padding: 0.5em; overflow-x: auto; font-size: 0.85em; }
.note { color: #555; font-size: 0.9em; }
"""


def esc(text):
    return html.escape(str(text), quote=True)


def fmt(value):
    if value is None:
        return "null"
    if isinstance(value, float):
        return "%.6g" % value
    return str(value)


def table(header, rows, classes=None, numeric=()):
    out = ["<table>"]
    if any(header):  # a key-value table has no header row
        out.append("<tr>" + "".join("<th>%s</th>" % esc(h) for h in header) + "</tr>")
    for i, row in enumerate(rows):
        cls = ' class="%s"' % classes[i] if classes and classes[i] else ""
        cells = []
        for j, cell in enumerate(row):
            attr = ' class="num"' if j in numeric else ""
            if header[j] == "result":
                attr = ' class="result"'
            cells.append("<td%s>%s</td>" % (attr, cell))
        out.append("<tr%s>%s</tr>" % (cls, "".join(cells)))
    out.append("</table>")
    return "\n".join(out)


def page(title, body):
    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            "<title>%s</title>\n<style>%s</style>\n</head>\n<body>\n<h1>%s</h1>\n%s\n</body>\n</html>\n"
            % (esc(title), STYLE, esc(title), body))


def img(uri, alt, caption=None):
    tag = '<img src="%s" alt="%s">' % (uri, esc(alt))
    if caption is None:
        return "<p>%s</p>" % tag
    return "<figure>%s<figcaption>%s</figcaption></figure>" % (tag, caption)


def markdown_inline(text):
    text = esc(text)
    text = re.sub(r"\*\*(.+?)\*\*", r"<b>\1</b>", text)
    text = re.sub(r"`([^`]+)`", r"<code>\1</code>", text)
    text = re.sub(r"\[([^\]]+)\]\([^)]+\)", r"\1", text)
    return text


def markdown_tables(lines):
    """The markdown tables among `lines` as HTML tables."""
    out, block = [], []
    for line in lines + [""]:
        if line.startswith("|"):
            block.append(line)
            continue
        if len(block) >= 2:
            cells = [[c.strip() for c in row.strip().strip("|").split("|")] for row in block]
            body = [r for r in cells[1:] if not all(re.fullmatch(r":?-+:?", c) for c in r)]
            out.append(table([markdown_inline(c) for c in cells[0]],
                             [[markdown_inline(c) for c in r] for r in body]))
        block = []
    return out


# ---------------------------------------------------------------------------------------------
# A run


def find_scenario(run_dir, name, data_root):
    """The scenario file the run came from: a sweep job's scenario.yaml beside its out/, else
    <data root>/scenarios/NAME.yaml. None when neither exists."""
    parent = os.path.dirname(os.path.abspath(run_dir))
    if os.path.basename(os.path.abspath(run_dir)) == "out" and os.path.isfile(os.path.join(parent, "scenario.yaml")):
        return os.path.join(parent, "scenario.yaml")
    if data_root and re.fullmatch(r"[A-Za-z0-9_.-]+", name):
        path = os.path.join(data_root, "scenarios", name + ".yaml")
        if os.path.isfile(path):
            return path
    return None


def expect_rows(scenario, metrics):
    rows, classes = [], []
    expect = scenario.get("expect") if isinstance(scenario, dict) else None
    if not isinstance(expect, dict):
        return rows, classes
    for name in sorted(expect):
        bounds = expect[name] if isinstance(expect[name], dict) else {}
        value = metrics.get(name)
        ok = value is not None
        rule = []
        if "min" in bounds:
            rule.append(">= %s" % fmt(bounds["min"]))
            ok = ok and value >= bounds["min"]
        if "max" in bounds:
            rule.append("<= %s" % fmt(bounds["max"]))
            ok = ok and value <= bounds["max"]
        rows.append([esc(name), esc(" and ".join(rule)), esc(fmt(value)), "ok" if ok else "MISSED"])
        classes.append("ok" if ok else "missed")
    return rows, classes


def error_plot(run_dir, plt):
    """Position and heading error over time, from estimates.csv and scored.csv."""
    est_path = os.path.join(run_dir, "estimates.csv")
    _, est = read_csv(est_path, ("t", "robot", "quantity", "error"))
    series = {}  # (robot, kind) -> {t: [..]}
    for n, row in enumerate(est, start=2):
        t = number(row["t"], est_path, n, "t")
        e = number(row["error"], est_path, n, "error")
        q = row["quantity"]
        if q in ("x", "y"):
            series.setdefault((row["robot"], "pose"), {}).setdefault(t, {})[q] = e
        elif q == "yaw":
            series.setdefault((row["robot"], "yaw"), {})[t] = abs(math.degrees(e))
        elif q in ("ball_x", "ball_y", "ball_z"):
            series.setdefault((row["robot"], "ball"), {}).setdefault(t, {})[q] = e
    scored_path = os.path.join(run_dir, "scored.csv")
    scored = {}
    if os.path.isfile(scored_path):
        _, rows = read_csv(scored_path, ("t", "robot", "name", "position_error"))
        for n, row in enumerate(rows, start=2):
            key = "%s %s" % (row["robot"], row["name"])
            scored.setdefault(key, ([], []))
            scored[key][0].append(number(row["t"], scored_path, n, "t"))
            scored[key][1].append(number(row["position_error"], scored_path, n, "position_error"))
    if not series and not scored:
        return None
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(11, 6.5), sharex=True)
    for (robot, kind), values in sorted(series.items()):
        ts = sorted(values)
        if kind == "pose":
            ax1.plot(ts, [math.hypot(values[t].get("x", 0.0), values[t].get("y", 0.0)) for t in ts],
                     label="%s pose (controller's estimate)" % robot)
        elif kind == "ball":
            ax1.plot(ts, [math.sqrt(sum(v * v for v in values[t].values())) for t in ts],
                     label="%s ball (controller's estimate, 3D)" % robot)
        else:
            ax2.plot(ts, [values[t] for t in ts], label="%s heading" % robot)
    for key in sorted(scored):
        ts, es = scored[key]
        ax1.plot(ts, es, ".", markersize=3, label="%s (scored at its stamp)" % key)
    ys = sorted(y for line in ax1.lines for y in line.get_ydata() if y > 0)
    if ys and ys[-1] > 30 * ys[len(ys) // 2]:  # a few large errors would flatten the rest
        ax1.set_yscale("log")
        ax1.set_ylabel("position error (m, log scale)")
    else:
        ax1.set_ylabel("position error (m)")
        ax1.set_ylim(bottom=0)
    ax1.set_title("Estimation error over time")
    ax2.set_xlabel("simulation time t (s)")
    ax2.set_ylabel("heading error (deg)")
    ax2.set_ylim(bottom=0)
    for ax in (ax1, ax2):
        if ax.lines:
            ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
        else:
            ax.text(0.5, 0.5, "no estimates", transform=ax.transAxes, ha="center")
    return png_bytes(fig, plt)


WORLD_FORMAT = "omnisim_world_map"  # world.json, written by omnisim run (docs/scenarios.md)
MAP_SMALL_SHAPE_M = 3.0  # m: shapes smaller than this each way (goals, posts, props) set the view
PATH_JUMP_M = 0.5  # m between two truth rows beyond which an entity was placed, not moved
ROBOT_COLOURS = ("#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#8c564b", "#e377c2")
# The scored estimates' dots: none of them red, the first robot's truth.
ESTIMATE_COLOURS = ("#ff7f0e", "#17becf", "#bcbd22", "#1f77b4", "#9467bd", "#7f7f7f", "#2ca02c", "#e377c2")


def read_world_map(path):
    """world.json: the map omnisim run writes beside truth.csv, checked for its form."""
    doc = read_json(path)
    if not isinstance(doc, dict) or doc.get("format") != WORLD_FORMAT:
        raise BadInput(path, "format: must be %s" % WORLD_FORMAT)
    for key in ("shapes", "landmarks", "entities"):
        if not isinstance(doc.get(key), list):
            raise BadInput(path, "%s: must be a list" % key)
    for i, shape in enumerate(doc["shapes"]):
        if not isinstance(shape, dict) or ("polygon" not in shape) == ("ring" not in shape):
            raise BadInput(path, "shapes[%d]: must hold a polygon or a ring" % i)
    return doc


def split_at_jumps(points):
    """A path as runs of points no more than PATH_JUMP_M apart (a placement starts a new run)."""
    runs = []
    for p in points:
        if runs and math.hypot(p[0] - runs[-1][-1][0], p[1] - runs[-1][-1][1]) <= PATH_JUMP_M:
            runs[-1].append(p)
        else:
            runs.append([p])
    return runs


def plot_runs(ax, points, label, **style):
    """The path's runs as lines (one legend entry); single points of a placement as dots."""
    for run in split_at_jumps(points):
        xs, ys = [p[0] for p in run], [p[1] for p in run]
        if len(run) == 1:
            ax.plot(xs, ys, ".", color=style.get("color"), ms=3, label=label)
        else:
            ax.plot(xs, ys, label=label, **style)
        label = None


def trajectory_figure(run_dir, plt):
    """The run over the world's map (world.json): each robot's true path, its controller's
    estimate (estimates.csv) and every scored estimate (scored.csv), the occluders', the ball's;
    axes in m, equal aspect; below, the ball's height over time when it leaves the floor. None
    when the run has no world.json (a run of an older omnisim)."""
    world_path = os.path.join(run_dir, "world.json")
    if not os.path.isfile(world_path):
        return None
    from matplotlib.patches import Polygon, Wedge
    world = read_world_map(world_path)
    truth_path = os.path.join(run_dir, "truth.csv")
    _, truth = read_csv(truth_path, ("t", "entity", "x", "y", "z"))
    tracks = {}
    for n, r in enumerate(truth, start=2):
        tracks.setdefault(r["entity"], []).append(
            tuple(number(r[c], truth_path, n, c) for c in ("t", "x", "y", "z")))
    est_path = os.path.join(run_dir, "estimates.csv")
    _, est = read_csv(est_path, ("t", "robot", "quantity", "estimate"))
    estimate = {}  # (robot, "pose" | "ball") -> {t: {quantity: value}}
    for n, r in enumerate(est, start=2):
        q = r["quantity"]
        kind = "pose" if q in ("x", "y") else "ball" if q in ("ball_x", "ball_y", "ball_z") else None
        if kind:
            estimate.setdefault((r["robot"], kind), {}).setdefault(
                number(r["t"], est_path, n, "t"), {})[q] = number(r["estimate"], est_path, n, "estimate")
    scored = {}
    scored_path = os.path.join(run_dir, "scored.csv")
    if os.path.isfile(scored_path):
        _, rows = read_csv(scored_path, ("t", "robot", "name", "x", "y"))
        for n, r in enumerate(rows, start=2):
            scored.setdefault((r["robot"], r["name"]), []).append(
                (number(r["x"], scored_path, n, "x"), number(r["y"], scored_path, n, "y")))
    kinds = {e.get("name"): e.get("kind") for e in world["entities"] if isinstance(e, dict)}
    ball_radius = float(world.get("ball_radius_m", 0.0) or 0.0)
    ball_track = tracks.get("ball", []) if kinds.get("ball") == "ball" else []
    ball_top = max((p[3] for p in ball_track), default=0.0)
    height_panel = bool(ball_track) and ball_top > ball_radius + 0.05

    fig = plt.figure()
    if height_panel:
        ax, axh = fig.subplots(2, 1, gridspec_kw={"height_ratios": [4, 1.2]})
    else:
        ax = fig.subplots()
    # The view holds the paint, the small shapes (goals, posts, props), the landmarks and every
    # path; the hall's floor and walls around them are drawn but do not widen it.
    xs, ys = [], []
    wide = []
    for shape in world["shapes"]:
        colour = shape.get("colour", "#999999")
        if "ring" in shape:
            ring = shape["ring"]
            c, outer, inner = ring["centre"], ring["outer_m"], ring["inner_m"]
            ax.add_patch(Wedge((c[0], c[1]), outer, 0, 360, width=outer - inner, color=colour, lw=0, zorder=1))
            xs += [c[0] - outer, c[0] + outer]
            ys += [c[1] - outer, c[1] + outer]
        elif len(shape["polygon"]) >= 3:
            poly = shape["polygon"]
            ax.add_patch(Polygon(poly, closed=True, facecolor=colour, edgecolor="none", zorder=1))
            extent = max(max(p[k] for p in poly) - min(p[k] for p in poly) for k in (0, 1))
            if shape.get("kind") == "paint" or extent < MAP_SMALL_SHAPE_M:
                xs += [p[0] for p in poly]
                ys += [p[1] for p in poly]
            else:
                wide.append(poly)
    lights = [l for l in world["landmarks"] if l.get("kind") == "light"]
    if lights:
        ax.plot([l["position"][0] for l in lights], [l["position"][1] for l in lights], "o", ms=7, mfc="#ffe066",
                mec="0.2", zorder=3, label="ceiling lights (world.json)")
        for l in lights:
            ax.annotate(l.get("label", ""), (l["position"][0], l["position"][1]), xytext=(4, 4),
                        textcoords="offset points", fontsize=6, color="0.15", zorder=3)
        xs += [l["position"][0] for l in lights]
        ys += [l["position"][1] for l in lights]
    robots = [e["name"] for e in world["entities"] if e.get("kind") == "robot"]
    occluder_label = "occluders (true paths)"
    for e in world["entities"]:
        points = [(p[1], p[2]) for p in tracks.get(e.get("name"), [])]
        xs += [p[0] for p in points]
        ys += [p[1] for p in points]
        if e.get("kind") == "occluder":
            plot_runs(ax, points, occluder_label, color="0.35", lw=1, zorder=4)
            occluder_label = None
    if ball_track:
        plot_runs(ax, [(p[1], p[2]) for p in ball_track], "ball (truth)", color="#ff8c00", lw=1.5, zorder=5)
        ax.plot([ball_track[0][1]], [ball_track[0][2]], "o", color="#ff8c00", mec="0.1", ms=6, zorder=5,
                label="ball at the start")
    k = 0
    for i, name in enumerate(robots):
        colour = ROBOT_COLOURS[i % len(ROBOT_COLOURS)]
        entity = next(e for e in world["entities"] if e.get("name") == name)
        if entity.get("course"):
            c = entity["course"]
            ax.plot([p[0] for p in c], [p[1] for p in c], ":", color="white", lw=1.2, zorder=4)
            ax.plot([p[0] for p in c[1:]], [p[1] for p in c[1:]], "x", color="white", mec="0.2", ms=7, mew=1.5,
                    zorder=4, label="%s course (waypoints)" % name)
            xs += [p[0] for p in c]
            ys += [p[1] for p in c]
        points = [(p[1], p[2]) for p in tracks.get(name, [])]
        plot_runs(ax, points, "%s truth" % name, color=colour, lw=2.2, zorder=6)
        if points:
            ax.plot([points[0][0]], [points[0][1]], "o", mfc="none", mec=colour, ms=10, mew=2, zorder=6)
            ax.plot([points[-1][0]], [points[-1][1]], "o", color=colour, ms=6, zorder=6)
        pose = estimate.get((name, "pose"), {})
        ts = sorted(t for t in pose if "x" in pose[t] and "y" in pose[t])
        if ts:
            plot_runs(ax, [(pose[t]["x"], pose[t]["y"]) for t in ts], "%s estimate (controller's)" % name,
                      color="black" if len(robots) == 1 else colour, lw=1, ls="--", zorder=7)
        for (robot, est_name), pts in sorted(scored.items()):
            if robot != name:
                continue
            ax.plot([p[0] for p in pts], [p[1] for p in pts], ".", ms=4 if len(pts) < 200 else 2, zorder=5.5,
                    color=ESTIMATE_COLOURS[k % len(ESTIMATE_COLOURS)],
                    label="%s (scored)" % est_name if len(robots) == 1 else "%s %s (scored)" % (name, est_name))
            k += 1
        ball_est = estimate.get((name, "ball"), {})
        bts = sorted(t for t in ball_est if len(ball_est[t]) == 3)
        if bts and i == 0:
            plot_runs(ax, [(ball_est[t]["ball_x"], ball_est[t]["ball_y"]) for t in bts],
                      "%s's ball estimate" % name, color="#1f3fbf", lw=1, zorder=7)
    if not xs:  # nothing small: the whole world
        xs = [p[0] for poly in wide for p in poly]
        ys = [p[1] for poly in wide for p in poly]
    aspect = 0.7
    if xs:
        pad = 0.04 * max(max(xs) - min(xs), max(ys) - min(ys), 1.0)
        ax.set_xlim(min(xs) - pad, max(xs) + pad)
        ax.set_ylim(min(ys) - pad, max(ys) + pad)
        aspect = (max(ys) - min(ys) + 2 * pad) / (max(xs) - min(xs) + 2 * pad)
    # The map 8 in wide (its height as the world's, within 3 to 9 in), the legend beside it.
    map_height = min(9.0, max(3.0, 8.0 * aspect)) + 0.9
    fig.set_size_inches(12.5, map_height + (2.4 if height_panel else 0.0))
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.grid(True, color="0.5", alpha=0.35)
    ax.set_axisbelow(False)
    ax.set_title("%s over the map of %s (top view)" % (world.get("scenario", ""), world.get("world", "")))
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, markerscale=1.5)
    if height_panel:
        axh.plot([p[0] for p in ball_track], [p[3] for p in ball_track], color="#ff8c00", lw=1.5,
                 label="ball centre (truth)")
        ball_est = estimate.get((robots[0], "ball"), {}) if robots else {}
        bts = sorted(t for t in ball_est if len(ball_est[t]) == 3)
        if bts:
            axh.plot(bts, [ball_est[t]["ball_z"] for t in bts], ".", color="#1f3fbf", ms=2,
                     label="%s's ball estimate" % robots[0])
        axh.set_ylim(0, 1.1 * ball_top)
        axh.set_xlabel("simulation time t (s)")
        axh.set_ylabel("ball height (m)")
        axh.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)
    return png_bytes(fig, plt)


def camera_times(scenario):
    """ROBOT.CAMERA -> (rate_hz, phase_s) from the scenario file (defaults 30 Hz, 0 s)."""
    out = {}
    if not isinstance(scenario, dict):
        return out
    for robot in scenario.get("robots") or []:
        if not isinstance(robot, dict):
            continue
        for cam in robot.get("cameras") or []:
            if isinstance(cam, dict) and "name" in cam:
                out["%s.%s" % (robot.get("name"), cam["name"])] = (
                    float(cam.get("rate_hz", 30)), float(cam.get("phase_s", 0)))
    return out


def frames_section(run_dir, scenario, scored_rows):
    frames_dir = os.path.join(run_dir, "frames")
    if not os.path.isdir(frames_dir):
        return "<p class=\"note\">No frames: the scenario writes none (<code>frames: {every: N}</code>).</p>"
    by_camera = {}
    for name in sorted(os.listdir(frames_dir)):
        m = re.fullmatch(r"(.+)_(\d{6})\.png", name)
        if m:
            by_camera.setdefault(m.group(1), []).append((int(m.group(2)), name))
    times = camera_times(scenario)
    parts = []
    for camera in sorted(by_camera):
        frames = by_camera[camera]
        if len(frames) > FRAMES_PER_CAMERA:
            step = (len(frames) - 1) / (FRAMES_PER_CAMERA - 1)
            frames = [frames[round(i * step)] for i in range(FRAMES_PER_CAMERA)]
        parts.append("<h3>%s (%d of %d frames written)</h3>" % (esc(camera), len(frames), len(by_camera[camera])))
        for index, name in frames:
            with open(os.path.join(frames_dir, name), "rb") as f:
                data = f.read()
            found = "the scenario file was not found: the frame's time is unknown"
            if camera in times:
                rate, phase = times[camera]
                t = phase + index / rate
                robot = camera.split(".")[0]
                near = [r for r in scored_rows if r["robot"] == robot and abs(float(r["t"]) - t) < 0.6e-3]
                if near:
                    found = "; ".join("%s: (%s, %s) m, error %s m" % (esc(r["name"]), r["x"], r["y"],
                                                                      r["position_error"]) for r in near)
                else:
                    found = "no scored estimate stamped at this frame"
                found = "t = %.4f s. What the stages found: %s" % (t, found)
            parts.append(img(data_uri(data), name, "<code>%s</code><br>%s" % (esc(name), found)))
    return "\n".join(parts)


def scored_table(metrics):
    """This run's scored estimates (every NAME with NAME.count): their errors, from metrics.json."""
    names = sorted(k[:-len(".count")] for k in metrics if k.endswith(".count") and not k.startswith("robot.")
                   and any(m.startswith(k[:-len("count")] + "position_error") for m in metrics))
    columns = (("count", "count"), ("position_error_m.mean", "position mean (m)"),
               ("position_error_m.p95", "p95 (m)"), ("position_error_m.max", "max (m)"),
               ("heading_error_deg.mean", "heading mean (deg)"), ("heading_error_deg.max", "max (deg)"),
               ("position_error_3d_m.mean", "3D mean (m)"), ("rms_3d_m", "3D RMS (m)"))
    rows = [["<code>%s</code>" % esc(n)] + [esc(fmt(metrics.get(n + "." + c, ""))) if n + "." + c in metrics else ""
                                            for c, _ in columns] for n in names]
    if not rows:
        return ""
    return ("<h3>This run's scored estimates</h3>" +
            table(["estimate"] + [label for _, label in columns], rows, numeric=tuple(range(1, len(columns) + 1))))


def paper_section(name, data_root, metrics):
    for prefix, (doc, paper) in PAPERS.items():
        if not name.startswith(prefix):
            continue
        path = os.path.join(data_root or "", "docs", "results", doc)
        link = '<a href="%s">docs/results/%s</a>' % (esc("file://" + os.path.abspath(path)), esc(doc))
        if not os.path.isfile(path):
            return "<p>%s: the results are in %s (not found under the data root).</p>" % (esc(paper), link)
        with open(path, encoding="utf-8") as f:
            lines = f.read().splitlines()
        sections, current = {}, None
        for line in lines:
            if line.startswith("## "):
                current = line[3:].strip()
                sections[current] = []
            elif current is not None:
                sections[current].append(line)
        chosen = [(h, body) for h, body in sections.items() if "`%s`" % name in h]
        out = ["<p>%s. The paper's values beside omnisim's, as %s documents them (values of the "
               "documented run, not recomputed from this one), then this run's scored estimates.</p>" % (esc(paper), link)]
        if not chosen:
            out.append("<p class=\"note\">%s has no section on <code>%s</code>.</p>" % (esc(doc), esc(name)))
        for heading, body in chosen:
            tables = markdown_tables(body)
            out.append("<h3>%s</h3>" % markdown_inline(heading))
            out.extend(tables if tables else ["<p class=\"note\">(the section has no table)</p>"])
        out.append(scored_table(metrics))
        return "\n".join(out)
    return None


def check_run_dir(run_dir):
    if not os.path.isdir(run_dir):
        raise BadInput(run_dir, "not a folder")
    missing = [f for f in RUN_FILES if not os.path.isfile(os.path.join(run_dir, f))]
    if missing and os.path.isfile(os.path.join(run_dir, "jobs.csv")):
        return "sweep"
    if missing == list(RUN_FILES):
        raise BadInput(run_dir, "neither a run folder (%s, as `omnisim run --out DIR` writes) nor a sweep "
                       "folder (jobs.csv, as `omnisim sweep --out DIR` writes)" % ", ".join(RUN_FILES))
    if missing:
        raise BadInput(os.path.join(run_dir, missing[0]),
                       "missing: a run folder holds %s" % ", ".join(RUN_FILES))
    return "run"


def run_page(run_dir, data_root, plt, back_link=None):
    doc = read_metrics(os.path.join(run_dir, "metrics.json"))
    metrics = doc["metrics"]
    name = doc["scenario"]
    scenario_file = find_scenario(run_dir, name, data_root)
    scenario = read_yaml(scenario_file) if scenario_file else None
    body = []
    if back_link:
        body.append('<p><a href="%s">back to the sweep</a></p>' % esc(back_link))
    body.append("<h2>Scenario</h2>")
    rows = [["name", "<code>%s</code>" % esc(name)], ["seed", esc(doc["seed"])],
            ["run folder", "<code>%s</code>" % esc(os.path.abspath(run_dir))]]
    if isinstance(scenario, dict) and scenario.get("description"):
        rows.append(["description", esc(scenario["description"])])
    rows.append(["scenario file", "<code>%s</code>" % esc(scenario_file) if scenario_file else
                 "not found (neither a sweep job's scenario.yaml nor scenarios/%s.yaml under the data root)" % esc(name)])
    body.append(table(["", ""], rows))
    if scenario_file:
        with open(scenario_file, encoding="utf-8", errors="replace") as f:
            body.append("<details><summary>the scenario file</summary><pre>%s</pre></details>" % esc(f.read()))

    body.append("<h2>Expectations</h2>")
    if scenario is None:
        body.append("<p class=\"note\">Unknown: the scenario file was not found.</p>")
    else:
        rows, classes = expect_rows(scenario, metrics)
        body.append(table(["metric", "rule", "value", "result"], rows, classes, numeric=(2,)) if rows
                    else "<p class=\"note\">The scenario has no <code>expect:</code>.</p>")

    body.append("<h2>Trajectory over the map</h2>")
    traj = trajectory_figure(run_dir, plt)
    fallback = os.path.join(run_dir, "trajectory.png")
    if traj:
        body.append(img(data_uri(traj), "trajectory over the map"))
    elif os.path.isfile(fallback):  # a run without world.json: its own quick look
        with open(fallback, "rb") as f:
            body.append(img(data_uri(f.read()), "trajectory.png",
                            "the run's trajectory.png: the run has no world.json to draw the map from"))
    else:
        body.append("<p class=\"note\">%s and %s are missing.</p>" % (esc(os.path.join(run_dir, "world.json")),
                                                                     esc(fallback)))

    body.append("<h2>Error over time</h2>")
    plot = error_plot(run_dir, plt)
    body.append(img(data_uri(plot), "error over time") if plot else
                "<p class=\"note\">No estimates were made (estimates.csv and scored.csv are empty).</p>")

    body.append("<h2>Sample frames</h2>")
    scored_rows = []
    if os.path.isfile(os.path.join(run_dir, "scored.csv")):
        scored_rows = read_csv(os.path.join(run_dir, "scored.csv"), ("t", "robot", "name"))[1]
    body.append(frames_section(run_dir, scenario, scored_rows))

    paper = paper_section(name, data_root, metrics)
    if paper:
        body.append("<h2>The paper's tables</h2>")
        body.append(paper)

    timing = sorted(k for k in metrics if k.startswith("timing.") or "time_ms" in k or "landmarks_ms" in k)
    body.append("<h2>Timing</h2>")
    body.append(table(["metric", "value"], [[esc(k), esc(fmt(metrics[k]))] for k in timing], numeric=(1,))
                if timing else "<p class=\"note\">The run wrote no timing metrics.</p>")

    body.append("<h2>Metrics</h2>")
    body.append(table(["metric", "value"], [[esc(k), esc(fmt(metrics[k]))] for k in sorted(metrics)
                                            if not k.startswith("robot.")], numeric=(1,)))
    return page("omnisim run: %s (seed %d)" % (name, doc["seed"]), "\n".join(body))


# ---------------------------------------------------------------------------------------------
# A sweep


def read_summary(sweep_dir):
    path = os.path.join(sweep_dir, "summary.csv")
    if not os.path.isfile(path):
        raise BadInput(path, "missing: run `omnisim merge %s` first" % sweep_dir)
    header, rows = read_csv(path, ("cell", "metric", "count", "mean", "std", "ci95_low", "ci95_high", "min", "max"))
    axes = header[1:header.index("metric")]
    return path, axes, rows


def is_number(text):
    try:
        float(text)
        return True
    except ValueError:
        return False


def sweep_plots(sweep_dir, metrics, plt):
    """metric -> axis -> PNG bytes: the cell means with their 95 % intervals against the axis,
    one line per combination of the other axes' values."""
    path, axes, rows = read_summary(sweep_dir)
    known = sorted({r["metric"] for r in rows})
    for m in metrics:
        if m not in known:
            raise BadInput(path, "plots: no job wrote the metric '%s' (metrics: %s)" % (m, ", ".join(known[:20]) +
                                                                                     (" ..." if len(known) > 20 else "")))
    out = {}
    if not axes:
        return out
    for m in metrics:
        cells = [r for r in rows if r["metric"] == m and r["mean"] != ""]
        out[m] = {}
        # one_at_a_time leaves an axis empty where the cell keeps the base scenario's own value:
        # the base cell (every axis empty) is drawn as a band, the cells of other axes not at all.
        base = [r for r in cells if all(r[a] == "" for a in axes)]
        for axis in axes:
            others = [a for a in axes if a != axis]
            on_axis = [r for r in cells if r[axis] != ""]
            # A list axis of which one component varies ([0, 0, 0.5], [0, 0, 1], ...: a mount's
            # rotation) is drawn against that component.
            component = varying_component([r[axis] for r in on_axis])
            label_axis = axis if component is None else "%s[%d]" % (axis, component)
            if component is not None:
                on_axis = [dict(r, **{axis: number_list(r[axis])[component]}) for r in on_axis]
            numeric = bool(on_axis) and all(is_number(r[axis]) for r in on_axis)
            categories = sorted({r[axis] for r in on_axis}, key=lambda v: float(v) if numeric else v)
            groups = {}
            for r in on_axis:
                groups.setdefault(tuple(r[a] for a in others), []).append(r)
            fig, ax = plt.subplots(figsize=(7, 4.5))
            many = len(groups) > 10
            values = [float(r[axis]) for r in on_axis] if numeric else []
            log_x = numeric and min(values) > 0 and max(values) / min(values) >= 10
            span = (math.log10(max(values) / min(values)) if log_x else max(values) - min(values)) if numeric else 1.0
            for g, (key, members) in enumerate(sorted(groups.items())):
                members.sort(key=lambda r: float(r[axis]) if numeric else categories.index(r[axis]))
                # Each line shifted a little sideways, so that intervals at one value do not hide
                # each other (at most 1.5 % of the axis's span apart).
                shift = 0.0 if many else (g - (len(groups) - 1) / 2.0) * 0.015 * (span or 1.0)
                if log_x:
                    xs = [float(r[axis]) * 10 ** shift for r in members]
                elif numeric:
                    xs = [float(r[axis]) + shift for r in members]
                else:
                    xs = [categories.index(r[axis]) + shift for r in members]
                ys = [float(r["mean"]) for r in members]
                lo = [y - float(r["ci95_low"]) if r["ci95_low"] else 0.0 for y, r in zip(ys, members)]
                hi = [float(r["ci95_high"]) - y if r["ci95_high"] else 0.0 for y, r in zip(ys, members)]
                label = ", ".join("%s = %s" % (a, v if v != "" else "the base's") for a, v in zip(others, key)) \
                    or "mean of the seeds"
                ax.errorbar(xs, ys, yerr=[lo, hi], fmt="o" if many else "o-", capsize=4, markersize=4,
                            color="C0" if many else None, label=None if many and g else
                            ("cells (mean, 95 % interval)" if many else label))
            for r in base:
                mean = float(r["mean"])
                ax.axhline(mean, color="0.4", ls="--", lw=1, label="the base scenario (cell %s; band: 95 %% interval)" % r["cell"])
                if r["ci95_low"] and r["ci95_high"]:
                    ax.axhspan(float(r["ci95_low"]), float(r["ci95_high"]), color="0.5", alpha=0.15, lw=0)
            if log_x:
                ax.set_xscale("log")
                ax.set_xticks(sorted(set(values)))
                ax.set_xticklabels(["%g" % v for v in sorted(set(values))])
                ax.minorticks_off()
            elif numeric and len(set(values)) <= 12:
                ax.set_xticks(sorted(set(values)))
                ax.set_xticklabels(["%g" % v for v in sorted(set(values))])
            if not numeric:
                ax.set_xticks(range(len(categories)))
                ax.set_xticklabels(categories, rotation=20, ha="right")
            ax.set_xlabel(label_axis + axis_unit(axis) + (" (log scale)" if log_x else ""))
            ax.set_ylabel(m + unit_of(m))
            short = label_axis.split(".")
            short = ".".join(short[-2:]) if short[-1].isdigit() else short[-1]  # position.2, not 2
            ax.set_title("%s against %s\n(mean over the seeds, bars: 95 %% interval)" % (m, short), fontsize=10)
            ax.margins(x=0.08, y=0.12)
            ax.legend(fontsize=8, title=None if many else ("other axes" if others else None))
            out[m][axis] = png_bytes(fig, plt)
    return out


def number_list(text):
    """The components of a flow list of numbers as written ("[0, 0, 0.5]"), else None."""
    if not (text.startswith("[") and text.endswith("]")):
        return None
    parts = [p.strip() for p in text[1:-1].split(",")]
    return parts if parts and all(is_number(p) for p in parts) else None


def varying_component(values):
    """The index of the one component that varies among lists of numbers of one length, else None."""
    lists = [number_list(v) for v in values]
    if len(set(values)) < 2 or any(l is None for l in lists) or len({len(l) for l in lists}) != 1:
        return None
    varying = [k for k in range(len(lists[0])) if len({float(l[k]) for l in lists}) > 1]
    return varying[0] if len(varying) == 1 else None


def unit_of(metric):
    # RFC Stuttgart's Table I (docs/results/stuttgart.md): abs_error.x, z, h, d in m, phi in deg.
    if re.search(r"\.abs_error\.phi$", metric):
        return " (deg)"
    if re.search(r"\.abs_error\.[xzhd]$", metric):
        return " (m)"
    for suffix, unit in (("_m", "m"), ("_deg", "deg"), ("_s", "s"), ("_ms", "ms"), ("_mps", "m/s"),
                         ("_pct", "%"), ("_us_per_step", "µs")):
        parts = metric.split(".")
        if any(p.endswith(suffix) for p in parts):
            return " (%s)" % unit
    last = metric.split(".")[-1]
    if re.search(r"(count|done|reached|bounces|steps|frames_rendered|resets|detected|missed|expected|hidden)$", last):
        return " (count)"
    if re.search(r"(rate|share)$", last):
        return " (fraction)"
    return ""


AXIS_UNITS = (  # the last key of a swept key path -> its unit (docs/scenarios.md, docs/cameras.md)
    (r".*variance_per_metre", "m²/m"), (r".*variance_per_radian", "rad²/rad"), (r"speed", "m/s"),
    (r".*_deg", "deg"), (r".*_s", "s"), (r".*_hz", "Hz"), (r".*_m", "m"), (r"noise_sigma", "grey levels"),
    (r"blur_sigma", "px"), (r"share", "fraction"), (r"duration", "s"), (r"half_angle_deg", "deg"),
)


def axis_unit(axis):
    parts = axis.split(".")
    last = parts[-1]
    if re.fullmatch(r"\d+", last) and len(parts) >= 2 and parts[-2] == "position":
        return " (m)"  # an element of a position [x, y, z]
    for pattern, unit in AXIS_UNITS:
        if re.fullmatch(pattern, last):
            return " (%s)" % unit
    return ""


def plot_file_name(metric, axis):
    return "%s__vs__%s.png" % (metric, axis)


def worst_jobs(sweep_dir, metric, lower_is_worse):
    path = os.path.join(sweep_dir, "sweep.csv")
    header, rows = read_csv(path, ("job", "cell", "status"))
    if metric not in header:
        return path, []
    valued = []
    for n, r in enumerate(rows, start=2):
        if r["status"] == "ok" and r[metric] not in ("",):
            valued.append((number(r[metric], path, n, metric), r))
    valued.sort(key=lambda vr: (vr[0] if lower_is_worse else -vr[0], vr[1]["job"]))
    return path, valued[:WORST_JOBS]


def sweep_page(sweep_dir, out, data_root, plt):
    sweep_dir = os.path.abspath(sweep_dir)
    summary_path, axes, rows = read_summary(sweep_dir)
    metrics = plot_metrics(sweep_dir)
    body = ["<h2>Sweep</h2>", table(["", ""], [["folder", "<code>%s</code>" % esc(sweep_dir)],
                                                ["axes", esc(", ".join(axes)) or "none (seeds only)"],
                                                ["plotted metrics", esc(", ".join(metrics)) or "none"]])]
    sweep_yaml = os.path.join(sweep_dir, "sweep.yaml")
    if os.path.isfile(sweep_yaml):
        with open(sweep_yaml, encoding="utf-8", errors="replace") as f:
            body.append("<details open><summary>sweep.yaml</summary><pre>%s</pre></details>" % esc(f.read()))
    body.append("<h2>Plots</h2>")
    if not axes:
        body.append("<p class=\"note\">The sweep has no axes: nothing to plot against (the seeds are pooled "
                    "in the table below).</p>")
    for m in metrics:
        for axis in axes:
            path = os.path.join(sweep_dir, "plots", plot_file_name(m, axis))
            if not os.path.isfile(path):
                raise BadInput(path, "missing, but plots/metrics.txt lists %s: run `omnisim merge %s` again"
                               % (m, sweep_dir))
            with open(path, "rb") as f:
                body.append(img(data_uri(f.read()), "%s against %s" % (m, axis), "<code>plots/%s</code>"
                                % esc(os.path.basename(path))))
    body.append("<h2>Summary (<code>summary.csv</code>)</h2>")
    shown = [r for r in rows if r["metric"] in metrics] if metrics else rows
    header = ["cell"] + axes + ["metric", "count", "mean", "std", "ci95_low", "ci95_high", "min", "max"]
    body.append(table(header, [[esc(r[h]) for h in header] for r in shown],
                      numeric=tuple(range(len(axes) + 2, len(header)))))
    if metrics:
        body.append("<p class=\"note\">Only the plotted metrics; every metric is in %s.</p>" % esc(summary_path))

    body.append("<h2>Worst jobs</h2>")
    pages_dir_name = os.path.splitext(os.path.basename(out))[0] + "_jobs"
    job_pages = {}
    if not metrics:
        body.append("<p class=\"note\">No metric is chosen (<code>plots:</code>), so no job is worst.</p>")
    for m in metrics:
        lower = lower_is_worse(sweep_dir, m)
        path, worst = worst_jobs(sweep_dir, m, lower)
        body.append("<h3>%s (%s is worse)</h3>" % (esc(m), "lower" if lower else "higher"))
        trs = []
        for value, r in worst:
            job = r["job"]
            job_pages[job] = os.path.join(sweep_dir, "jobs", job, "out")
            trs.append(['<a href="%s/%s.html">%s</a>' % (esc(pages_dir_name), esc(job), esc(job)), esc(r["cell"])] +
                       [esc(r.get(a, "")) for a in axes] + [esc(r.get("seed", "")), esc(fmt(value))])
        body.append(table(["job", "cell"] + axes + ["seed", m], trs, numeric=(len(axes) + 3,)) if trs
                    else "<p class=\"note\">no job has this metric</p>")
    pages = {}
    for job, run_dir in sorted(job_pages.items()):
        check = check_run_dir(run_dir)
        if check != "run":
            raise BadInput(run_dir, "not a run folder")
        pages[job + ".html"] = run_page(run_dir, data_root, plt, back_link="../" + os.path.basename(out))
    return page("omnisim sweep: %s" % os.path.basename(sweep_dir), "\n".join(body)), pages_dir_name, pages


def plot_metrics(sweep_dir):
    """The metrics `omnisim merge` plotted: DIR/plots/metrics.txt, one a line."""
    path = os.path.join(sweep_dir, "plots", "metrics.txt")
    if not os.path.isfile(path):
        raise BadInput(path, "missing: run `omnisim merge %s` first (it writes the plots)" % sweep_dir)
    with open(path, encoding="utf-8") as f:
        return [line.strip() for line in f if line.strip()]


def lower_is_worse(sweep_dir, metric):
    """From the job scenario's expect: a {min: X} threshold means lower is worse; else higher is."""
    scenario = read_yaml(os.path.join(sweep_dir, "jobs", "00000", "scenario.yaml"))
    expect = scenario.get("expect") if isinstance(scenario, dict) else None
    bounds = expect.get(metric) if isinstance(expect, dict) else None
    return isinstance(bounds, dict) and "min" in bounds and "max" not in bounds


def replace_folder(final, files):
    """Writes `files` (name -> bytes) into a hidden sibling folder that then replaces `final`."""
    folder = os.path.dirname(os.path.abspath(final))
    name = os.path.basename(final)
    try:
        tmp = tempfile.mkdtemp(prefix="." + name + ".tmp-", dir=folder)
    except OSError as e:
        raise OutputError("cannot write %s: %s" % (final, e.strerror))
    try:
        for file_name, data in sorted(files.items()):
            with open(os.path.join(tmp, file_name), "wb") as f:
                f.write(data)
        os.chmod(tmp, 0o755)
        if os.path.isdir(final) and not os.path.islink(final):
            shutil.rmtree(final)
        os.rename(tmp, final)
    except OSError as e:
        shutil.rmtree(tmp, ignore_errors=True)
        raise OutputError("cannot write %s: %s" % (final, e.strerror))


def write_report(out, text, pages_dir_name=None, pages=None):
    """report.html and, for a sweep, the folder of its job pages, both replaced whole."""
    if pages:
        try:
            replace_folder(os.path.join(os.path.dirname(os.path.abspath(out)), pages_dir_name),
                           {n: t.encode("utf-8") for n, t in pages.items()})
        except OutputError as e:
            raise OutputError("--out %s: %s" % (out, e))
    write_atomically(out, text)


# ---------------------------------------------------------------------------------------------
# The seed papers' figures (docs/results), from the CSV files their tools write

PAPER_COLOURS = {"paper": "#f08c1e", "global": "#28a03c", "mcl": "#1e5ad2"}


def optional_numbers(rows, column, path):
    out = []
    for n, r in enumerate(rows, start=2):
        out.append(None if r[column] == "" else number(r[column], path, n, column))
    return out


def gamallo_errors_figure(csv_path, title, plt):
    """Gamallo et al.'s Fig. 10(b), (c): position and heading error per image of the path, the
    three estimators, with the paper's maxima (2.42 m, 15 deg) as dashed lines; nothing clipped."""
    columns = ["%s_error_%s" % (k, u) for k in ("paper", "global", "mcl") for u in ("m", "deg")]
    _, rows = read_csv(csv_path, ["stamp"] + columns)
    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(10, 6.5), sharex=True)
    images = list(range(len(rows)))
    for ax, unit, paper_max in ((ax1, "m", 2.42), (ax2, "deg", 15.0)):
        for key, label, style in (("paper", "gamallo.paper: the paper's search as published", dict(lw=1.5, ms=4)),
                                  ("global", "gamallo.global", dict(lw=3, ms=6)),
                                  ("mcl", "gamallo.mcl (on top of gamallo.global)", dict(lw=1.2, ms=3))):
            ys = optional_numbers(rows, "%s_error_%s" % (key, unit), csv_path)
            xs = [i for i, y in zip(images, ys) if y is not None]
            ax.plot(xs, [y for y in ys if y is not None], "o-", color=PAPER_COLOURS[key], label=label, **style)
        ax.axhline(paper_max, color="0.3", ls="--", lw=1,
                   label="the paper's maximum (%g %s, Domus museum)" % (paper_max, unit))
        ax.set_ylim(bottom=0)
        ax.margins(y=0.08)
    ax1.set_ylabel("position error (m)")
    ax2.set_ylabel("heading error (deg)")
    ax2.set_xlabel("image (1 per second along the path)")
    ax1.set_title(title)
    ax1.legend(fontsize=8, loc="upper left")
    return png_bytes(fig, plt)


def gamallo_sweep_figure(csv_path, title, plt):
    """The cumulative distribution of the position error over a sweep's poses, log scale, the
    1 m failure line marked; an estimate missing counts as a failure beyond the axis."""
    _, rows = read_csv(csv_path, ["stamp", "truth_x", "paper_error_m", "global_error_m"])
    fig, ax = plt.subplots(figsize=(9, 4.8))
    for key, label in (("paper", "gamallo.paper: the paper's search"), ("global", "gamallo.global")):
        errors = sorted(float("inf") if e is None else e for e, r in
                        zip(optional_numbers(rows, "%s_error_m" % key, csv_path), rows) if r["truth_x"] != "")
        n = len(errors)
        finite = [e for e in errors if math.isfinite(e)]
        ax.step(finite, [100.0 * (i + 1) / n for i in range(len(finite))], where="post",
                color=PAPER_COLOURS[key], lw=2, label="%s (%d poses)" % (label, n))
    ax.axvline(1.0, color="#c81e1e", lw=1, ls="--", label="1 m: a failure beyond it")
    ax.set_xscale("log")
    ax.xaxis.set_major_formatter(plt.FuncFormatter(lambda v, _: "%g" % v))
    ax.set_xlabel("position error (m, log scale)")
    ax.set_ylabel("poses with at most this error (%)")
    ax.set_ylim(0, 101)
    ax.set_title(title)
    ax.legend(fontsize=8, loc="lower right")
    return png_bytes(fig, plt)


def gamallo_path_figure(csv_path, map_path, title, plt):
    """Gamallo et al.'s Fig. 10(a): the hall's free space and obstacles (grown by the robot's
    clearance), the ceiling lights, the true path and each image's estimates, axes in metres at
    equal scale (omnisim-gamallo-figures' images CSV and map JSON)."""
    from matplotlib.patches import Circle, Polygon, Rectangle
    world = read_json(map_path)
    try:
        lo, hi = world["free_space"]["min"], world["free_space"]["max"]
        discs = [(d["centre"], float(d["radius"])) for d in world["discs"]]
        boxes = [(b["centre"], b["half_size"], float(b["yaw"])) for b in world["boxes"]]
        beacons = [(str(b["name"]), float(b["x"]), float(b["y"])) for b in world["beacons"]]
    except (KeyError, TypeError, ValueError) as e:
        raise BadInput(map_path, "not a map of omnisim-gamallo-figures (%s)" % e)
    _, rows = read_csv(csv_path, ["stamp", "truth_x", "truth_y"] +
                       ["%s_%s" % (k, q) for k in ("paper", "global", "mcl") for q in ("x", "y", "yaw")])
    fig, ax = plt.subplots(figsize=(11, 11 * (hi[1] - lo[1] + 1) / (hi[0] - lo[0] + 1) + 1.2))
    ax.add_patch(Rectangle(lo, hi[0] - lo[0], hi[1] - lo[1], facecolor="#ececec", edgecolor="0.6", lw=1,
                           label="free space (0.35 m from walls and obstacles)", zorder=0))
    for k, (c, r) in enumerate(discs):
        ax.add_patch(Circle(c, r, facecolor="#aaaaaa", edgecolor="none", zorder=1,
                            label="obstacles, grown by the clearance" if k == 0 else None))
    for k, (c, h, yaw) in enumerate(boxes):
        cs, sn = math.cos(yaw), math.sin(yaw)
        corners = [(c[0] + cs * dx - sn * dy, c[1] + sn * dx + cs * dy)
                   for dx, dy in ((-h[0], -h[1]), (h[0], -h[1]), (h[0], h[1]), (-h[0], h[1]))]
        ax.add_patch(Polygon(corners, closed=True, facecolor="#aaaaaa", edgecolor="none", zorder=1,
                             label="obstacles, grown by the clearance" if k == 0 and not discs else None))
    for group, colour, label in (("B", "#b43ca0", "ceiling lights, type B"),
                                 (None, "#c86e00", "ceiling lights, types E and A")):
        sel = [b for b in beacons if (b[0].startswith("B") if group else not b[0].startswith("B"))]
        ax.plot([b[1] for b in sel], [b[2] for b in sel], "o", mfc="none", mec=colour, mew=1.5, ms=8,
                label=label, zorder=3)
        for name, x, y in sel:
            ax.annotate(name, (x, y), xytext=(5, 4), textcoords="offset points", fontsize=7, color=colour)
    truth = [(number(r["truth_x"], csv_path, n, "truth_x"), number(r["truth_y"], csv_path, n, "truth_y"))
             for n, r in enumerate(rows, start=2) if r["truth_x"] != ""]
    ax.plot([p[0] for p in truth], [p[1] for p in truth], "-", color="0.15", lw=2, label="truth", zorder=4)
    for key, label, style in (("paper", "gamallo.paper: the paper's search as published", dict(ls="none", marker="o", ms=5)),
                              ("mcl", "gamallo.mcl", dict(ls="-", lw=1.2, marker=".", ms=4)),
                              ("global", "gamallo.global", dict(ls="none", marker="o", ms=4))):
        xs = optional_numbers(rows, key + "_x", csv_path)
        ys = optional_numbers(rows, key + "_y", csv_path)
        yaws = optional_numbers(rows, key + "_yaw", csv_path)
        pts = [(x, y, a) for x, y, a in zip(xs, ys, yaws) if x is not None and y is not None and a is not None]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], color=PAPER_COLOURS[key], label=label, zorder=5, **style)
        if key != "mcl":  # the heading, a 0.35 m tick
            for x, y, a in pts:
                ax.plot([x, x + 0.35 * math.cos(a)], [y, y + 0.35 * math.sin(a)], "-", color=PAPER_COLOURS[key],
                        lw=1, zorder=5)
    ax.set_xlim(lo[0] - 0.5, hi[0] + 0.5)
    ax.set_ylim(lo[1] - 0.5, hi[1] + 0.5)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title)
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.08), ncol=3)
    return png_bytes(fig, plt)


def gamallo_frame_figure(json_path, plt):
    """Gamallo et al.'s Fig. 7, 8: one IR image as rendered, its detected lights, Map(P) at the
    search's estimate with the lights' names, and the horizon rule's region (beyond 70 degrees
    from the zenith) shaded; axes in pixels (omnisim-gamallo-figures' frame JSON and PNG)."""
    import matplotlib.image as mpimg
    from matplotlib.patches import Circle, PathPatch
    from matplotlib.path import Path
    frame = read_json(json_path)
    try:
        image_path = os.path.join(os.path.dirname(json_path), str(frame["image"]))
        (cu, cv), radius = frame["horizon"]["centre"], float(frame["horizon"]["radius"])
        detected = [(float(u), float(v)) for u, v in frame["detected"]]
        predicted = [(str(p["name"]), float(p["u"]), float(p["v"])) for p in frame["map_at_estimate"]]
        index, stamp = int(frame["index"]), float(frame["stamp"])
    except (KeyError, TypeError, ValueError) as e:
        raise BadInput(json_path, "not a frame of omnisim-gamallo-figures (%s)" % e)
    try:
        pixels = mpimg.imread(image_path)
    except (OSError, ValueError) as e:
        raise BadInput(image_path, "cannot read the frame: %s" % e)
    h, w = pixels.shape[0], pixels.shape[1]
    fig, ax = plt.subplots(figsize=(8.5, 8.5 * h / w + 1.4))
    ax.imshow(pixels, cmap="gray" if pixels.ndim == 2 else None, origin="upper", extent=(-0.5, w - 0.5, h - 0.5, -0.5))
    ring = Circle((cu, cv), radius, facecolor="none", edgecolor="#a07878", lw=1.2,
                  label="70 degrees from the zenith: beyond it the horizon rule drops a light")
    ax.add_patch(ring)
    # The shade: the image's rectangle with the ring's disc cut out (a path with a hole).
    corners = [(-0.5, -0.5), (w - 0.5, -0.5), (w - 0.5, h - 0.5), (-0.5, h - 0.5), (-0.5, -0.5)]
    hole = [(cu + radius * math.cos(-2 * math.pi * k / 360), cv + radius * math.sin(-2 * math.pi * k / 360))
            for k in range(361)]
    verts = corners + hole
    codes = [Path.MOVETO] + [Path.LINETO] * 3 + [Path.CLOSEPOLY]
    codes += [Path.MOVETO] + [Path.LINETO] * (len(hole) - 2) + [Path.CLOSEPOLY]
    ax.add_patch(PathPatch(Path(verts, codes), facecolor="#503c3c", alpha=0.4, edgecolor="none"))
    ax.plot([p[1] for p in predicted], [p[2] for p in predicted], "o", mfc="none", mec="#ff3c3c", mew=1.2, ms=12,
            label="Map(P): the lights where the search's estimate puts them")
    for name, u, v in predicted:
        ax.annotate(name, (u, v), xytext=(7, -11), textcoords="offset points", fontsize=7, color="#ff5050")
    ax.plot([d[0] for d in detected], [d[1] for d in detected], "+", color="#50ff50", mew=1.2, ms=10,
            label="lights detected (%d)" % len(detected))
    ax.set_xlim(-0.5, w - 0.5)
    ax.set_ylim(h - 0.5, -0.5)
    ax.set_aspect("equal")
    ax.grid(False)
    ax.set_xlabel("u (px)")
    ax.set_ylabel("v (px)")
    ax.set_title("image %d, t = %.1f s" % (index, stamp))
    ax.legend(fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.09), ncol=1)
    return png_bytes(fig, plt)


SUN_CLASS_COLOURS = {"goal_yellow": "#e6b400", "goal_blue": "#1464ff", "ball": "#ff6400", "robot": "#e600e6",
                     "other": "#ffffff"}


def sun2004_frame_figures(json_path, scale, plt):
    """Sun et al.'s perception on one frame (omnisim sun2004-view's NAME_detections.json): the
    omni image with each blob's outline (its panorama box as an annular sector) and the ring the
    panorama samples, and the panorama with the boxes; axes in pixels, a legend of the classes."""
    import matplotlib.image as mpimg
    from matplotlib.lines import Line2D
    from matplotlib.patches import Circle, Polygon, Rectangle
    d = read_json(json_path)
    folder = os.path.dirname(json_path)
    try:
        frame_path, pano_path = os.path.join(folder, str(d["frame"])), os.path.join(folder, str(d["panorama"]))
        (cu, cv), inner, outer = d["ring"]["centre"], float(d["ring"]["inner_px"]), float(d["ring"]["outer_px"])
        blobs = [(str(b["class"]), str(b["label"]), [float(x) for x in b["box"]],
                  [(float(u), float(v)) for u, v in b["omni_outline"]]) for b in d["blobs"]]
    except (KeyError, TypeError, ValueError) as e:
        raise BadInput(json_path, "not the detections of omnisim sun2004-view (%s)" % e)
    images = []
    for path in (frame_path, pano_path):
        try:
            images.append(mpimg.imread(path))
        except (OSError, ValueError) as e:
            raise BadInput(path, "cannot read the image: %s" % e)
    names = {"goal_yellow": "yellow (goal, post bands)", "goal_blue": "blue (goal, post bands)", "ball": "ball",
             "robot": "robots", "other": "other"}

    present = []  # the colour classes found, in the order found
    for cls, _, _, _ in blobs:
        if cls not in present:
            present.append(cls)
    out = []

    def finish(fig, ax, w, h, extra, below, xlabel, ylabel, title):
        """The legend of the classes (and `extra`) `below` the axes, pixel axes, the figure's PNG."""
        handles = [Line2D([], [], color=SUN_CLASS_COLOURS[c], lw=2, label=names[c]) for c in present] + extra
        if not present:
            handles.insert(0, Line2D([], [], color="none", label="no blob found"))
        ax.legend(handles=handles, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -below), ncol=len(handles))
        ax.set_xlim(0, w)
        ax.set_ylim(h, 0)
        ax.grid(False)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        out.append(png_bytes(fig, plt))

    # The omni image.
    img = images[0]
    h, w = img.shape[0], img.shape[1]
    fig, ax = plt.subplots(figsize=(w * scale / 100.0 + 1.2, h * scale / 100.0 + 2.0))
    ax.imshow(img, origin="upper", extent=(0, w, h, 0), interpolation="nearest")
    for r in (inner, outer):
        ax.add_patch(Circle((cu, cv), r, facecolor="none", edgecolor="0.8", lw=1))
    for cls, label, _, outline in blobs:
        ax.add_patch(Polygon(outline, closed=True, facecolor="none", edgecolor=SUN_CLASS_COLOURS[cls],
                             lw=1.5 if label else 1.0))
    ring = Line2D([], [], color="0.8", lw=1, label="the ring the panorama samples")
    finish(fig, ax, w, h, [ring], 0.09, "u (px)", "v (px)",
           "omni image: what the perception found (outlines of the panorama's boxes)")
    # The panorama.
    img = images[1]
    h, w = img.shape[0], img.shape[1]
    fig, ax = plt.subplots(figsize=(w * scale / 100.0 + 1.2, h * scale / 100.0 + 2.2))
    ax.imshow(img, origin="upper", extent=(0, w, h, 0), interpolation="nearest")
    for cls, label, (left, top, right, bottom), _ in blobs:
        for shift in (0.0, -float(w)):  # a blob joined across the seam runs past the right edge
            l, r = left + shift, right + shift
            if r <= 0.0 or l >= w:
                continue
            ax.add_patch(Rectangle((l, top), r - l, bottom - top, facecolor="none",
                                   edgecolor=SUN_CLASS_COLOURS[cls], lw=1.5))
            if label:
                ax.annotate(label, (max(0.0, l), top), xytext=(2, 3), textcoords="offset points", fontsize=7,
                            color=SUN_CLASS_COLOURS[cls], va="bottom")
    finish(fig, ax, w, h, [], 0.22, "panorama column (px; the seam at both edges)", "row (px)",
           "panorama: the blobs' boxes (a seam-joined blob drawn in both halves)")
    return out


def sun2004_k_figure(csv_path, plt):
    """Sun et al.'s K = blob area / bounding box per frame, in the panorama (lines) and in the
    original image (dots), for the two goals and the ball (omnisim sun2004-view's k.csv)."""
    names = (("goal_yellow", "yellow goal", "#dcaa00"), ("goal_blue", "blue goal", "#005ac8"),
             ("ball", "ball", "#ff5a00"))
    columns = ["%s_%s" % (k, s) for k, _, _ in names for s in ("panorama", "original")]
    _, rows = read_csv(csv_path, ["frame"] + columns)
    fig, ax = plt.subplots(figsize=(9, 4.5))
    frames = list(range(len(rows)))
    for key, label, colour in names:
        for source, style in (("panorama", dict(ls="-", lw=2)), ("original", dict(ls="none", marker=".", ms=5))):
            ys = optional_numbers(rows, "%s_%s" % (key, source), csv_path)
            ax.plot([i for i, y in zip(frames, ys) if y is not None], [y for y in ys if y is not None],
                    color=colour, label="%s, %s" % (label, "panorama" if source == "panorama" else "original image"),
                    **style)
    ax.set_ylim(0, 1.05)
    ax.set_xlim(0, max(1, len(rows) - 1))
    ax.set_xlabel("frame (in the order given)")
    ax.set_ylabel("K = blob area / bounding box (1)")
    ax.set_title("K per frame: line the panorama, dots the original image")
    ax.legend(fontsize=8, ncol=3, loc="lower center")
    return png_bytes(fig, plt)


# ---------------------------------------------------------------------------------------------


def main(argv):
    parser = argparse.ArgumentParser(prog="omnisim_report.py")
    sub = parser.add_subparsers(dest="command", required=True)
    for name in ("run", "sweep", "auto"):
        p = sub.add_parser(name)
        p.add_argument("dir")
        p.add_argument("--out", required=True)
        p.add_argument("--data-root", default=None)
    p = sub.add_parser("plots")
    p.add_argument("dir")
    p.add_argument("--metric", action="append", default=[])
    p = sub.add_parser("trajectory")
    p.add_argument("dir")
    p.add_argument("--out", required=True)
    for name in ("sun2004-k", "gamallo-errors", "gamallo-sweep"):
        p = sub.add_parser(name)
        p.add_argument("csv")
        p.add_argument("--out", required=True)
        p.add_argument("--title", default="")
    p = sub.add_parser("gamallo-path")
    p.add_argument("csv")
    p.add_argument("--map", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--title", default="")
    p = sub.add_parser("gamallo-frame")
    p.add_argument("json")
    p.add_argument("--out", required=True)
    p = sub.add_parser("sun2004-frame")
    p.add_argument("json", nargs="+")
    p.add_argument("--scale", type=int, default=3)
    args = parser.parse_args(argv)
    plt = load_matplotlib()
    try:
        figures = {"sun2004-k": lambda: sun2004_k_figure(args.csv, plt),
                   "gamallo-errors": lambda: gamallo_errors_figure(args.csv, args.title, plt),
                   "gamallo-sweep": lambda: gamallo_sweep_figure(args.csv, args.title, plt),
                   "gamallo-path": lambda: gamallo_path_figure(args.csv, args.map, args.title, plt),
                   "gamallo-frame": lambda: gamallo_frame_figure(args.json, plt)}
        if args.command == "trajectory":
            check_run_dir(args.dir)
            png = trajectory_figure(args.dir, plt)
            if png is None:
                raise BadInput(os.path.join(args.dir, "world.json"), "missing: run it with an omnisim that writes it")
            write_bytes_atomically(args.out, png)
            print("wrote %s" % args.out)
            return 0
        if args.command == "sun2004-frame":
            # NAME_detections.json -> NAME_omni.png, NAME_panorama.png beside it; every JSON is
            # read and drawn before the first figure is written.
            figures = []
            for path in args.json:
                if not path.endswith("_detections.json"):
                    raise BadInput(path, "must be a NAME_detections.json of omnisim sun2004-view")
                figures.append((path[:-len("_detections.json")], sun2004_frame_figures(path, args.scale, plt)))
            for stem, (omni, pano) in figures:
                write_bytes_atomically(stem + "_omni.png", omni)
                write_bytes_atomically(stem + "_panorama.png", pano)
                print("wrote %s_omni.png and %s_panorama.png" % (stem, stem))
            return 0
        if args.command in figures:
            write_bytes_atomically(args.out, figures[args.command]())
            print("wrote %s" % args.out)
            return 0
        if args.command == "plots":
            plots = sweep_plots(args.dir, args.metric, plt)
            files = {plot_file_name(m, axis): png for m in args.metric for axis, png in plots.get(m, {}).items()}
            files["metrics.txt"] = "".join(m + "\n" for m in args.metric).encode("utf-8")
            replace_folder(os.path.join(args.dir, "plots"), files)
            print("wrote %d plots into %s" % (len(files) - 1, os.path.join(args.dir, "plots")))
            return 0
        kind = check_run_dir(args.dir) if args.command == "auto" else args.command
        if kind == "run":
            write_report(args.out, run_page(args.dir, args.data_root, plt))
        else:
            text, pages_dir_name, pages = sweep_page(args.dir, args.out, args.data_root, plt)
            write_report(args.out, text, pages_dir_name, pages)
        print("wrote %s" % args.out)
        return 0
    except BadInput as e:
        sys.stderr.write("omnisim report: %s\n" % e)
        return EXIT_BAD_INPUT
    except OutputError as e:
        sys.stderr.write("omnisim report: %s\n" % e)
        return EXIT_OUTPUT


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
