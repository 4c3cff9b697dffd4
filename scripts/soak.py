#!/usr/bin/env python3
"""Soak of issue 19: seeded random scenarios, run through `omnisim run`, checked.

    scripts/soak.py generate --seed S --count N --out DIR
    scripts/soak.py run --seed S --count N --out DIR [--jobs 1] [--rerun 20] [--omnisim PATH]

`generate` writes N scenario files DIR/NNNN.yaml (and the derived camera files they use under
DIR/cameras/, and DIR/manifest.json: each scenario's family and features). Scenario k is drawn
from a random.Random seeded only from (S, k): the same seed and index give the same bytes, and
the first N files of a larger count are the same files. The scenarios cover the four shipped
worlds (robocup_msl_2004, museum_domus, vertical_stereo_field, empty), 1 to 10 robots, every
camera model (hyperbolic, conical, fisheye, perspective; the shipped camera files, and derived
copies at 1/2, 1/4 and 1/8 of their size plus a few odd but valid lenses), several cameras per
robot, the seed papers' stages in the combinations their scenarios use (sun2004, stuttgart,
gamallo, vstereo; scripted, waypoint, ball_intercept, stuttgart_keeper, vstereo_avoid), flat
and chip kicks from robots, occluders, points and where the ball lies, occluders of every motion,
props, lights switched off, robot and ball placements (poses, grids, random, held), shots at a
goal, mount events, grid, approach and object metrics, frames, sensor noise, blur, exposure and
vignetting, and values at the edges of every documented range (docs/scenarios.md, "Errors"). A
file omnisim refuses (exit 2) is a bug of this generator.

`run` generates into DIR, runs each scenario with `omnisim run DIR/NNNN.yaml --out
DIR/runs/NNNN --no-progress` (stdout and stderr kept in DIR/logs/), and checks:

  - the exit code is 0 or 1 (1: an `expect:` threshold missed, which is fine); 2 is a generator
    bug; 3, 4, 5, a signal or a timeout is a failure (a crash);
  - no output file (CSV, JSON, YAML) holds a nan or inf token (case-insensitive, as a whole
    token), and metrics.json has no `null` (omnisim writes a non-finite metric as null);
  - metrics.json's run.physics_resets (sim::SimWarnings::non_finite_resets) is 0, and a stage's
    own NaN counter (vstereo.nan_count) is 0;
  - a sample of --rerun scenarios (chosen from the seed) is run again into DIR/reruns/NNNN and
    every output file compared byte for byte; metrics.json is compared without its timing.*
    lines (wall-clock, docs/scenarios.md "Determinism"). Differences only in metrics whose names
    say they are wall-clock (a `*_ms` part: gamallo.global.time_ms.mean, ...) are reported as
    wall-clock metrics outside timing.*, not as non-determinism.

It prints a summary table and writes DIR/summary.json; the exit status is 0 only when every
check passes. Python 3 standard library only.
"""

import argparse
import concurrent.futures
import hashlib
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import time

REPO_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# ------------------------------------------------------------------------------------------------
# Random draws. Only Random.random() is used, so that the draws do not depend on how a Python
# version implements randrange, choice or shuffle.


class Draw:
    def __init__(self, seed_text):
        digest = hashlib.sha256(seed_text.encode("utf-8")).digest()
        self.r = random.Random(int.from_bytes(digest[:8], "big"))

    def random(self):
        return self.r.random()

    def u(self, lo, hi):
        return lo + (hi - lo) * self.r.random()

    def i(self, lo, hi):
        """An integer in [lo, hi]."""
        return min(hi, lo + int(self.r.random() * (hi - lo + 1)))

    def p(self, prob):
        return self.r.random() < prob

    def choice(self, seq):
        seq = list(seq)
        return seq[min(len(seq) - 1, int(self.r.random() * len(seq)))]

    def weighted(self, pairs):
        total = float(sum(w for _, w in pairs))
        x = self.r.random() * total
        for value, w in pairs:
            x -= w
            if x < 0:
                return value
        return pairs[-1][0]

    def shuffled(self, seq):
        out = list(seq)
        for k in range(len(out) - 1, 0, -1):
            j = self.i(0, k)
            out[k], out[j] = out[j], out[k]
        return out

    def sample(self, seq, k):
        return self.shuffled(seq)[:k]


def q(x, digits=9):
    """x rounded to `digits` significant digits, as it will be written and read back."""
    x = float(x)
    if x == 0.0:
        return 0.0
    return float("%.*g" % (digits, x))


def qa(x):
    """A coordinate rounded to 0.1 mm."""
    return q(round(float(x), 4))


# ------------------------------------------------------------------------------------------------
# YAML output (flow style for small mappings, block style above). Only what the generator needs.

_PLAIN = re.compile(r"^[A-Za-z_][A-Za-z0-9_./-]*$")
_YAML_WORDS = {"y", "n", "yes", "no", "on", "off", "true", "false", "null", "nan", "inf"}


def y_scalar(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise ValueError("the generator made a non-finite number")
        s = repr(v)
        return s
    if isinstance(v, str):
        if _PLAIN.match(v) and v.lower() not in _YAML_WORDS:
            return v
        return json.dumps(v)
    raise TypeError("cannot write %r" % (v,))


def y_flow(v):
    if isinstance(v, dict):
        return "{" + ", ".join("%s: %s" % (k, y_flow(x)) for k, x in v.items()) + "}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(y_flow(x) for x in v) + "]"
    return y_scalar(v)


def _leafy(v):
    return len(y_flow(v)) <= 110


def y_block(d, indent=0):
    pad = " " * indent
    lines = []
    for k, v in d.items():
        if isinstance(v, dict) and v and not _leafy(v):
            lines.append("%s%s:" % (pad, k))
            lines += y_block(v, indent + 2)
        elif isinstance(v, list) and v and all(isinstance(x, dict) for x in v) and not _leafy(v):
            lines.append("%s%s:" % (pad, k))
            for item in v:
                if _leafy(item):
                    lines.append("%s  - %s" % (pad, y_flow(item)))
                else:
                    sub = y_block(item, indent + 4)
                    sub[0] = "%s  - %s" % (pad, sub[0].lstrip())
                    lines += sub
        elif isinstance(v, list) and v and not _leafy(v):
            lines.append("%s%s:" % (pad, k))
            for item in v:
                lines.append("%s  - %s" % (pad, y_flow(item)))
        else:
            lines.append("%s%s: %s" % (pad, k, y_flow(v)))
    return lines


# ------------------------------------------------------------------------------------------------
# Cameras: the shipped files (cameras/, as they are in the repository) and derived copies.

SHIPPED_CAMERAS = {
    "default_hyperbolic": {"model": "hyperbolic", "w": 640, "h": 480,
                           "pinhole": [630.0, 630.0, 319.5, 239.5],
                           "mirror": {"a": 0.028, "b": 0.023, "rim_radius": 0.030, "blind_radius": 0.0018}},
    "stuttgart_omni": {"model": "hyperbolic", "w": 640, "h": 480, "pinhole": [525.0, 525.0, 319.5, 239.5],
                       "mirror": {"a": 0.045, "b": 0.0397, "rim_radius": 0.037, "blind_radius": 0.0025}},
    "stuttgart_omni_centre_off": {"model": "hyperbolic", "w": 640, "h": 480,
                                  "pinhole": [525.0, 525.0, 322.5, 237.5],
                                  "mirror": {"a": 0.045, "b": 0.0397, "rim_radius": 0.037,
                                             "blind_radius": 0.0025}},
    "vertical_stereo_lower": {"model": "hyperbolic", "w": 256, "h": 240, "pinhole": [291.2, 364.0, 127.5, 119.5],
                              "mirror": {"a": 0.030, "b": 0.018, "rim_radius": 0.0295, "blind_radius": 0.0015}},
    "vertical_stereo_upper": {"model": "hyperbolic", "w": 256, "h": 240, "pinhole": [291.2, 364.0, 127.5, 119.5],
                              "mirror": {"a": 0.030, "b": 0.018, "rim_radius": 0.0295, "blind_radius": 0.0015}},
    "sun2004_conical": {"model": "conical", "w": 320, "h": 240, "pinhole": [86.0, 86.0, 167.0, 127.0],
                        "mirror": {"half_angle_deg": 67.5, "base_radius": 0.06, "pinhole_distance": 0.0212,
                                   "blind_radius": 0.002}},
    "gamallo_fisheye": {"model": "fisheye", "w": 640, "h": 480,
                        "lens": {"a": 230.2, "b": 3.0, "c": 136.4, "d": 2.0, "u0": 319.5, "v0": 239.5,
                                 "beta": 1.0, "max_theta_deg": 92.5}},
    "stuttgart_front": {"model": "perspective", "w": 640, "h": 480, "pinhole": [500.0, 500.0, 319.5, 239.5]},
}

# Odd but valid lenses, written as they are (not scaled).
ODD_CAMERAS = {
    # One pixel.
    "odd_perspective_1x1": {"model": "perspective", "w": 1, "h": 1, "pinhole": [1.0, 1.0, 0.0, 0.0]},
    # A 2 x 1 image, the principal point outside it.
    "odd_perspective_2x1": {"model": "perspective", "w": 2, "h": 1, "pinhole": [3.0, 3.0, -5.0, 7.0]},
    # About 172 degrees across.
    "odd_perspective_wide": {"model": "perspective", "w": 64, "h": 48, "pinhole": [2.2, 2.2, 31.5, 23.5]},
    # A telephoto: 0.02 degrees across.
    "odd_perspective_tele": {"model": "perspective", "w": 32, "h": 24, "pinhole": [1e5, 1e5, 15.5, 11.5]},
    # Almost the whole sphere (179 degrees from the axis); a = 0.
    "odd_fisheye_wide": {"model": "fisheye", "w": 64, "h": 64,
                         "lens": {"a": 0.0, "b": 3.0, "c": 30.0, "d": 2.0, "u0": 31.5, "v0": 31.5, "beta": 1.0,
                                  "max_theta_deg": 179.0}},
    # Squashed rows (beta 0.5), a narrow field.
    "odd_fisheye_beta": {"model": "fisheye", "w": 48, "h": 24,
                         "lens": {"a": 40.0, "b": 2.0, "c": 0.0, "d": 1.0, "u0": 23.5, "v0": 11.5, "beta": 0.5,
                                  "max_theta_deg": 30.0}},
    # A hyperbolic camera 24 x 18 pixels, without a blind radius.
    "odd_hyperbolic_tiny": {"model": "hyperbolic", "w": 24, "h": 18, "pinhole": [23.625, 23.625, 11.5, 8.5],
                            "mirror": {"a": 0.028, "b": 0.023, "rim_radius": 0.030}},
    # A conical camera 20 x 15 pixels.
    "odd_conical_tiny": {"model": "conical", "w": 20, "h": 15, "pinhole": [5.375, 5.375, 9.96875, 7.46875],
                         "mirror": {"half_angle_deg": 67.5, "base_radius": 0.06, "pinhole_distance": 0.0212}},
}

SCALES = {"h": 0.5, "q": 0.25, "e": 0.125}


def scaled_camera(base, s):
    c = json.loads(json.dumps(base))
    w = max(1, int(round(base["w"] * s)))
    h = max(1, int(round(base["h"] * s)))
    sx, sy = w / float(base["w"]), h / float(base["h"])
    c["w"], c["h"] = w, h
    if "pinhole" in base:
        fx, fy, cx, cy = base["pinhole"]
        c["pinhole"] = [q(fx * sx), q(fy * sy), q((cx + 0.5) * sx - 0.5), q((cy + 0.5) * sy - 0.5)]
    if "lens" in base:
        lens = dict(base["lens"])
        lens["a"] = q(lens["a"] * sx)
        lens["c"] = q(lens["c"] * sx)
        lens["u0"] = q((lens["u0"] + 0.5) * sx - 0.5)
        lens["v0"] = q((lens["v0"] + 0.5) * sy - 0.5)
        lens["beta"] = q(lens["beta"] * sy / sx)
        c["lens"] = lens
    return c


def camera_yaml(c):
    lines = ["# written by scripts/soak.py (a shipped camera, resized, or an odd but valid lens)",
             "model: %s" % c["model"], "image: {width: %d, height: %d}" % (c["w"], c["h"])]
    if "pinhole" in c:
        fx, fy, cx, cy = c["pinhole"]
        lines.append("pinhole: %s" % y_flow({"fx": float(fx), "fy": float(fy), "cx": float(cx), "cy": float(cy)}))
    if "mirror" in c:
        lines.append("mirror: %s" % y_flow({k: float(v) for k, v in c["mirror"].items()}))
    if "lens" in c:
        lines.append("lens: %s" % y_flow({k: float(v) for k, v in c["lens"].items()}))
    return "\n".join(lines) + "\n"


def camera_catalogue():
    """name -> (file as a scenario writes it, camera dict, text to write or None for a shipped file)."""
    cat = {}
    for name, base in SHIPPED_CAMERAS.items():
        cat[name] = ("cameras/%s.yaml" % name, base, None)
        for tag, s in SCALES.items():
            c = scaled_camera(base, s)
            derived = "soak_%s_%s" % (name, tag)
            cat[derived] = ("cameras/%s.yaml" % derived, c, camera_yaml(c))
        if base["model"] in ("hyperbolic", "conical", "fisheye"):
            # A decalibrated belief (`calibration:`) at every size: the centre 3 px right, 2 up.
            for tag, s in [("full", 1.0)] + list(SCALES.items()):
                c = scaled_camera(base, s)
                if "pinhole" in c:
                    c["pinhole"] = [c["pinhole"][0], c["pinhole"][1], q(c["pinhole"][2] + 3.0),
                                    q(c["pinhole"][3] - 2.0)]
                else:
                    c["lens"]["u0"] = q(c["lens"]["u0"] + 3.0 * c["w"] / base["w"])
                    c["lens"]["v0"] = q(c["lens"]["v0"] - 2.0 * c["w"] / base["w"])
                derived = "soak_%s_%s_off" % (name, tag)
                cat[derived] = ("cameras/%s.yaml" % derived, c, camera_yaml(c))
    for name, c in ODD_CAMERAS.items():
        cat["soak_" + name] = ("cameras/soak_%s.yaml" % name, c, camera_yaml(c))
    return cat


CAMERAS = camera_catalogue()


def cam_variant(base, tag):
    """The catalogue name of shipped camera `base` at size tag: full, h, q, e."""
    return base if tag == "full" else "soak_%s_%s" % (base, tag)


def cam_pixels(name):
    c = CAMERAS[name][1]
    return c["w"] * c["h"]


# ------------------------------------------------------------------------------------------------
# Worlds: what a generator needs to know to place things validly (docs/scenes.md, worlds/*.yaml).


class World:
    def __init__(self, name, ground, walls, circles, boxes, has_ball, lights, goals, colliding):
        self.name = name
        self.ground = ground        # (xmin, xmax, ymin, ymax): the ground colliders' union, or None
        self.walls = walls          # (xmin, xmax, ymin, ymax): the walls' inner faces, or None
        self.circles = circles      # [(x, y, r)]: obstacles as circles
        self.boxes = boxes          # [(xmin, xmax, ymin, ymax)]: obstacles as boxes
        self.has_ball = has_ball
        self.lights = lights        # the names of its lights
        self.goals = goals          # {name: (mouth x, y, yaw_deg)}
        self.colliding = colliding  # names of its colliding objects (physics.materials keys)

    def inside(self):
        """The rectangle a body may stand in (within the walls, on the ground)."""
        if self.walls:
            return self.walls
        if self.ground:
            return self.ground
        return (-10000.0, 10000.0, -10000.0, 10000.0)


MUSEUM_LIGHTS = ["light_" + x for x in
                 "E1 E2 E3 E4 E5 E6 A1 A2 A3 A4 A5 A6 B11 B12 B13 B21 B22 B31 B41 B42 B43 B51 B52 B53 B54 "
                 "B61 B62 B63 B64 B65".split()]

WORLDS = {
    "robocup_msl_2004": World(
        "robocup_msl_2004", (-10.2, 10.2, -8.2, 8.2), (-10.0, 10.0, -8.0, 8.0),
        [(6.5, 4.5, 0.1), (-6.5, 4.5, 0.1), (-6.5, -4.5, 0.1), (6.5, -4.5, 0.1)],
        [(5.9, 6.6, -1.2, 1.2), (-6.6, -5.9, -1.2, 1.2)], True, [],
        {"goal_yellow": (6.0, 0.0, 0.0), "goal_blue": (-6.0, 0.0, 180.0)},
        ["carpet", "floor", "wall", "goal_yellow", "goal_blue", "post_1", "post_2", "post_3", "post_4"]),
    "museum_domus": World(
        "museum_domus", (-9.0, 30.5, -13.5, 6.0), (-9.0, 30.5, -13.5, 6.0),
        [(13.8, -1.5, 0.25), (19.5, -1.5, 0.25), (26.0, -1.5, 0.25), (5.0, 4.0, 0.4)],
        [(-7.0, -6.0, 2.5, 4.5), (8.5, 11.5, -13.0, -12.0), (28.05, 29.55, -5.75, -4.25)], False,
        MUSEUM_LIGHTS, {}, ["floor", "wall", "column", "exhibit", "ceiling"]),
    "vertical_stereo_field": World(
        "vertical_stereo_field", (-5.2, 5.2, -3.7, 3.7), (-5.0, 5.0, -3.5, 3.5),
        [(-2.01, -1.0, 0.05), (-2.01, 1.0, 0.05), (2.01, 1.0, 0.05), (2.01, -1.0, 0.05)], [], False, [], {},
        ["floor", "wall", "carpet", "post_a", "post_b", "post_c", "post_d"]),
    "empty": World("empty", None, None, [], [], False, [], {}, []),
}

COLOURS = ["white", "black", "grey", "orange", "yellow", "blue", "cyan", "magenta", "red", "green"]


class Placer:
    """Places bodies (circles) on a world's free floor, clear of its obstacles and of each other."""

    def __init__(self, world, d):
        self.world = world
        self.d = d
        self.bodies = []  # (x, y, r)
        self.box_props = []

    def clear(self, x, y, r, margin=0.05):
        w = self.world
        for (cx, cy, cr) in w.circles + self.bodies:
            if math.hypot(x - cx, y - cy) < r + cr + margin:
                return False
        for (x0, x1, y0, y1) in w.boxes + self.box_props:
            dx = max(x0 - x, 0.0, x - x1)
            dy = max(y0 - y, 0.0, y - y1)
            if math.hypot(dx, dy) < r + margin:
                return False
        return True

    def point(self, r, area=None, margin=0.05, tries=400):
        """A free point for a body of circumscribed radius r (None if none found)."""
        x0, x1, y0, y1 = area or self.world.inside()
        lo_x, hi_x = x0 + r + margin, x1 - r - margin
        lo_y, hi_y = y0 + r + margin, y1 - r - margin
        if lo_x >= hi_x or lo_y >= hi_y:
            return None
        for _ in range(tries):
            x, y = qa(self.d.u(lo_x, hi_x)), qa(self.d.u(lo_y, hi_y))
            if self.clear(x, y, r, margin):
                return (x, y)
        return None

    def add(self, x, y, r):
        self.bodies.append((x, y, r))

    def edge_point(self, r_inscribed, r_circ):
        """A start at the edge of the floor: the inscribed circle 1 mm from a wall (or the ground's
        edge), so that a rotated square's corners may reach into the wall (valid: the rule is the
        inscribed circle's)."""
        x0, x1, y0, y1 = self.world.inside()
        for _ in range(100):
            side = self.d.i(0, 3)
            if side == 0:
                x, y = x0 + r_inscribed + 0.001, self.d.u(y0 + r_circ + 0.1, y1 - r_circ - 0.1)
            elif side == 1:
                x, y = x1 - r_inscribed - 0.001, self.d.u(y0 + r_circ + 0.1, y1 - r_circ - 0.1)
            elif side == 2:
                x, y = self.d.u(x0 + r_circ + 0.1, x1 - r_circ - 0.1), y0 + r_inscribed + 0.001
            else:
                x, y = self.d.u(x0 + r_circ + 0.1, x1 - r_circ - 0.1), y1 - r_inscribed - 0.001
            x, y = qa(x), qa(y)
            # Keep the inside/outside test exact after rounding to 0.1 mm: step inwards.
            if x < x0 + r_inscribed:
                x = qa(x + 0.0001)
            if x > x1 - r_inscribed:
                x = qa(x - 0.0001)
            if y < y0 + r_inscribed:
                y = qa(y + 0.0001)
            if y > y1 - r_inscribed:
                y = qa(y - 0.0001)
            # Only the world's other obstacles must stay clear (the wall is the edge itself).
            ok = True
            for (cx, cy, cr) in self.world.circles + self.bodies:
                if math.hypot(x - cx, y - cy) < r_circ + cr + 0.05:
                    ok = False
            for (bx0, bx1, by0, by1) in self.world.boxes + self.box_props:
                dx = max(bx0 - x, 0.0, x - bx1)
                dy = max(by0 - y, 0.0, y - by1)
                if math.hypot(dx, dy) < r_circ + 0.05:
                    ok = False
            if ok:
                return (x, y)
        return None


# ------------------------------------------------------------------------------------------------
# The scenario builder. Each family below fills `self.doc` (the scenario, in the file's key order)
# and `self.features` (what it covers, for the summary's coverage table), keeping every value
# inside the loader's rules (runner/src/scenario_file.cpp, docs/scenarios.md) and the run cheap
# (a cost estimate in seconds of one core, from the renderer's and physics' measured speeds).

FRAME_BUDGET_S = 2.0   # rendering + perception per scenario, estimated
EDGE_SHARE = 0.3       # scenarios that push values to the edges of their ranges


class Builder:
    def __init__(self, seed, index):
        self.seed = seed
        self.index = index
        self.d = Draw("omnisim-soak:%d:%d" % (seed, index))
        self.edge = self.d.p(EDGE_SHARE)
        self.features = set()
        self.doc = {}
        self.dt = 0.001
        self.duration = 1.0
        self.world = None
        self.placer = None
        self.robots = []      # the robot entries (dicts), in order
        self.occluders = []
        self.cam_cost = 0.0   # s, estimated
        self.names = set()
        self.ss = 2           # the render supersampling
        self.tpp = 1.0        # the render texels_per_pixel
        self.face_size = 0
        self.render = None
        self.ball_radius = None
        self.light_props = []

    # -- small helpers ---------------------------------------------------------------------------

    def feat(self, *names):
        for n in names:
            self.features.add(n)

    def pick(self, normal, edges, p_edge=None):
        """`normal()` most of the time; in an edge scenario, one of `edges` with probability p."""
        p_edge = (0.35 if self.edge else 0.03) if p_edge is None else p_edge
        if edges and self.d.p(p_edge):
            self.feat("edge_value")
            return self.d.choice(edges)
        return normal()

    def name(self, prefix):
        k = 1
        while "%s%d" % (prefix, k) in self.names:
            k += 1
        n = "%s%d" % (prefix, k)
        self.names.add(n)
        return n

    def set_world(self, name):
        self.world = WORLDS[name]
        self.placer = Placer(self.world, self.d)
        self.doc["world"] = name
        self.feat("world:" + name)

    def set_time(self, duration, dt=0.001, output_interval=None):
        self.duration = q(duration)
        self.dt = q(dt)
        if self.duration < self.dt:
            self.duration = self.dt
        self.doc["duration"] = self.duration
        physics = {}
        if self.dt != 0.001 or self.d.p(0.3):
            physics["time_step"] = self.dt
        if output_interval is not None:
            physics["output_interval"] = output_interval
        elif self.d.p(0.3):
            k = self.d.choice([1, 2, 5, 10, 20, 50, 100, 1000])
            oi = q(k * self.dt)
            if oi <= 10.0:
                physics["output_interval"] = oi
        if physics:
            self.doc["physics"] = physics
        if self.dt <= 2e-5:
            self.feat("edge:time_step_1e-5")
        if self.dt >= 0.01:
            self.feat("edge:time_step_0.01")
        if self.duration <= self.dt * 1.0000001:
            self.feat("edge:duration_one_step")
        # The renderer's quality before any camera, so that the cameras' cost knows it.
        self.render = self.render_options()

    def t_in_run(self, lo=0.0):
        """A time in [lo, duration)."""
        t = q(self.d.u(lo, self.duration))
        return t if t < self.duration else lo

    def t_edge(self):
        """Times at the edges of [0, duration): 0 and the last representable instant before the end."""
        last = q(self.duration * (1.0 - 1e-7))
        if last >= self.duration:
            last = 0.0
        return [0.0, last]

    def rate(self, normal_lo, normal_hi, cost_px=None):
        """A camera or control rate in (0, 1 / time_step]."""
        top = 1.0 / self.dt
        edges = [q(top), q(1e-3), q(0.3), q(1.0 / self.duration * 0.999)]
        r = self.pick(lambda: q(self.d.u(normal_lo, normal_hi)), [e for e in edges if 0 < e <= top])
        return min(r, q(top)) if min(r, q(top)) <= top else q(top * 0.999)

    def phase(self, rate):
        """phase_s in [0, 1 / rate)."""
        period = 1.0 / rate
        v = self.pick(lambda: 0.0 if self.d.p(0.6) else q(self.d.u(0.0, period * 0.99)),
                      [0.0, q(period * (1.0 - 1e-6))])
        return v if v < period else 0.0

    # -- bodies ----------------------------------------------------------------------------------

    def msl_body(self, preset=None):
        """An MSL robot's body keys, and its inscribed and circumscribed radii and height."""
        keys = {}
        fx = fy = 0.45
        height, mast, mr, mh = 0.50, 0.70, 0.04, 0.03
        if preset == "sun2004":
            height, mast, mr, mh = 0.45, 0.60, 0.06, 0.025
            keys.update({"height": height, "mast_height": mast, "mirror_radius": mr, "mirror_height": mh})
        elif preset == "stuttgart":
            height, mast, mr, mh = 0.60, 0.785, 0.037, 0.0165
            keys.update({"height": height, "mast_height": mast, "mirror_radius": mr, "mirror_height": mh})
        elif preset == "vstereo":
            fx = fy = 0.40
            height, mast, mr, mh = 0.30, 0.395, 0.0295, 0.028
            keys.update({"footprint": [fx, fy], "height": height, "mast_height": mast, "mirror_radius": mr,
                         "mirror_height": mh})
        elif self.d.p(0.4 if self.edge else 0.2):
            fx = self.pick(lambda: q(self.d.u(0.25, 0.5)), [0.5, 0.01, 0.001])
            fy = self.pick(lambda: q(self.d.u(0.25, 0.5)), [0.5, 0.01])
            height = self.pick(lambda: q(self.d.u(0.2, 0.8)), [0.8, 0.001])
            mh = self.pick(lambda: q(self.d.u(0.005, 0.05)), [0.25 if height < 0.7 else 0.01, 0.0001])
            mast_hi = 1.0 - mh
            mast = q(self.d.u(height + 0.01, max(height + 0.011, mast_hi))) if mast_hi > height + 0.011 else None
            if mast is None or not (mast > height and mast + mh <= 1.0):
                mast, mh = q(height + (1.0 - height) * 0.5), q((1.0 - height) * 0.25)
            mr = self.pick(lambda: q(self.d.u(0.01, 0.08)), [0.25, 0.0005])
            keys.update({"footprint": [fx, fy], "height": height, "mast_height": mast, "mirror_radius": mr,
                         "mirror_height": mh})
            self.feat("msl_body_params")
        inscribed = 0.5 * min(fx, fy)
        circ = 0.5 * math.hypot(fx, fy)
        return keys, inscribed, circ, height, mast + mh

    def guide_body(self, visitor=False):
        keys = {}
        radius, height, mast = 0.30, 0.30, 1.78
        if visitor:
            radius, height, mast = 0.25, 1.9, 1.95
            keys.update({"radius": radius, "height": height, "mast_height": mast})
        elif self.d.p(0.4 if self.edge else 0.15):
            radius = self.pick(lambda: q(self.d.u(0.15, 0.45)), [1.0, 0.01])
            height = self.pick(lambda: q(self.d.u(0.2, 1.5)), [2.0, 0.001])
            mast = self.pick(lambda: q(self.d.u(height + 0.05, 3.0)) if height < 2.9 else 3.0, [3.0])
            if not (mast > height and mast <= 3.0):
                mast = q(min(3.0, height + 0.5))
            keys.update({"radius": radius, "height": height, "mast_height": mast})
            self.feat("guide_body_params")
        return keys, radius, radius, height, mast

    def start_for(self, circ, inscribed, area=None, allow_edge=True):
        """A free start (x, y, yaw) or None."""
        if allow_edge and self.world.walls and self.d.p(0.25 if self.edge else 0.04):
            p = self.placer.edge_point(inscribed, circ)
            if p:
                self.feat("edge:start_at_the_floor_edge")
                self.placer.add(p[0], p[1], circ)
                return (p[0], p[1], q(self.d.u(-180, 180)))
        p = self.placer.point(circ, area=area)
        if p is None:
            return None
        self.placer.add(p[0], p[1], circ)
        yaw = self.pick(lambda: q(self.d.u(-180, 180)), [0.0, 180.0, -180.0, 720.0, 1e6])
        return (p[0], p[1], yaw)

    def odometry(self):
        o = {}
        if self.d.p(0.5 if self.edge else 0.2):
            for k in ("translation_variance_per_metre", "translation_variance_per_radian",
                      "rotation_variance_per_radian", "rotation_variance_per_metre"):
                if self.d.p(0.6):
                    o[k] = self.pick(lambda: q(self.d.u(0.0, 0.01)), [0.0, 1.0])
            if self.d.p(0.5):
                o["wheel_radius_scale"] = self.pick(lambda: q(self.d.u(0.95, 1.05)), [0.5, 2.0])
            if self.d.p(0.5):
                o["encoder_ticks_per_revolution"] = self.pick(lambda: self.d.choice([0, 512, 1024, 2048, 4096]),
                                                              [1, 0, 2147483647])
            self.feat("odometry_noise")
        return o

    def limits(self):
        l = {}
        if self.d.p(0.4 if self.edge else 0.15):
            l["max_speed"] = self.pick(lambda: q(self.d.u(0.3, 4.0)), [10.0, 1e-3])
            if self.d.p(0.6):
                l["max_acceleration"] = self.pick(lambda: q(self.d.u(0.5, 5.0)), [50.0, 1e-3])
            if self.d.p(0.5):
                l["max_omega"] = self.pick(lambda: q(self.d.u(0.5, 6.0)), [50.0, 1e-3])
            if self.d.p(0.5):
                l["max_angular_acceleration"] = self.pick(lambda: q(self.d.u(1.0, 30.0)), [500.0, 1e-3])
            self.feat("limits")
        return l

    def mount_swing(self):
        if self.d.p(0.4 if self.edge else 0.15):
            self.feat("mount_swing")
            return {"roll_deg": self.pick(lambda: q(self.d.u(0, 1.5)), [10.0, 0.0]),
                    "pitch_deg": self.pick(lambda: q(self.d.u(0, 1.5)), [10.0, 0.0]),
                    "correlation_length": self.pick(lambda: q(self.d.u(0.1, 2.0)), [100.0, 1e-4])}
        return None

    # -- cameras ---------------------------------------------------------------------------------

    def frames_of(self, rate, phase):
        if phase >= self.duration:
            return 0
        return int((self.duration - phase) * rate) + 1

    def frame_cost(self, cam_name, sensor=None, perception=0.0):
        px = cam_pixels(cam_name)
        blur = (sensor or {}).get("blur_sigma", 0.0) or 0.0
        # The mapping pass scales with the rays (supersampling squared), the cube faces' raster
        # with texels_per_pixel squared (or a fixed face_size); measured on llvmpipe: ~23 ms a
        # 640 x 480 frame at the defaults.
        raster = 3.5e-8 * px * self.tpp * self.tpp if not self.face_size else 6 * 2e-9 * self.face_size ** 2
        return 0.0015 + 3.5e-8 * px * self.ss * self.ss / 4.0 + raster + 2.5e-9 * px * blur * 6 + \
            perception * (1e-3 + 3e-8 * px)

    def camera_entry(self, name, cam_name, pose, rate, phase=None, sensor=None, perception=0.0,
                     calibration=None, pose_file=None):
        """A camera mount; the rate is lowered until its frames fit the budget."""
        file, cam, _ = CAMERAS[cam_name]
        self.feat("camera_model:" + cam["model"])
        if cam_name.startswith("soak_odd"):
            self.feat("odd_camera:" + cam_name[5:])
        per_frame = self.frame_cost(cam_name, sensor, perception)
        setup = 0.02 + 0.25 * cam_pixels(cam_name) / 307200.0
        if phase is None:
            phase = self.phase(rate)
        left = max(0.05, FRAME_BUDGET_S - self.cam_cost - setup)
        while self.frames_of(rate, phase) * per_frame > left and rate > 1e-3:
            rate = q(rate * 0.5)
            if phase >= 1.0 / rate:
                phase = 0.0
        if phase >= 1.0 / rate:
            phase = 0.0
        self.cam_cost += setup + self.frames_of(rate, phase) * per_frame
        entry = {"name": name, "file": file}
        if pose_file:
            entry["pose_file"] = pose_file
            self.feat("pose_file")
        else:
            entry["pose"] = pose
        entry["rate_hz"] = rate
        if phase:
            entry["phase_s"] = phase
        if sensor:
            entry["sensor"] = sensor
            self.feat("sensor_overrides")
            for k, v in sensor.items():
                if k == "noise_sigma" and v >= 128:
                    self.feat("edge:noise_sigma_128")
                if k == "blur_sigma" and v >= 20:
                    self.feat("edge:blur_sigma_20")
                if k == "exposure_ev" and abs(v) >= 10:
                    self.feat("edge:exposure_ev_10")
                if k == "vignetting" and v >= 1:
                    self.feat("edge:vignetting_1")
        if calibration:
            entry["calibration"] = CAMERAS[calibration][0]
            self.feat("calibration")
        if rate >= 1.0 / self.dt * 0.999:
            self.feat("edge:camera_rate_max")
        if rate <= 0.5:
            self.feat("edge:camera_rate_low")
        return entry

    def sensor(self, small_image=True, ir=None):
        if not (self.d.p(0.5) or ir is not None):
            return None
        s = {}
        if self.d.p(0.7):
            s["noise_sigma"] = self.pick(lambda: q(self.d.u(0.0, 4.0)), [128.0, 0.0])
        if self.d.p(0.6):
            s["blur_sigma"] = self.pick(lambda: q(self.d.u(0.0, 1.0)), [20.0 if small_image else 3.0, 0.0])
        if self.d.p(0.3):
            s["exposure_ev"] = self.pick(lambda: q(self.d.u(-1.5, 1.5)), [10.0, -10.0])
        if self.d.p(0.3):
            s["vignetting"] = self.pick(lambda: q(self.d.u(0.0, 0.3)), [1.0, 0.0])
        if ir is not None:
            s["ir_filter"] = ir
        elif self.d.p(0.1):
            s["ir_filter"] = self.d.p(0.5)
        return s or None

    def size_tag(self, allow_full=True, allow_e=True):
        pairs = [("q", 40), ("h", 20)]
        if allow_e:
            pairs.append(("e", 30))
        if allow_full:
            pairs.append(("full", 6))
        return self.d.weighted(pairs)

    def free_cameras(self, top_z, count):
        """`count` cameras for a robot whose software does not look at them (perception none):
        any model, any size, any pose."""
        out = []
        for k in range(count):
            kind = self.d.weighted([("shipped", 80), ("odd", 20)])
            if kind == "odd":
                cam_name = "soak_" + self.d.choice(sorted(ODD_CAMERAS))
            else:
                base = self.d.choice(sorted(SHIPPED_CAMERAS))
                cam_name = cam_variant(base, self.size_tag(allow_full=self.d.p(0.3)))
            model = CAMERAS[cam_name][1]["model"]
            if model == "perspective":
                pose = {"position": [qa(self.d.u(-0.2, 0.3)), qa(self.d.u(-0.2, 0.2)), qa(self.d.u(0.2, 1.0))],
                        "rpy_deg": [-90.0, q(self.d.u(-10, 10)), q(-90 + self.d.u(-180, 180))]}
            elif self.d.p(0.8):
                pose = {"position": [0.0, 0.0, qa(top_z + self.d.u(0.0, 0.3))]}
                if self.d.p(0.3):
                    pose["rpy_deg"] = [0.0, 0.0, q(self.d.u(-180, 180))]
            else:
                pose = {"position": [qa(self.d.u(-0.3, 0.3)), qa(self.d.u(-0.3, 0.3)), qa(self.d.u(-0.5, 2.0))],
                        "rpy_deg": [q(self.d.u(-180, 180)), q(self.d.u(-180, 180)), q(self.d.u(-180, 180))]}
                self.feat("camera_any_pose")
            name = "cam%d" % (k + 1)
            small = cam_pixels(cam_name) <= 20000
            calibration = None
            if model != "perspective" and not cam_name.startswith("soak_odd") and self.d.p(0.15):
                base = cam_name[5:].rsplit("_", 1)[0] if cam_name.startswith("soak_") else cam_name
                tag = cam_name.rsplit("_", 1)[1] if cam_name.startswith("soak_") else "full"
                off = "soak_%s_%s_off" % (base, tag)
                if off in CAMERAS:
                    calibration = off
            out.append(self.camera_entry(name, cam_name, pose, self.rate(2.0, 30.0), sensor=self.sensor(small),
                                         calibration=calibration))
        if count > 1:
            self.feat("several_cameras_per_robot")
        return out

    # -- controllers -----------------------------------------------------------------------------

    def scripted(self):
        n = self.d.i(1, 4)
        t = 0.0 if self.d.p(0.7) else q(self.d.u(0, self.duration * 0.5))
        cmds = []
        for _ in range(n):
            c = {"t": t}
            if self.d.p(0.8):
                c["vx"] = self.pick(lambda: q(self.d.u(-1.5, 1.5)), [100.0, -100.0, 0.0])
            if self.d.p(0.5):
                c["vy"] = self.pick(lambda: q(self.d.u(-1.0, 1.0)), [100.0, 0.0])
            if self.d.p(0.5):
                c["omega_deg"] = self.pick(lambda: q(self.d.u(-90, 90)), [1e4, -1e4])
            cmds.append(c)
            t = q(t + self.d.u(0.05, max(0.06, self.duration * 0.6)))
        self.feat("controller:scripted")
        return {"type": "scripted", "commands": cmds}

    def waypoint_pos(self, near=None, spread=3.0):
        x0, x1, y0, y1 = self.world.inside()
        for _ in range(50):
            if near is None:
                x, y = self.d.u(x0 + 0.3, x1 - 0.3), self.d.u(y0 + 0.3, y1 - 0.3)
            else:
                x, y = near[0] + self.d.u(-spread, spread), near[1] + self.d.u(-spread, spread)
            if x0 + 0.3 <= x <= x1 - 0.3 and y0 + 0.3 <= y <= y1 - 0.3:
                return [qa(x), qa(y)]
        return [qa(near[0]), qa(near[1])] if near else [qa(0.5 * (x0 + x1)), qa(0.5 * (y0 + y1))]

    def waypoint(self, start, speed=None):
        n = self.d.i(1, 4)
        wps = []
        for _ in range(n):
            w = {"position": self.waypoint_pos(start, 3.0)}
            if self.d.p(0.3):
                w["yaw_deg"] = q(self.d.u(-180, 180))
            wps.append(w)
        c = {"type": "waypoint"}
        if speed is not None:
            c["speed"] = speed
        elif self.d.p(0.5):
            c["speed"] = self.pick(lambda: q(self.d.u(0.2, 2.0)), [10.0, 1e-4])
        for key, lo, hi, edges in (("acceleration", 0.5, 3.0, [20.0, 1e-4]), ("tolerance", 0.05, 0.3, [5.0, 1e-4]),
                                   ("final_tolerance", 0.01, 0.1, [5.0, 1e-5]), ("position_gain", 0.5, 4.0, [100.0]),
                                   ("heading_gain", 1.0, 5.0, [100.0, 1e-4]), ("max_omega", 0.5, 4.0, [50.0]),
                                   ("lookahead", 0.2, 1.0, [10.0, 1e-4])):
            if self.d.p(0.2 if not self.edge else 0.4):
                c[key] = self.pick(lambda: q(self.d.u(lo, hi)), edges)
        c["waypoints"] = wps
        self.feat("controller:waypoint")
        return c

    def plain_controller(self, start):
        return self.waypoint(start) if self.d.p(0.5) else self.scripted()

    # -- robots and occluders --------------------------------------------------------------------

    def plain_robot(self, area=None, cameras=True, kind=None):
        """A robot on odometry (perception none), cameras its software ignores. None if no room."""
        kind = kind or ("guide" if self.d.p(0.12) else "msl")
        if kind == "msl":
            body, ins, circ, height, top = self.msl_body()
        else:
            body, ins, circ, height, top = self.guide_body()
        st = self.start_for(circ, ins, area)
        if st is None:
            return None
        r = {"name": self.name("r")}
        if kind == "guide":
            r["kind"] = "guide"
        else:
            if self.d.p(0.2):
                r["kind"] = "msl"
            r["team"] = self.d.choice(["cyan", "magenta"])
        r.update(body)
        r["start"] = {"position": [st[0], st[1]], "yaw_deg": st[2]}
        self.robot_extras(r)
        if cameras and self.d.p(0.45):
            r["cameras"] = self.free_cameras(top, self.d.weighted([(1, 70), (2, 22), (3, 8)]))
        if self.d.p(0.2):
            r["perception"] = {"type": "none"}
        if self.d.p(0.2):
            r["localization"] = {"type": "odometry"}
        r["controller"] = self.plain_controller(st)
        self.feat("kind:" + kind)
        return r

    def robot_extras(self, r):
        o = self.odometry()
        if o:
            r["odometry"] = o
        l = self.limits()
        if l:
            r["limits"] = l
        m = self.mount_swing()
        if m:
            r["mount_swing"] = m
        if self.d.p(0.25 if self.edge else 0.08):
            r["control_rate_hz"] = self.rate(5.0, 100.0)
            self.feat("control_rate")
            if r["control_rate_hz"] >= 1.0 / self.dt * 0.999:
                self.feat("edge:control_rate_max")
        if self.d.p(0.3 if self.edge else 0.1):
            r["processing_time"] = self.pick(lambda: q(self.d.u(0.0, 0.3)), [10.0, 0.0])
            self.feat("processing_time")

    def occluder(self, area=None):
        kind = "guide" if self.d.p(0.2) else "msl"
        if kind == "msl":
            body, ins, circ, height, top = self.msl_body()
        else:
            visitor = self.d.p(0.5)
            body, ins, circ, height, top = self.guide_body(visitor=visitor)
        st = self.start_for(circ, ins, area)
        if st is None:
            return None
        o = {"name": self.name("occ")}
        if kind == "guide":
            o["kind"] = "guide"
        else:
            o["team"] = self.d.choice(["cyan", "magenta"])
        o.update(body)
        o["start"] = {"position": [st[0], st[1]], "yaw_deg": st[2]}
        l = self.limits()
        if l:
            o["limits"] = l
        motion = self.d.weighted([("static", 20), ("path", 30), ("random_walk", 30), ("follow", 20), ("none", 10)])
        earlier = [x["name"] for x in self.robots] + [x["name"] for x in self.occluders]
        if motion == "follow" and not earlier:
            motion = "path"
        speed = self.pick(lambda: q(self.d.u(0.2, 1.5)), [10.0, 1e-4])
        if motion == "static":
            o["motion"] = {"type": "static"}
        elif motion == "path":
            wps = [{"position": self.waypoint_pos((st[0], st[1]), 3.0)} for _ in range(self.d.i(1, 3))]
            o["motion"] = {"type": "path", "speed": speed, "loop": self.d.p(0.6), "waypoints": wps}
        elif motion == "random_walk":
            g = self.world.ground or self.world.inside()
            if self.d.p(0.2 if self.edge else 0.05):
                lo, hi = [g[0], g[2]], [g[1], g[3]]
                self.feat("edge:random_walk_whole_ground")
            else:
                x0, x1, y0, y1 = self.world.inside()
                cx = min(max(st[0], x0 + 1.0), x1 - 1.0)
                cy = min(max(st[1], y0 + 1.0), y1 - 1.0)
                w, h = self.d.u(0.5, 4.0), self.d.u(0.5, 3.0)
                lo = [qa(max(x0 + 0.3, cx - w / 2)), qa(max(y0 + 0.3, cy - h / 2))]
                hi = [qa(min(x1 - 0.3, cx + w / 2)), qa(min(y1 - 0.3, cy + h / 2))]
                if not (hi[0] > lo[0] and hi[1] > lo[1]):
                    lo, hi = [qa(x0 + 0.3), qa(y0 + 0.3)], [qa(x1 - 0.3), qa(y1 - 0.3)]
            o["motion"] = {"type": "random_walk", "speed": speed, "area": {"min": lo, "max": hi}}
        elif motion == "follow":
            ang = self.d.u(-math.pi, math.pi)
            dist = self.pick(lambda: self.d.u(0.6, 1.5), [0.3 + 1e-6])
            o["motion"] = {"type": "follow", "robot": self.d.choice(earlier),
                           "offset": [q(dist * math.cos(ang), 6), q(dist * math.sin(ang), 6)], "speed": speed}
            off = o["motion"]["offset"]
            if math.hypot(off[0], off[1]) < 0.3:
                o["motion"]["offset"] = [0.31, 0.0]
        if motion != "none":
            self.feat("occluder_motion:" + motion)
        self.feat("occluders")
        return o

    # -- the ball --------------------------------------------------------------------------------

    def kick(self, kickers, ball_r):
        k = {"t": self.pick(lambda: self.t_in_run(), self.t_edge())}
        chip = self.d.p(0.45)
        k["speed"] = self.pick(lambda: q(self.d.u(1.0, 10.0)), [0.0, 50.0])
        if k["speed"] == 0.0:
            self.feat("edge:kick_speed_0")
        if k["speed"] == 50.0:
            self.feat("edge:kick_speed_50")
        if self.d.p(0.8):
            k["azimuth_deg"] = self.pick(lambda: q(self.d.u(-180, 180)), [720.0, -1e5])
        if chip:
            k["elevation_deg"] = self.pick(lambda: q(self.d.u(15, 50)), [90.0, -90.0])
            self.feat("kick:chip")
        else:
            if self.d.p(0.5):
                k["elevation_deg"] = self.pick(lambda: q(self.d.u(0, 4)), [0.0, -5.0])
            self.feat("kick:flat")
        if self.d.p(0.3):
            k["spin"] = [self.pick(lambda: q(self.d.u(-30, 30)), [1000.0]) for _ in range(3)]
            self.feat("kick:spin")
        src = self.d.weighted([("lies", 30), ("robot", 35), ("point", 35)]) if kickers else \
            self.d.weighted([("lies", 40), ("point", 60)])
        if src == "robot":
            k["from"] = self.d.choice(kickers)
            self.feat("kick:from_robot")
        elif src == "point":
            x0, x1, y0, y1 = self.world.inside()
            p = [qa(self.d.u(x0 + 0.3, x1 - 0.3)), qa(self.d.u(y0 + 0.3, y1 - 0.3))]
            if self.d.p(0.3):
                p.append(self.pick(lambda: q(ball_r + self.d.u(0.0, 1.5)), [q(ball_r), q(ball_r + 20.0)]))
            elif self.edge and self.d.p(0.08):
                # Not checked by the loader (a ball `position` must be a radius up; a kick's point
                # need not be): the ball starts in or under the floor.
                p.append(q(self.d.u(-0.5, ball_r)))
                self.feat("odd:kick_point_below_its_radius")
            k["from"] = p
            self.feat("kick:from_point")
        else:
            self.feat("kick:where_it_lies")
        return k

    def ball_point(self, ball_r, on_ground=True):
        x0, x1, y0, y1 = self.world.inside()
        for _ in range(100):
            x, y = qa(self.d.u(x0 + 0.5, x1 - 0.5)), qa(self.d.u(y0 + 0.5, y1 - 0.5))
            if self.placer.clear(x, y, ball_r, 0.05):
                return [x, y]
        return [qa(0.5 * (x0 + x1)), qa(0.5 * (y0 + y1))]

    def free_ball(self, kickers, n_kicks=None, world_ball=True):
        """A ball section with a start and kicks (no placements)."""
        b = {}
        r = self.ball_radius
        if not world_ball:
            b["radius"] = r
        if self.d.p(0.7):
            p = self.ball_point(r)
            if self.d.p(0.2):
                p.append(self.pick(lambda: q(r + self.d.u(0.0, 2.0)), [q(r)]))
                self.feat("ball_start_in_the_air")
            b["position"] = p
        if self.d.p(0.15):
            b["velocity"] = [self.pick(lambda: q(self.d.u(-3, 3)), [50.0]) for _ in range(2)] + \
                            [self.pick(lambda: q(self.d.u(0, 3)), [-3.0, 30.0])]
            self.feat("ball_velocity")
        n = self.d.weighted([(0, 25), (1, 35), (2, 20), (3, 12), (5, 8)]) if n_kicks is None else n_kicks
        if n:
            b["kicks"] = [self.kick(kickers, r) for _ in range(n)]
            self.feat("kicks")
        return b

    # -- props -----------------------------------------------------------------------------------

    def props(self, n):
        out = []
        for _ in range(n):
            kind = self.d.weighted([("box", 25), ("cylinder", 25), ("sphere", 10), ("disc", 8), ("line", 8),
                                    ("ring", 6), ("annulus", 5), ("light", 8), ("corner_post", 5)])
            name = self.name("prop")
            x0, x1, y0, y1 = self.world.inside()
            if kind in ("box", "cylinder", "sphere", "corner_post"):
                size = self.d.u(0.05, 0.6)
                p = self.placer.point(size, margin=0.1)
                if p is None:
                    continue
                self.placer.add(p[0], p[1], size)
            else:
                p = (qa(self.d.u(x0 + 0.5, x1 - 0.5)), qa(self.d.u(y0 + 0.5, y1 - 0.5)))
                size = self.d.u(0.05, 0.6)
            colour = self.d.choice(COLOURS) if self.d.p(0.8) else [q(self.d.u(0, 1), 3) for _ in range(3)]
            if kind == "box":
                h = q(self.d.u(0.05, 1.5))
                e = {"name": name, "position": [p[0], p[1], q(h / 2)], "size": [q(size), q(size * self.d.u(0.5, 1.0)), h],
                     "colour": colour}
                if self.d.p(0.3):
                    e["rpy_deg"] = [0.0, 0.0, q(self.d.u(-180, 180))]
            elif kind == "cylinder":
                h = q(self.d.u(0.05, 1.9))
                e = {"name": name, "position": [p[0], p[1], q(h / 2)], "radius": q(size * 0.5), "height": h,
                     "colour": colour}
            elif kind == "sphere":
                e = {"name": name, "position": [p[0], p[1], q(size * 0.5 + self.d.u(0, 1.0))], "radius": q(size * 0.5),
                     "colour": colour}
            elif kind == "corner_post":
                e = {"name": name, "position": [p[0], p[1]], "radius": q(size * 0.3), "height": q(self.d.u(0.3, 1.5)),
                          # The bottom band names a side (a field map for localization needs it).
                     "bands": [self.d.choice(["yellow", "blue"])] + [self.d.choice(COLOURS) for _ in range(self.d.i(0, 3))]}
            elif kind == "disc":
                e = {"name": name, "position": [p[0], p[1], q(self.d.u(0.001, 3.0))], "radius": q(size), "colour": colour}
            elif kind == "annulus":
                outer = q(size)
                e = {"name": name, "position": [p[0], p[1], 0.003], "outer_radius": outer,
                     "inner_radius": q(outer * 0.5), "colour": colour}
            elif kind == "line":
                e = {"name": name, "from": [p[0], p[1]], "to": [qa(p[0] + self.d.u(-2, 2)), qa(p[1] + self.d.u(-2, 2))],
                     "width": q(self.d.u(0.01, 0.2))}
            elif kind == "ring":
                rad = q(self.d.u(0.2, 1.5))
                e = {"name": name, "centre": [p[0], p[1]], "radius": rad, "width": q(min(0.1, rad))}
            else:  # light
                e = {"name": name, "position": [p[0], p[1], q(self.d.u(2.0, 5.5))], "radius": q(self.d.u(0.05, 0.3)),
                     "emission": q(self.d.u(1.5, 10.0))}
                self.light_props.append(name)
            self.feat("prop:" + kind)
            out.append({kind: e})
        return out

    def materials(self):
        if not self.world.colliding or not self.d.p(0.3 if self.edge else 0.1):
            return None
        m = {}
        for name in self.d.sample(self.world.colliding, self.d.i(1, 3)):
            e = {"restitution": self.pick(lambda: q(self.d.u(0.1, 0.9)), [0.0, 1.0]),
                 "friction": self.pick(lambda: q(self.d.u(0.1, 1.0)), [0.0, 10.0])}
            if self.d.p(0.5):
                e["rolling_resistance"] = self.pick(lambda: q(self.d.u(0.0, 0.3)), [10.0, 0.0])
            m[name] = e
        self.feat("physics_materials")
        return m

    def render_options(self):
        if not self.d.p(0.45 if self.edge else 0.25):
            return None
        r = {}
        if self.d.p(0.7):
            r["supersampling"] = self.pick(lambda: self.d.choice([1, 2]), [1, 3, 4])
            self.ss = r["supersampling"]
        if self.d.p(0.3):
            r["texels_per_pixel"] = self.pick(lambda: q(self.d.u(0.5, 1.5)), [0.25, 8.0])
            self.tpp = r["texels_per_pixel"]
        if self.d.p(0.2):
            r["face_size"] = self.pick(lambda: self.d.choice([0, 64, 256]), [16, 17, 1024])
            self.face_size = r["face_size"]
        if self.d.p(0.3):
            r["face_bands"] = self.pick(lambda: self.d.i(1, 4), [1, 8])
        self.feat("render_options")
        return r or None

    def lights_off(self):
        lights = self.world.lights + self.light_props
        kind = self.d.weighted([("names", 35), ("count", 35), ("share", 30)])
        if kind == "names" and lights:
            out = {"names": self.d.sample(lights, self.d.i(1, min(len(lights), 8)))}
        elif kind == "count" or (kind == "names" and not lights):
            out = {"count": self.pick(lambda: self.d.i(0, len(lights)), [0, len(lights)])}
        else:
            out = {"share": self.pick(lambda: q(self.d.u(0, 1)), [0.0, 1.0])}
        self.feat("lights_off", "lights_off:" + next(iter(out)))
        if not lights:
            self.feat("lights_off_without_lights")
        return out

    def events(self, robots):
        out = []
        for r in robots:
            for c in r.get("cameras", []):
                if self.d.p(0.25):
                    out.append({"t": self.pick(lambda: self.t_in_run(), self.t_edge()), "robot": r["name"],
                                "camera": c["name"],
                                "rotate_deg": [self.pick(lambda: q(self.d.u(-5, 5)), [180.0, -180.0]) for _ in range(3)]})
        if out:
            self.feat("mount_events")
        return out

    # -- finishing -------------------------------------------------------------------------------

    def cost(self):
        steps = self.duration / self.dt
        bodies = len(self.robots) + len(self.occluders) + 1
        physics = steps * (2e-6 + 1.5e-6 * bodies)
        return 0.45 + physics + self.cam_cost

    def finish(self, family):
        doc = {"name": "soak_%d_%04d" % (self.seed, self.index),
               "description": "soak seed %d scenario %d: %s" % (self.seed, self.index, family)}
        seed = self.pick(lambda: self.d.i(0, 1000000), [0, 2147483647])
        if seed in (0, 2147483647):
            self.feat("edge:seed_%d" % seed)
        doc["seed"] = seed
        doc.update(self.doc)
        return doc


# ------------------------------------------------------------------------------------------------
# Families.


def n_robots(b, hi=10):
    """1 to hi robots, weighted towards few (a few scenarios have the most)."""
    return b.d.weighted([(1, 20), (2, 14), (3, 12), (4, 10), (5, 9), (6, 8), (7, 7), (8, 7), (9, 6), (10, 7)]
                        [:hi])


def add_plain_robots(b, n, area=None, cameras=True):
    for _ in range(n):
        r = b.plain_robot(area=area, cameras=cameras)
        if r is not None:
            b.robots.append(r)


def add_occluders(b, n, area=None):
    for _ in range(n):
        o = b.occluder(area=area)
        if o is not None:
            b.occluders.append(o)


def common_tail(b, ball=None, props=None, events=True, lights=False, approach=True):
    """The sections every family may have, in file order."""
    doc = b.doc
    if b.render:
        doc["render"] = b.render
    m = b.materials()
    if m:
        doc.setdefault("physics", {})["materials"] = m
    if props:
        doc["props"] = props
    if lights or b.light_props and b.d.p(0.5) or b.d.p(0.04):
        doc["lights_off"] = b.lights_off()
    doc["robots"] = b.robots
    if b.occluders:
        doc["occluders"] = b.occluders
    if ball is not None:
        doc["ball"] = ball
    if events:
        ev = b.events(b.robots)
        if ev:
            doc["events"] = ev
    if approach and ball is not None and b.robots and b.d.p(0.15):
        r0 = b.d.choice(b.robots)
        doc["approach_metrics"] = [{"name": "soak.approach", "robot": r0["name"], "goal": b.waypoint_pos()}]
        b.feat("approach_metrics")
    if b.d.p(0.12):
        groups = b.d.sample(["localization", "control", "odometry", "ball", "timing"], b.d.i(0, 4))
        doc["metrics"] = groups
        b.feat("metric_groups")
        if not groups:
            b.feat("edge:no_metric_groups")
    if b.d.p(0.1):
        doc["frames"] = {"every": b.pick(lambda: b.d.i(2, 20), [1]), "ids": b.d.p(0.4)}
        b.feat("frames")
    if b.d.p(0.25):
        e = {"run.physics_resets": {"max": 0}}
        if b.d.p(0.3):
            # Missed on purpose now and then: exit 1 is a completed run.
            e["run.duration_s"] = {"max": q(b.duration * 0.5)}
            b.feat("expect_missed")
        doc["expect"] = e
        b.feat("expect")


def family_msl_open(b):
    b.set_world("robocup_msl_2004")
    b.ball_radius = 0.11
    dur = b.pick(lambda: b.d.u(0.2, 2.0), [0.001, 3.0])
    dt = b.pick(lambda: 0.001, [0.01, 0.002, 0.0005, 1e-4])
    if dt < 5e-4:
        dur = min(dur, 0.05)
    b.set_time(dur, dt)
    n = n_robots(b)
    add_plain_robots(b, n, cameras=n <= 6)
    add_occluders(b, b.d.weighted([(0, 40), (1, 25), (2, 20), (4, 15)]))
    props = b.props(b.d.weighted([(0, 70), (1, 15), (3, 15)]))
    kickers = [r["name"] for r in b.robots if r.get("kind", "msl") == "msl"] + \
              [o["name"] for o in b.occluders if o.get("kind", "msl") == "msl"]
    ball = b.free_ball(kickers) if b.d.p(0.85) else None
    common_tail(b, ball, props)


def family_empty(b):
    """The empty world: no ground, nothing to collide with; places within 10 km."""
    b.set_world("empty")
    b.ball_radius = b.pick(lambda: q(b.d.u(0.05, 0.2)), [0.5, 0.001])
    b.set_time(b.pick(lambda: b.d.u(0.2, 2.0), [0.01]), b.pick(lambda: 0.001, [0.01, 0.005]))
    far = b.d.p(0.4)
    props = []
    if far:
        cx, cy = qa(b.d.choice([-1, 1]) * b.d.u(100, 9990)), qa(b.d.choice([-1, 1]) * b.d.u(100, 9990))
        area = (cx - 8, cx + 8, cy - 8, cy + 8)
        if b.d.p(0.3):
            sx = b.d.choice([-1, 1])
            area = (sx * 9999.0 - 8 if sx > 0 else -9999.0, sx * 9999.0 if sx > 0 else -9999.0 + 8, cy - 8, cy + 8)
            b.feat("edge:place_at_10km")
        b.feat("empty_far_away")
    else:
        area = (-8.0, 8.0, -8.0, 8.0)
    if not far and b.d.p(0.3):
        # A floor of its own: then it is the ground every place must be over.
        props.append({"box": {"name": "soak_floor", "position": [0.0, 0.0, -0.05], "size": [16.0, 16.0, 0.1],
                              "colour": "grey"}})
        b.names.add("soak_floor")
        b.world = World("empty", (-8.0, 8.0, -8.0, 8.0), (-8.0, 8.0, -8.0, 8.0), [], [], False, [], {}, ["soak_floor"])
        b.placer.world = b.world
        b.feat("empty_with_a_floor_prop")
    else:
        b.world = World("empty", None, area, [], [], False, [], {}, [])
        b.placer.world = b.world
    add_plain_robots(b, b.d.i(1, 6))
    add_occluders(b, b.d.weighted([(0, 60), (1, 25), (2, 15)]))
    if not far:
        props += b.props(b.d.weighted([(0, 60), (2, 40)]))
    kickers = [r["name"] for r in b.robots if r.get("kind", "msl") == "msl"]
    ball = b.free_ball(kickers, world_ball=False) if b.d.p(0.8) else None
    if ball is not None:
        b.feat("ball_radius_set")
    common_tail(b, ball, props)


def family_long(b):
    """Long, cheap runs: no cameras, a coarse step, sparse output."""
    b.set_world(b.d.choice(["robocup_msl_2004", "museum_domus", "empty", "vertical_stereo_field"]))
    b.ball_radius = 0.11 if b.world.has_ball else 0.075
    dur = b.d.weighted([(60.0, 30), (300.0, 30), (900.0, 25), (3600.0, 15)])
    dt = b.d.choice([0.01, 0.005]) if dur > 100 else b.d.choice([0.01, 0.002])
    oi = q(b.d.choice([100, 200, 1000]) * dt)
    b.set_time(dur, dt, output_interval=min(oi, 10.0))
    b.feat("long_duration")
    if dur >= 3600:
        b.feat("edge:duration_3600")
    if b.world.name == "empty":
        b.world = World("empty", None, (-20.0, 20.0, -20.0, 20.0), [], [], False, [], {}, [])
        b.placer.world = b.world
    for _ in range(b.d.i(1, 3)):
        r = b.plain_robot(cameras=False)
        if r is None:
            continue
        r["control_rate_hz"] = q(b.d.choice([1.0, 2.0, 5.0, 10.0]))
        r.pop("processing_time", None)
        b.robots.append(r)
    add_occluders(b, b.d.i(0, 2))
    ball = None
    if b.d.p(0.6):
        kickers = [r["name"] for r in b.robots if r.get("kind", "msl") == "msl"]
        ball = b.free_ball(kickers, world_ball=b.world.has_ball)
    common_tail(b, ball, None, events=False)
    b.doc.pop("frames", None)


def family_tiny(b):
    """The shortest runs the rules allow: one step, a few steps, the finest step."""
    b.set_world(b.d.choice(["robocup_msl_2004", "museum_domus", "vertical_stereo_field", "empty"]))
    b.ball_radius = 0.11 if b.world.has_ball else 0.075
    dt = b.d.choice([1e-5, 1e-5, 1e-4, 0.001, 0.01])
    steps = b.d.choice([1, 1, 2, 3, 10, 100])
    b.set_time(steps * dt, dt)
    b.feat("tiny_duration")
    if b.world.name == "empty":
        b.world = World("empty", None, (-10.0, 10.0, -10.0, 10.0), [], [], False, [], {}, [])
        b.placer.world = b.world
    add_plain_robots(b, b.d.i(1, 4))
    ball = None
    if b.d.p(0.7):
        kickers = [r["name"] for r in b.robots if r.get("kind", "msl") == "msl"]
        ball = b.free_ball(kickers, world_ball=b.world.has_ball)
    common_tail(b, ball, None)


def sun2004_robot(b, area=None):
    body, ins, circ, height, top = b.msl_body("sun2004")
    st = b.start_for(circ, ins, area)
    if st is None:
        return None
    r = {"name": b.name("jiaolong"), "team": b.d.choice(["cyan", "magenta"])}
    r.update(body)
    placements = None
    if b.d.p(0.3):
        placements = robot_placements(b, circ)
    if placements:
        r["placements"] = placements
    else:
        r["start"] = {"position": [st[0], st[1]], "yaw_deg": st[2]}
    b.robot_extras(r)
    tag = b.d.weighted([("full", 15), ("h", 45), ("q", 40)])
    cam = cam_variant("sun2004_conical", tag)
    pose = {"position": [0.0, 0.0, 0.6]}
    if b.d.p(0.3):
        pose["rpy_deg"] = [0.0, 0.0, q(b.d.u(-180, 180))]
        b.feat("sensor_yaw")
    cams = [b.camera_entry("omni", cam, pose, b.rate(5.0, 15.0), sensor=b.sensor(cam_pixels(cam) < 20000),
                           perception=1.0)]
    perception = {"type": "sun2004", "colours": "colours/sun2004_conical.yaml"}
    if b.d.p(0.25):
        cams += b.free_cameras(top, 1)
        perception["camera"] = "omni"
    r["cameras"] = cams
    for key, lo, hi, edges in (("ball_radius", 0.08, 0.15, [0.01, 0.5]), ("min_goal_e", 0.0, 5.0, [100.0, 0.0]),
                               ("bottom_offset_rows", -1.0, 1.0, [-2.0, 2.0]), ("radius_sigma_px", 0.3, 3.0, [1e-3, 100.0])):
        if b.d.p(0.15 if not b.edge else 0.35):
            perception[key] = b.pick(lambda: q(b.d.u(lo, hi)), edges)
    if b.d.p(0.2):
        perception["merge_seam"] = b.d.p(0.5)
    if b.d.p(0.2):
        perception["compare_original"] = b.d.p(0.5)
    r["perception"] = perception
    loc = {"type": "sun2004"}
    if b.d.p(0.7):
        loc["use"] = b.d.choice(["fused", "frame", "paper"])
    if b.d.p(0.5):
        loc["start"] = b.d.choice(["unknown", "known"])
    if b.d.p(0.3):
        loc["forced_cases"] = b.d.p(0.5)
    r["localization"] = loc
    r["controller"] = b.scripted() if placements or b.d.p(0.4) else b.waypoint(st)
    b.feat("stage:sun2004")
    return r


def robot_placements(b, circ):
    """Robot placements (poses, a grid or random) that fit the duration. None if they do not."""
    kind = b.d.weighted([("poses", 40), ("grid", 30), ("random", 30)])
    every = b.pick(lambda: q(b.d.u(0.1, 0.5)), [b.dt, q(b.duration * 0.999)])
    if every < b.dt:
        every = b.dt
    most = int(b.duration / every - 1e-9) + 1  # (n - 1) every < duration
    while (most - 1) * every >= b.duration and most > 1:
        most -= 1
    if most < 1:
        return None
    x0, x1, y0, y1 = b.world.inside()
    pl = {"every_s": every}
    if kind == "poses":
        poses = []
        for _ in range(b.d.i(1, min(most, 8))):
            p = b.placer.point(circ)
            if p is None:
                break
            poses.append({"position": [p[0], p[1]], "yaw_deg": q(b.d.u(-180, 180))})
        if not poses:
            return None
        # The first pose is the start: it must stay clear of the bodies placed after it.
        b.placer.add(poses[0]["position"][0], poses[0]["position"][1], circ)
        pl["poses"] = poses
    elif kind == "grid":
        step = q(b.d.u(0.3, 1.0))
        cols = b.d.i(1, 3)
        yaws = b.d.sample([0.0, 90.0, 180.0, 270.0, -45.0], b.d.i(1, 3))
        rows = max(1, min(3, most // max(1, cols * len(yaws))))
        if cols * rows * len(yaws) > most:
            cols, rows, yaws = 1, 1, yaws[:1]
        wx, wy = step * (cols - 1), step * (rows - 1)
        # The grid's corner (its first pose) where the whole grid stays on the floor.
        area = (x0, x1 - wx, y0, y1 - wy)
        p = b.placer.point(circ, area=area) if area[1] - area[0] > 2 * circ + 0.2 and area[3] - area[2] > 2 * circ + 0.2 else None
        if p is None:
            return None
        pl["grid"] = {"min": [p[0], p[1]], "max": [qa(p[0] + wx), qa(p[1] + wy)], "step": step, "yaw_deg": yaws}
        b.placer.add(p[0], p[1], circ)
        b.placer.add(qa(p[0] + 0.5 * wx), qa(p[1] + 0.5 * wy), circ + 0.5 * math.hypot(wx, wy))
    else:
        p = b.placer.point(circ + 1.5)
        if p is None:
            return None
        count = b.d.i(1, min(most, 12))
        half = b.d.u(0.3, 1.2)
        pl["random"] = {"count": count, "min": [qa(p[0] - half), qa(p[1] - half)],
                        "max": [qa(p[0] + half), qa(p[1] + half)]}
        if b.d.p(0.5):
            pl["random"]["clearance"] = b.pick(lambda: q(b.d.u(0.0, 0.3)), [0.0])
        # The whole area (and a body's reach round it) is kept free of the others.
        b.placer.add(p[0], p[1], math.hypot(half, half) + circ)
    b.feat("robot_placements", "robot_placements:" + kind)
    return pl


def family_sun2004(b):
    b.set_world("robocup_msl_2004")
    b.ball_radius = 0.11
    b.set_time(b.pick(lambda: b.d.u(0.4, 2.0), [0.05, 3.0]), b.pick(lambda: 0.001, [0.002, 0.0005]))
    for _ in range(b.d.weighted([(1, 75), (2, 20), (3, 5)])):
        r = sun2004_robot(b)
        if r is not None:
            b.robots.append(r)
    add_plain_robots(b, b.d.weighted([(0, 50), (2, 25), (5, 25)]), cameras=False)
    add_occluders(b, b.d.weighted([(0, 40), (2, 30), (4, 30)]))
    kickers = [r["name"] for r in b.robots if r.get("kind", "msl") == "msl" and "placements" not in r]
    ball = b.free_ball(kickers) if b.d.p(0.8) else None
    common_tail(b, ball, None)


def stuttgart_robot(b, keeper_goal=None, area=None):
    body, ins, circ, height, top = b.msl_body("stuttgart")
    if keeper_goal:
        gx, gy, gyaw = b.world.goals[keeper_goal]
        x = qa(gx + (0.4 if gx < 0 else -0.4) + b.d.u(-0.05, 0.05))
        st = (x, qa(b.d.u(-0.3, 0.3)), 0.0 if gx < 0 else 180.0)
        b.placer.add(st[0], st[1], circ)
    else:
        st = b.start_for(circ, ins, area)
        if st is None:
            return None
    r = {"name": b.name("rfc"), "team": b.d.choice(["cyan", "magenta"])}
    r.update(body)
    r["start"] = {"position": [st[0], st[1]], "yaw_deg": st[2]}
    b.robot_extras(r)
    omni_kind = b.d.weighted([("stuttgart_omni", 70), ("default_hyperbolic", 12), ("sun2004_conical", 9),
                              ("gamallo_fisheye", 9)])
    tag = b.d.weighted([("h", 25), ("q", 45), ("e", 20), ("full", 10)])
    omni = cam_variant(omni_kind, tag)
    front = cam_variant("stuttgart_front", b.d.weighted([("h", 20), ("q", 50), ("e", 30)]))
    if b.d.p(0.08):
        front = "soak_" + b.d.choice(["odd_perspective_wide", "odd_perspective_tele", "odd_perspective_2x1"])
    custom = b.d.p(0.2)
    names = ("o", "f") if custom else ("omni", "front")
    rate = b.rate(10.0, 30.0)
    sync = b.d.p(0.3)
    calibration = None
    if omni_kind != "gamallo_fisheye" and b.d.p(0.15):
        calibration = "soak_%s_%s_off" % (omni_kind, tag)
        if calibration not in CAMERAS:
            calibration = None
    cams = [b.camera_entry(names[0], omni, {"position": [0.0, 0.0, 0.8]}, rate,
                           phase=0.0, sensor=b.sensor(cam_pixels(omni) < 20000), perception=1.0,
                           calibration=calibration)]
    fpose = {"position": [0.25, 0.0, 0.5], "rpy_deg": [-90.0, 0.0, -90.0]}
    pose_file = None
    if not custom and b.d.p(0.1):
        pose_file = "cameras/soak_front_pose.yaml"
    fphase = 0.0 if sync else min(q(0.5 / rate), q(0.999 / rate))
    cams.append(b.camera_entry(names[1], front, fpose, rate, phase=fphase,
                               sensor=b.sensor(True), perception=1.0, pose_file=pose_file))
    r["cameras"] = cams
    perception = {"type": "stuttgart_ball", "colours": "colours/stuttgart.yaml"}
    if custom:
        perception["omni"], perception["front"] = names
    # Sun et al.'s landmarks need a mirror camera (the panorama of a conical or hyperbolic one).
    landmarks = omni_kind != "gamallo_fisheye" and b.d.p(0.35)
    if landmarks:
        perception["landmarks"] = True
        b.feat("stuttgart_landmarks")
    if omni_kind in ("stuttgart_omni", "default_hyperbolic") and b.d.p(0.15):
        perception["mirror_centre_frames"] = b.pick(lambda: b.d.i(1, 5), [100, 0])
        b.feat("mirror_centre_frames")
    for key, lo, hi, edges, integer in (("seed_step_px", 1, 6, [1, 16], True), ("min_arc_fraction", 0.2, 0.6, [1e-6, 1.0], False),
                                        ("max_rms_px", 0.5, 3.0, [1e-6, 100.0], False),
                                        ("min_boundary_points", 5, 30, [5, 120], True),
                                        ("edge_window_px", 0.5, 3.0, [0.0, 8.0], False)):
        if b.d.p(0.12 if not b.edge else 0.3):
            perception[key] = b.pick((lambda: b.d.i(lo, hi)) if integer else (lambda: q(b.d.u(lo, hi))), edges)
    r["perception"] = perception
    loc = {"type": "stuttgart"}
    if custom:
        loc["omni"], loc["front"] = names
    prefix = "stuttgart"
    if keeper_goal:
        prefix = "stuttgart.keeper"
        loc["name_prefix"] = prefix
    elif b.d.p(0.4):
        prefix = b.d.choice(["stuttgart", "stuttgart.kick", "stuttgart.keeper", "stuttgart.decalibrated"])
        loc["name_prefix"] = prefix
    loc["use"] = b.d.choice(["omni", "perspective", "triangulation", "combination", "tracker"])
    if landmarks and b.d.p(0.7):
        loc["pose"] = "landmarks"
    elif b.d.p(0.2):
        loc["pose"] = "odometry"
    if b.d.p(0.2):
        loc["recalibrate"] = b.d.p(0.6)
    if b.d.p(0.15):
        loc["goal_obstacles"] = b.d.p(0.5)
    for key, lo, hi, edges in (("pair_max_age", 0.01, 0.1, [0.0, 1.0]), ("velocity_window", 0.1, 0.5, [0.01, 2.0]),
                               ("still_speed", 0.1, 1.0, [0.0, 5.0]), ("pixel_sigma", 0.3, 2.0, [1e-3, 50.0]),
                               ("radius_sigma_px", 0.3, 2.0, [1e-3, 50.0])):
        if b.d.p(0.12 if not b.edge else 0.3):
            loc[key] = b.pick(lambda: q(b.d.u(lo, hi)), edges)
    r["localization"] = loc
    if keeper_goal:
        c = {"type": "stuttgart_keeper", "goal": keeper_goal}
        for key, lo, hi, edges in (("line_offset", 0.1, 0.6, [0.0, 3.0]), ("gain", 1.0, 6.0, [0.1, 50.0]),
                                   ("reach", 0.2, 1.0, [0.0, 2.0]), ("min_approach_speed", 0.1, 2.0, [0.0, 20.0])):
            if b.d.p(0.2 if not b.edge else 0.4):
                c[key] = b.pick(lambda: q(b.d.u(lo, hi)), edges)
        r["controller"] = c
        b.feat("controller:stuttgart_keeper")
    elif b.d.p(0.5):
        c = {"type": "ball_intercept"}
        for key, lo, hi, edges in (("standoff", 0.5, 1.5, [0.0, 5.0]), ("gain", 1.0, 5.0, [0.1, 50.0]),
                                   ("heading_gain", 1.0, 6.0, [0.0, 50.0]), ("still_speed", 0.1, 0.6, [0.0, 10.0])):
            if b.d.p(0.2 if not b.edge else 0.4):
                c[key] = b.pick(lambda: q(b.d.u(lo, hi)), edges)
        r["controller"] = c
        b.feat("controller:ball_intercept")
    else:
        r["controller"] = b.scripted()
    b.feat("stage:stuttgart", "stuttgart_use:" + loc["use"])
    return r, prefix, st


def stuttgart_ball(b, robot, st):
    """The ball for a stuttgart robot: still placements ahead of it (some on stands) or kicks."""
    r = b.ball_radius
    yaw = math.radians(st[2])
    props = []
    if b.d.p(0.45):
        every = q(b.d.u(0.2, 0.6))
        n = max(1, min(6, int(b.duration / every)))
        while n * every > b.duration + every:
            n -= 1
        positions = []
        for k in range(n):
            dist = b.d.u(1.2, 3.0)
            bearing = math.radians(b.d.u(-25, 25))
            x = qa(st[0] + dist * math.cos(yaw + bearing))
            y = qa(st[1] + dist * math.sin(yaw + bearing))
            x0, x1, y0, y1 = b.world.inside()
            if not (x0 + 0.2 < x < x1 - 0.2 and y0 + 0.2 < y < y1 - 0.2) or not b.placer.clear(x, y, r, 0.05):
                continue
            if b.d.p(0.3):
                h = q(b.d.u(0.1, 0.5))
                name = b.name("stand")
                props.append({"cylinder": {"name": name, "position": [x, y, q(h / 2)], "radius": 0.02, "height": h,
                                           "colour": "grey"}})
                positions.append([x, y, q(h + r)])
                b.feat("ball_on_a_stand")
            else:
                positions.append([x, y])
            b.placer.add(x, y, 0.05)
        if positions:
            pl = {"every_s": every, "positions": positions}
            if b.d.p(0.5):
                pl["settle_s"] = b.pick(lambda: q(b.d.u(0.0, every * 0.5)), [0.0, q(every * 0.999)])
            b.feat("ball_placements:positions")
            ball = {"placements": pl}
            if b.d.p(0.3):
                ball["kicks"] = [b.kick([robot["name"]], r)]
                b.feat("kicks")
            return ball, props
    return b.free_ball([robot["name"]]), props


def family_stuttgart(b):
    b.set_world("robocup_msl_2004")
    b.ball_radius = 0.11
    b.set_time(b.pick(lambda: b.d.u(0.4, 1.6), [0.05, 2.5]))
    out = stuttgart_robot(b)
    if out is None:
        return family_msl_open(b)
    robot, prefix, st = out
    b.robots.append(robot)
    add_plain_robots(b, b.d.weighted([(0, 60), (1, 25), (3, 15)]), cameras=False)
    add_occluders(b, b.d.weighted([(0, 50), (1, 30), (2, 20)]))
    ball, props = stuttgart_ball(b, robot, st)
    common_tail(b, ball, props)
    if b.d.p(0.2):
        b.doc["grid_metrics"] = [{"name": "soak.grid", "estimate": prefix + "." + b.d.choice(
            ["omni", "perspective", "triangulation", "combination", "tracker"]), "robot": robot["name"],
            "camera": robot["cameras"][0]["name"], "L": [0.5, 3.0, q(b.d.u(0.2, 0.8))],
            "Z": [-0.8, 0.6, q(b.d.u(0.1, 0.5))]}]
        b.feat("grid_metrics")
        move_after(b.doc, "grid_metrics", "ball")


def move_after(doc, key, after):
    """Re-insert `key` right after `after` (the file order of docs/scenarios.md's table)."""
    if key not in doc or after not in doc:
        return
    items = list(doc.items())
    value = doc[key]
    items = [(k, v) for k, v in items if k != key]
    out = []
    for k, v in items:
        out.append((k, v))
        if k == after:
            out.append((key, value))
    doc.clear()
    doc.update(out)


def family_keeper(b):
    b.set_world("robocup_msl_2004")
    b.ball_radius = 0.11
    b.set_time(b.pick(lambda: b.d.u(1.0, 3.0), [0.3, 4.0]))
    goal = b.d.choice(["goal_blue", "goal_yellow"])
    out = stuttgart_robot(b, keeper_goal=goal)
    robot, prefix, st = out
    robot["defends"] = {"goal": goal, "score_as": "soak.keeper"}
    b.robots.append(robot)
    b.feat("defends", "shots")
    if b.d.p(0.3):
        # A second defender of the same goal, on odometry.
        r = b.plain_robot(cameras=False, kind="msl")
        if r is not None:
            r["defends"] = {"goal": goal, "score_as": "soak.defender"}
            b.robots.append(r)
    add_occluders(b, b.d.weighted([(0, 60), (1, 25), (2, 15)]))
    every = b.pick(lambda: q(b.d.u(0.4, 1.5)), [0.05, q(b.duration)])
    first = b.pick(lambda: q(b.d.u(0.0, 0.5)), [0.0])
    count = max(1, int((b.duration - first) / every - 1e-9) + 1)
    while count > 1 and not (first + (count - 1) * every < b.duration):
        count -= 1
    if not first < b.duration:
        first = 0.0
    shots = {"count": count, "goal": goal, "every_s": every, "first_s": first}
    lo = b.pick(lambda: q(b.d.u(2.0, 4.0)), [0.5, 1.0])
    hi = b.pick(lambda: q(lo + b.d.u(0.0, 4.0)), [lo, q(lo + 6.0)])
    shots["distance"] = [lo, hi]
    if b.d.p(0.5):
        slo = b.pick(lambda: q(b.d.u(4.0, 8.0)), [1e-3, 50.0])
        shots["speed"] = [slo, b.pick(lambda: q(min(50.0, slo + b.d.u(0.0, 4.0))), [slo, 50.0])]
    if b.d.p(0.5):
        shots["chip_share"] = b.pick(lambda: q(b.d.u(0, 1)), [0.0, 1.0])
    if b.d.p(0.3):
        shots["chip_elevation_deg"] = b.d.choice([[10.0, 22.0], [20.0, 40.0], [90.0, 90.0], [-90.0, 90.0]])
    if b.d.p(0.3):
        shots["flat_elevation_deg"] = b.d.choice([[0.0, 4.0], [0.0, 0.0], [-90.0, -90.0]])
    if b.d.p(0.3):
        shots["aim_margin"] = b.pick(lambda: q(b.d.u(0, 0.5)), [0.0, 10.0])
    if b.d.p(0.3):
        shots["spread_deg"] = b.pick(lambda: q(b.d.u(10, 70)), [0.0, 89.0])
    ball = {"shots": shots}
    if b.d.p(0.3):
        ball["position"] = b.ball_point(0.11)
    common_tail(b, ball, None)


def gamallo_robot(b, area=None):
    body, ins, circ, height, top = b.guide_body()
    st = b.start_for(circ, ins, area)
    if st is None:
        return None
    r = {"name": b.name("guide"), "kind": "guide"}
    r.update(body)
    placements = None
    if b.d.p(0.3):
        placements = robot_placements(b, circ)
    if placements:
        r["placements"] = placements
        if "random" in placements and b.d.p(0.6):
            placements["random"]["clearance"] = 0.35
    else:
        r["start"] = {"position": [st[0], st[1]], "yaw_deg": st[2]}
    b.robot_extras(r)
    if "mount_swing" not in r and b.d.p(0.6):
        r["mount_swing"] = {"roll_deg": 0.5, "pitch_deg": 0.5, "correlation_length": 0.25}
        b.feat("mount_swing")
    tag = b.d.weighted([("h", 30), ("q", 40), ("e", 20), ("full", 10)])
    cam = cam_variant("gamallo_fisheye", tag)
    z = 1.8 if b.d.p(0.7) else qa(b.d.u(height + 0.05, 3.0))
    calibration = None
    if b.d.p(0.12):
        calibration = "soak_gamallo_fisheye_%s_off" % tag
    sensor = b.sensor(cam_pixels(cam) < 20000, ir=b.d.p(0.8))
    cams = [b.camera_entry("ceiling", cam, {"position": [0.0, 0.0, z]}, b.rate(0.5, 5.0), sensor=sensor,
                           perception=1.0, calibration=calibration)]
    perception = {"type": "gamallo_lights"}
    loc_type = b.d.choice(["gamallo_global", "gamallo_mcl"])
    loc = {"type": loc_type}
    if b.d.p(0.2):
        cams += b.free_cameras(top, 1)
        perception["camera"] = "ceiling"
        loc["camera"] = "ceiling"
    r["cameras"] = cams
    if b.d.p(0.2 if not b.edge else 0.4):
        perception["threshold"] = b.pick(lambda: q(b.d.u(100, 220)), [0.0, 254.0])
    if b.d.p(0.2 if not b.edge else 0.4):
        lo = b.pick(lambda: b.d.i(1, 5), [1])
        perception["min_area"] = lo
        perception["max_area"] = b.pick(lambda: b.d.i(max(lo, 50), 5000), [lo, 1000000])
    if b.d.p(0.15 if not b.edge else 0.3):
        perception["max_zenith_deg"] = b.pick(lambda: q(b.d.u(60, 90)), [1.0, 179.0])
    r["perception"] = perception
    for key, lo, hi, edges, integer in (
            ("clearance", 0.2, 0.5, [0.0], False), ("max_zenith_deg", 50.0, 80.0, [1.0, 89.0], False),
            ("threshold_px", 2.0, 20.0, [0.1, 1000.0], False), ("grid_step", 1.5, 4.0, [100.0], False),
            ("grid_heading_step_deg", 0, 0, [], "heading"), ("particles", 20, 300, [1], True),
            ("iterations", 1, 8, [0, 100], True), ("position_noise", 0.1, 1.0, [0.0, 10.0], False),
            ("heading_noise_deg", 1.0, 10.0, [0.0, 180.0], False), ("tilt_prior_deg", 0.5, 2.0, [0.01, 10.0], False),
            ("seed_detections", 0, 6, [0, 100], True)):
        if b.d.p(0.12 if not b.edge else 0.3):
            if integer == "heading":
                loc[key] = b.d.choice([10.0, 15.0, 30.0, 90.0, 360.0, 1.0 if b.edge else 20.0])
            elif integer:
                loc[key] = b.pick(lambda: b.d.i(lo, hi), edges)
            else:
                loc[key] = b.pick(lambda: q(b.d.u(lo, hi)), edges)
    if loc.get("iterations", 6) * loc.get("particles", 200) > 2000 or loc.get("iterations") == 100:
        loc["particles"] = min(loc.get("particles", 200), 20)
    for key in ("refine", "refine_tilt", "paper_baseline"):
        if b.d.p(0.4):
            loc[key] = b.d.p(0.6)
    if loc_type == "gamallo_mcl":
        for key, lo, hi, edges, integer in (("mcl_particles", 50, 500, [10, 5000], True),
                                            ("sigma_px", 1.0, 6.0, [0.01, 100.0], False),
                                            ("outlier_share", 0.05, 0.4, [1e-6, 0.999], False),
                                            ("likelihood_exponent", 0.2, 1.0, [1e-3, 1.0], False),
                                            ("reset_share", 0.0, 0.2, [0.0, 0.99], False)):
            if b.d.p(0.15 if not b.edge else 0.35):
                loc[key] = b.pick((lambda: b.d.i(lo, hi)) if integer else (lambda: q(b.d.u(lo, hi))), edges)
    r["localization"] = loc
    if placements or b.d.p(0.3):
        r["controller"] = b.scripted()
    else:
        r["controller"] = b.waypoint(st, speed=q(b.d.u(0.2, 0.5)))
    b.feat("stage:" + loc_type, "stage:gamallo_lights")
    return r


def family_museum(b):
    b.set_world("museum_domus")
    b.ball_radius = 0.11
    b.set_time(b.pick(lambda: b.d.u(0.5, 2.5), [0.05, 4.0]))
    # Near the lights of Table I and under the mezzanine.
    area = b.d.choice([(-8.5, 12.0, -12.0, 0.0), (13.0, 30.0, -1.0, 5.8), None])
    for _ in range(b.d.weighted([(1, 70), (2, 22), (4, 8)])):
        r = gamallo_robot(b, area)
        if r is not None:
            b.robots.append(r)
    add_plain_robots(b, b.d.weighted([(0, 50), (1, 25), (3, 25)]), area=area, cameras=True)
    add_occluders(b, b.d.weighted([(0, 30), (1, 30), (3, 40)]), area=area)
    props = b.props(b.d.weighted([(0, 70), (1, 15), (2, 15)]))
    ball = None
    if b.d.p(0.35):
        kickers = [x["name"] for x in b.robots + b.occluders if x.get("kind", "msl") == "msl"]
        sized = b.d.p(0.5)
        b.ball_radius = b.pick(lambda: q(b.d.u(0.05, 0.2)), [0.5]) if sized else 0.11
        ball = b.free_ball(kickers, world_ball=not sized)
        if sized:
            b.feat("ball_radius_set")
    common_tail(b, ball, props, lights=b.d.p(0.6))


def vstereo_robot(b):
    body, ins, circ, height, top = b.msl_body("vstereo")
    area = (-1.9, 1.9, -0.9, 0.9)
    st = b.start_for(circ, ins, area, allow_edge=False)
    if st is None:
        return None
    r = {"name": b.name("stereo"), "team": b.d.choice(["cyan", "magenta"])}
    r.update(body)
    pillar = b.d.p(0.6)
    if pillar:
        r["pillar"] = {"offset": [-0.06, 0.0], "radius": 0.012, "from_z": 0.423, "to_z": 0.60,
                       "colour": [0.12, 0.12, 0.13]}
        b.feat("pillar")
    r["start"] = {"position": [st[0], st[1]], "yaw_deg": st[2]}
    b.robot_extras(r)
    tag = b.d.weighted([("full", 20), ("h", 50), ("q", 30)])
    lower_z = 0.4 if b.d.p(0.7) else qa(b.d.u(0.32, 0.5))
    upper_z = 0.7 if lower_z == 0.4 and b.d.p(0.7) else qa(lower_z + b.d.u(0.1, 0.5))
    rate = b.rate(5.0, 10.0)
    sync = b.d.p(0.85)
    turn = [0.0, 0.0, q(b.d.u(-180, 180))] if b.d.p(0.2) else None
    lp = {"position": [0.0, 0.0, lower_z]}
    up = {"position": [0.0, 0.0, upper_z]}
    if turn:
        lp["rpy_deg"] = turn
        up["rpy_deg"] = turn
        b.feat("vstereo_turned_mounts")
    sensor = b.sensor(False)
    cams = [b.camera_entry("lower", cam_variant("vertical_stereo_lower", tag), lp, rate, phase=0.0, sensor=sensor,
                           perception=1.5),
            b.camera_entry("upper", cam_variant("vertical_stereo_upper", tag), up, rate,
                           phase=0.0 if sync else q(0.3 / rate), sensor=sensor, perception=1.5)]
    if cams[1]["rate_hz"] != cams[0]["rate_hz"]:
        cams[1]["rate_hz"] = cams[0]["rate_hz"]
        cams[1].pop("phase_s", None)
    if not sync:
        b.feat("vstereo_unsynchronized")
    r["cameras"] = cams
    perception = {"type": "vstereo", "colours": "colours/vstereo.yaml"}
    if pillar:
        perception["pillar_sectors"] = [[168.4, -168.4]]
    if b.d.p(0.4):
        perception["obstacles"] = ["robot"]
        perception["self_body"] = {"size": [0.4, 0.4], "height": 0.3}
        perception["obstacle_min_elevation_deg"] = [-90.0, -54.0]
        b.feat("vstereo_obstacles")
    if b.d.p(0.2):
        perception["ball_moments"] = b.d.p(0.5)
    if b.d.p(0.15 if not b.edge else 0.3):
        perception["sector_margin_deg"] = b.pick(lambda: q(b.d.u(0, 5)), [0.0, 30.0])
    r["perception"] = perception
    loc = {"type": "vstereo"}
    if b.d.p(0.3):
        loc["obstacle_pose"] = b.d.choice(["fused", "odometry"])
    if b.d.p(0.3):
        loc["sign_rule"] = b.d.choice(["paper", "predicted"])
    for key, lo, hi, edges in (("pair_tolerance", 0.0, 0.01, [0.0, 0.05]), ("max_conditioning", 10.0, 1000.0, [0.1, 1e6]),
                               ("lsq_max_sigma", 0.05, 1.0, [1e-3, 10.0]), ("bearing_sigma_floor", 1e-4, 1e-2, [1e-5, 0.1]),
                               ("max_ball_size_mismatch", 0.1, 0.5, [0.01, 10.0]),
                               ("filter_bearing_sigma", 1e-3, 0.05, [1e-5, 0.5])):
        if b.d.p(0.12 if not b.edge else 0.3):
            loc[key] = b.pick(lambda: q(b.d.u(lo, hi)), edges)
    if b.d.p(0.15 if not b.edge else 0.3):
        on = b.pick(lambda: q(b.d.u(0.0, 0.2)), [0.0, 5.0])
        loc["on_band"] = on
        loc["near_band"] = b.pick(lambda: q(min(5.0, on + b.d.u(0.0, 0.5))), [on, 5.0])
        if loc["near_band"] < on:
            loc["near_band"] = on
    r["localization"] = loc
    ctl = b.d.weighted([("avoid", 40), ("waypoint", 30), ("scripted", 30)])
    if ctl == "avoid":
        c = {"type": "vstereo_avoid", "goal": b.waypoint_pos((st[0], st[1]), 2.0)}
        for key, lo, hi, edges in (("clearance", 0.4, 0.7, [0.0, 5.0]), ("speed", 0.1, 0.5, [0.01, 5.0]),
                                   ("gain", 0.5, 3.0, [0.01, 50.0]), ("tolerance", 0.01, 0.05, [0.001, 1.0])):
            if b.d.p(0.3):
                c[key] = b.pick(lambda: q(b.d.u(lo, hi)), edges)
        r["controller"] = c
        b.feat("controller:vstereo_avoid")
    elif ctl == "waypoint":
        r["controller"] = b.waypoint(st, speed=q(b.d.u(0.1, 0.4)))
    else:
        r["controller"] = b.scripted()
    b.feat("stage:vstereo")
    return r, st


def family_vstereo(b):
    b.set_world("vertical_stereo_field")
    b.ball_radius = b.pick(lambda: 0.075, [0.5, 0.01, 0.11])
    b.set_time(b.pick(lambda: b.d.u(0.4, 2.0), [0.05, 3.0]))
    robot, st = vstereo_robot(b)
    b.robots.append(robot)
    r = b.ball_radius
    kind = b.d.weighted([("held_grid", 30), ("held_positions", 30), ("free", 40)])
    grid = None
    if kind == "held_grid":
        # Table 1's grid, cut to what the duration holds: count * every_s <= duration + every_s.
        every = q(b.d.u(0.2, 0.5))
        cells = int((b.duration + every) / every + 1e-9)
        az = [0.0, 90.0] if cells >= 4 and b.d.p(0.5) else [0.0]
        l_n = max(1, min(3, cells // len(az)))
        z_n = max(1, min(2, cells // (len(az) * l_n)))
        if l_n * z_n * len(az) * every > b.duration + every:
            l_n, z_n, az = 1, 1, [0.0]
        # The nearest node clear of the body (half-diagonal 0.283 m) by more than the radius.
        l0 = qa(max(0.6, 0.3 + r + 0.02))
        step = 0.2
        # Z above the lower viewpoint, the centre at least a radius above the floor.
        lower_z = robot["cameras"][0]["pose"]["position"][2]
        z0 = 0.0 if lower_z >= r else qa(r - lower_z + 0.001)
        grid = {"every_s": every, "settle_s": q(every * 0.4), "hold": True,
                "grid": {"L": [l0, qa(l0 + step * (l_n - 1)), step], "Z": [z0, qa(z0 + 0.1 * (z_n - 1)), 0.1],
                         "azimuths_deg": az, "robot": robot["name"], "camera": "lower"}}
        # Nothing else may stand where the ball will be held.
        b.placer.add(st[0], st[1], l0 + step * (l_n - 1) + r + 0.3)
        b.feat("ball_placements:grid", "ball_hold")
    add_plain_robots(b, b.d.weighted([(0, 70), (1, 20), (2, 10)]), area=(-4.5, 4.5, -3.0, 3.0), cameras=False)
    add_occluders(b, b.d.weighted([(0, 40), (1, 35), (2, 25)]), area=(-4.5, 4.5, -3.0, 3.0))
    props = []
    ball = {"radius": r}
    yaw = math.radians(st[2])
    if grid is not None:
        ball["placements"] = grid
    elif kind == "held_positions":
        positions = []
        every = q(b.d.u(0.3, 1.0))
        n = max(1, min(3, int(b.duration / every)))
        while n * every > b.duration + every and n > 1:
            n -= 1
        for _ in range(n):
            for _try in range(30):
                d_, a_ = b.d.u(0.7, 1.6), b.d.u(-math.pi, math.pi)
                x, y = qa(st[0] + d_ * math.cos(a_)), qa(st[1] + d_ * math.sin(a_))
                if -4.8 < x < 4.8 and -3.3 < y < 3.3 and b.placer.clear(x, y, r + 0.05, 0.05):
                    break
            else:
                continue
            zc = q(b.d.u(r, 1.0))
            if zc > r + 0.02 and b.d.p(0.6):
                h = q(zc - r)
                props.append({"cylinder": {"name": b.name("stand"), "position": [x, y, q(h / 2)], "radius": 0.01,
                                           "height": h, "colour": "grey"}})
            b.placer.add(x, y, r + 0.05)
            positions.append([x, y, zc])
        if positions:
            ball["placements"] = {"every_s": every, "hold": True, "positions": positions}
            if b.d.p(0.5):
                ball["placements"]["settle_s"] = q(every * 0.3)
            b.feat("ball_placements:positions", "ball_hold")
        else:
            kind = "free"
    if kind == "free":
        ball.update({k: v for k, v in b.free_ball([robot["name"]], world_ball=False).items() if k != "radius"})
    common_tail(b, ball, props or None, approach=False)
    if b.d.p(0.4):
        b.doc["approach_metrics"] = [{"name": "vstereo.drive", "robot": robot["name"], "goal": b.waypoint_pos()}]
        b.feat("approach_metrics")
    if b.d.p(0.35):
        objects = ["ball"] + [o["name"] for o in b.occluders] + \
                  [p[next(iter(p))]["name"] for p in props][:2] + [x["name"] for x in b.robots[1:2]]
        om = {"name": "vstereo.objects_run", "estimate": "vstereo.objects", "robot": robot["name"],
              "objects": objects}
        if b.d.p(0.4):
            om["gate"] = b.pick(lambda: q(b.d.u(0.1, 0.5)), [10.0, 1e-4])
        if b.d.p(0.4):
            lo = q(b.d.u(0.0, 1.0))
            om["range"] = [lo, b.pick(lambda: q(lo + b.d.u(0.5, 3.0)), [100.0])]
        b.doc["object_metrics"] = [om]
        b.feat("object_metrics")
    if grid is not None and b.d.p(0.5) or b.d.p(0.15):
        b.doc["grid_metrics"] = [{"name": "vstereo.grid", "estimate": "vstereo.obstacle", "robot": robot["name"],
                                  "camera": "lower", "L": [0.2, 1.8, 0.2], "Z": [0.0, 0.7, 0.1]}]
        b.feat("grid_metrics")
    for key in ("grid_metrics", "approach_metrics", "object_metrics"):
        if key in b.doc:
            tail = {k: b.doc.pop(k) for k in ("metrics", "frames", "expect") if k in b.doc}
            v = b.doc.pop(key)
            b.doc[key] = v
            b.doc.update(tail)


FAMILIES = [
    ("msl_open", family_msl_open, 20),
    ("empty", family_empty, 9),
    ("long", family_long, 3),
    ("tiny", family_tiny, 4),
    ("sun2004", family_sun2004, 11),
    ("stuttgart", family_stuttgart, 13),
    ("keeper", family_keeper, 6),
    ("museum_gamallo", family_museum, 18),
    ("vstereo", family_vstereo, 16),
]


def build(seed, index):
    """(family, scenario dict, features, estimated cost s) of scenario `index` of `seed`."""
    b = Builder(seed, index)
    family = b.d.weighted([(name, w) for name, _, w in FAMILIES])
    fn = dict((name, f) for name, f, _ in FAMILIES)[family]
    fn(b)
    doc = b.finish(family)
    if b.edge:
        b.feat("edge_scenario")
    b.feat("robots:%d" % len(b.robots))
    return family, doc, sorted(b.features), b.cost()


FRONT_POSE_FILE = """# written by scripts/soak.py: a camera-pose file (format omnisim_camera_pose) for a `front` camera
format: omnisim_camera_pose
camera: front
robot: rfc1
pose: {position: [0.25, 0.0, 0.5], rpy_deg: [-90.0, 0.5, -90.5]}
"""


def write_if_changed(path, text):
    if os.path.exists(path):
        with open(path, "r", encoding="utf-8") as f:
            if f.read() == text:
                return
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as f:
        f.write(text)
    os.replace(tmp, path)


def generate(seed, count, out):
    """Writes DIR/NNNN.yaml, DIR/cameras/*.yaml and DIR/manifest.json; returns the manifest."""
    os.makedirs(os.path.join(out, "cameras"), exist_ok=True)
    for name, (file, cam, text) in sorted(CAMERAS.items()):
        if text is not None:
            write_if_changed(os.path.join(out, file), text)
    write_if_changed(os.path.join(out, "cameras", "soak_front_pose.yaml"), FRONT_POSE_FILE)
    manifest = {"seed": seed, "count": count, "scenarios": []}
    for k in range(count):
        family, doc, features, cost = build(seed, k)
        header = ["# omnisim soak (scripts/soak.py, issue 19): seed %d, scenario %d, family %s" % (seed, k, family),
                  "# covers: " + ", ".join(features),
                  "# omnisim run %04d.yaml --out runs/%04d" % (k, k)]
        text = "\n".join(header + y_block(doc)) + "\n"
        write_if_changed(os.path.join(out, "%04d.yaml" % k), text)
        manifest["scenarios"].append({"index": k, "file": "%04d.yaml" % k, "family": family,
                                      "features": features, "estimated_s": round(cost, 3)})
    write_if_changed(os.path.join(out, "manifest.json"), json.dumps(manifest, indent=1, sort_keys=True) + "\n")
    return manifest


# ------------------------------------------------------------------------------------------------
# Running and checking.

NONFINITE = re.compile(rb"(?<![A-Za-z0-9_])[+-]?(?:nan|inf|infinity)(?![A-Za-z0-9_])", re.IGNORECASE)
NULL_METRIC = re.compile(rb'"([^"]+)"\s*:\s*null')
CHECKED_EXTENSIONS = (".csv", ".json", ".yaml", ".yml")
# Metrics whose names say they are wall-clock times (besides timing.*): a `*_ms` part.
WALL_CLOCK_NAME = re.compile(r"(^|\.)[a-z0-9_]*_ms(\.|$)")


def run_one(omnisim, scenario, out_dir, log_base, timeout):
    """Runs one scenario; returns (exit code or 'signal N' or 'timeout', wall seconds)."""
    if os.path.lexists(out_dir):
        shutil.rmtree(out_dir)
    t0 = time.monotonic()
    with open(log_base + ".out", "wb") as out, open(log_base + ".err", "wb") as err:
        try:
            p = subprocess.run([omnisim, "run", scenario, "--out", out_dir, "--no-progress"], stdout=out,
                               stderr=err, stdin=subprocess.DEVNULL, timeout=timeout)
            code = p.returncode
        except subprocess.TimeoutExpired:
            code = "timeout"
    wall = time.monotonic() - t0
    if isinstance(code, int) and code < 0:
        code = "signal %d" % -code
    return code, wall


def output_files(folder):
    out = []
    for root, dirs, files in os.walk(folder):
        dirs.sort()
        for f in sorted(files):
            full = os.path.join(root, f)
            out.append(os.path.relpath(full, folder))
    return out


def check_outputs(folder):
    """(files with nan/inf tokens {file: [tokens]}, null metrics, physics resets, stage nan counts)."""
    nonfinite, nulls, resets, stage_nan = {}, [], None, {}
    if not os.path.isdir(folder):
        return nonfinite, nulls, resets, stage_nan
    for rel in output_files(folder):
        if not rel.lower().endswith(CHECKED_EXTENSIONS):
            continue
        with open(os.path.join(folder, rel), "rb") as f:
            data = f.read()
        hits = NONFINITE.findall(data)
        if hits:
            nonfinite[rel] = sorted(set(h.decode("ascii", "replace") for h in hits))[:5]
        if rel == "metrics.json":
            nulls = [m.decode("utf-8", "replace") for m in NULL_METRIC.findall(data)]
            try:
                metrics = json.loads(data.decode("utf-8")).get("metrics", {})
            except ValueError:
                metrics = {}
                nonfinite.setdefault(rel, []).append("(not JSON)")
            resets = metrics.get("run.physics_resets")
            for name, value in metrics.items():
                if name.endswith("nan_count") and isinstance(value, (int, float)) and value > 0:
                    stage_nan[name] = value
    return nonfinite, nulls, resets, stage_nan


def metric_lines(data):
    """metrics.json's lines without the timing.* ones (docs/scenarios.md, "Determinism")."""
    return [l for l in data.split(b"\n") if not l.strip().startswith(b'"timing.')]


def compare_runs(a, b):
    """(identical, wall-clock names that differed, first differences): every file byte for byte,
    metrics.json without its timing.* lines; differences only in `*_ms` metrics are wall-clock."""
    fa, fb = output_files(a) if os.path.isdir(a) else [], output_files(b) if os.path.isdir(b) else []
    diffs, wall = [], set()
    if fa != fb:
        diffs.append("file lists differ: only in the first run %s, only in the rerun %s" %
                     (sorted(set(fa) - set(fb))[:5], sorted(set(fb) - set(fa))[:5]))
    for rel in sorted(set(fa) & set(fb)):
        with open(os.path.join(a, rel), "rb") as f:
            da = f.read()
        with open(os.path.join(b, rel), "rb") as f:
            db = f.read()
        if da == db:
            continue
        if rel == "metrics.json":
            la, lb = metric_lines(da), metric_lines(db)
            if la == lb:
                continue
            names = set()
            other = False
            if len(la) == len(lb):
                for x, y in zip(la, lb):
                    if x != y:
                        m = re.match(rb'\s*"([^"]+)"', x)
                        name = m.group(1).decode() if m else ""
                        if name and WALL_CLOCK_NAME.search(name):
                            names.add(name)
                        else:
                            other = True
                            diffs.append("metrics.json: %s | %s" % (x.decode("utf-8", "replace").strip(),
                                                                     y.decode("utf-8", "replace").strip()))
            else:
                other = True
                diffs.append("metrics.json: %d lines against %d" % (len(la), len(lb)))
            wall |= names
            if not other:
                continue
        else:
            diffs.append("%s differs (%d against %d bytes)" % (rel, len(da), len(db)))
    return not diffs, sorted(wall), diffs[:8]


def tail(path, n=2000):
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError:
        return ""
    return data[-n:].decode("utf-8", "replace")


def omnisim_path(given):
    path = given if os.path.isabs(given) else os.path.join(REPO_ROOT, given)
    if not (os.path.isfile(path) and os.access(path, os.X_OK)):
        # Relative to the current folder too, as a user would type it.
        if os.path.isfile(given) and os.access(given, os.X_OK):
            return os.path.abspath(given)
        sys.exit("soak.py: no omnisim program at %s (build it, or give --omnisim PATH)" % path)
    return path


def classify(code):
    if code in (0, 1):
        return "ok"
    if code == 2:
        return "generator_bug"
    return "crash"


def table(rows, header):
    widths = [max(len(str(x)) for x in col) for col in zip(header, *rows)]
    line = "  ".join("%-*s" % (w, h) for w, h in zip(widths, header)).rstrip()
    out = [line, "  ".join("-" * w for w in widths)]
    for r in rows:
        out.append("  ".join("%-*s" % (w, str(x)) for w, x in zip(widths, r)).rstrip())
    return "\n".join(out)


def command_run(args):
    omnisim = omnisim_path(args.omnisim)
    out = os.path.abspath(args.out)
    os.makedirs(out, exist_ok=True)
    t_start = time.monotonic()
    started = time.strftime("%Y-%m-%d %H:%M:%S %Z")
    load_start = list(os.getloadavg())
    manifest = generate(args.seed, args.count, out)
    t_generated = time.monotonic()
    for sub in ("runs", "reruns", "logs"):
        os.makedirs(os.path.join(out, sub), exist_ok=True)
    records = [None] * args.count

    def one(k):
        scen = os.path.join(out, "%04d.yaml" % k)
        run_dir = os.path.join(out, "runs", "%04d" % k)
        code, wall = run_one(omnisim, scen, run_dir, os.path.join(out, "logs", "%04d" % k), args.timeout)
        nonfinite, nulls, resets, stage_nan = check_outputs(run_dir)
        s = manifest["scenarios"][k]
        rec = {"index": k, "file": scen, "family": s["family"], "exit": code, "wall_s": round(wall, 3),
               "estimated_s": s["estimated_s"], "nonfinite_files": nonfinite, "null_metrics": nulls,
               "physics_resets": resets, "stage_nan_counts": stage_nan}
        if classify(code) != "ok":
            rec["stderr_tail"] = tail(os.path.join(out, "logs", "%04d.err" % k))
        return rec

    done = 0
    progress = sys.stderr.isatty() or args.progress
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        for rec in pool.map(one, range(args.count)):
            records[rec["index"]] = rec
            done += 1
            bad = classify(rec["exit"]) != "ok" or rec["nonfinite_files"] or rec["null_metrics"] or \
                (rec["physics_resets"] or 0) > 0 or rec["stage_nan_counts"]
            if bad:
                print("scenario %04d (%s): exit %s%s%s%s%s" % (
                    rec["index"], rec["family"], rec["exit"],
                    ", nan/inf in %s" % sorted(rec["nonfinite_files"]) if rec["nonfinite_files"] else "",
                    ", null metrics %s" % rec["null_metrics"][:5] if rec["null_metrics"] else "",
                    ", %s physics resets" % rec["physics_resets"] if (rec["physics_resets"] or 0) > 0 else "",
                    ", stage NaN counts %s" % rec["stage_nan_counts"] if rec["stage_nan_counts"] else ""),
                    file=sys.stderr, flush=True)
            if progress and (done % 25 == 0 or done == args.count):
                print("  %d / %d run, %.0f s" % (done, args.count, time.monotonic() - t_start), file=sys.stderr,
                      flush=True)
    t_runs = time.monotonic()

    # Reruns of a sample chosen from the seed alone.
    pick = Draw("omnisim-soak-rerun:%d" % args.seed)
    sample = sorted(pick.sample(range(args.count), min(args.rerun, args.count)))
    reruns = []
    for k in sample:
        scen = os.path.join(out, "%04d.yaml" % k)
        rerun_dir = os.path.join(out, "reruns", "%04d" % k)
        code, wall = run_one(omnisim, scen, rerun_dir, os.path.join(out, "logs", "%04d.rerun" % k), args.timeout)
        same, wall_names, diffs = compare_runs(os.path.join(out, "runs", "%04d" % k), rerun_dir)
        same = same and code == records[k]["exit"]
        if code != records[k]["exit"]:
            diffs = ["exit %s, then %s" % (records[k]["exit"], code)] + diffs
        reruns.append({"index": k, "identical": same, "exit": code, "wall_s": round(wall, 3),
                       "wall_clock_metrics_outside_timing": wall_names, "differences": diffs})
        if not same:
            print("rerun %04d differs: %s" % (k, "; ".join(diffs)), file=sys.stderr, flush=True)
    t_end = time.monotonic()

    with open(omnisim, "rb") as f:
        binary_sha = hashlib.sha256(f.read()).hexdigest()
    conditions = {"omnisim_sha256": binary_sha, "cpus": os.cpu_count(), "python": sys.version.split()[0],
                  "load_average_start": load_start, "load_average_end": list(os.getloadavg()),
                  "started": started, "ended": time.strftime("%Y-%m-%d %H:%M:%S %Z")}
    summary = summarize(args, omnisim, out, manifest, records, reruns,
                        {"generate_s": t_generated - t_start, "runs_s": t_runs - t_generated,
                         "reruns_s": t_end - t_runs, "total_s": t_end - t_start}, conditions)
    with open(os.path.join(out, "summary.json"), "w", encoding="utf-8") as f:
        json.dump(summary, f, indent=1, sort_keys=True)
        f.write("\n")
    print(summary["text"])
    return 0 if summary["passed"] else 1


def summarize(args, omnisim, out, manifest, records, reruns, times, conditions):
    codes = {}
    for r in records:
        codes[str(r["exit"])] = codes.get(str(r["exit"]), 0) + 1
    crashes = [r for r in records if classify(r["exit"]) == "crash"]
    gen_bugs = [r for r in records if classify(r["exit"]) == "generator_bug"]
    nonfinite = [r for r in records if r["nonfinite_files"]]
    nulls = [r for r in records if r["null_metrics"]]
    resets = [r for r in records if (r["physics_resets"] or 0) > 0]
    no_resets_metric = [r for r in records if classify(r["exit"]) == "ok" and r["physics_resets"] is None]
    stage_nan = [r for r in records if r["stage_nan_counts"]]
    identical = [x for x in reruns if x["identical"]]
    wall_names = sorted(set(n for x in reruns for n in x["wall_clock_metrics_outside_timing"]))
    slowest = sorted(records, key=lambda r: -r["wall_s"])[:5]
    families = {}
    for r in records:
        f = families.setdefault(r["family"], {"runs": 0, "wall_s": 0.0, "exit_1": 0, "failed": 0})
        f["runs"] += 1
        f["wall_s"] += r["wall_s"]
        f["exit_1"] += r["exit"] == 1
        f["failed"] += classify(r["exit"]) != "ok"
    coverage = {}
    for s in manifest["scenarios"]:
        for feat in s["features"]:
            coverage[feat] = coverage.get(feat, 0) + 1
    passed = not (crashes or gen_bugs or nonfinite or nulls or resets or stage_nan or no_resets_metric) and \
        len(identical) == len(reruns)
    total_wall = sum(r["wall_s"] for r in records)
    rows = [
        ("scenarios run", len(records)),
        ("exit codes", ", ".join("%s: %d" % (k, v) for k, v in sorted(codes.items()))),
        ("crashes (exit 3/4/5, signal, timeout)", len(crashes)),
        ("refused (exit 2: generator bugs)", len(gen_bugs)),
        ("runs with nan/inf in an output file", len(nonfinite)),
        ("runs with a null (non-finite) metric", len(nulls)),
        ("runs with physics resets > 0", len(resets)),
        ("runs with a stage NaN count > 0", len(stage_nan)),
        ("reruns byte-identical", "%d of %d" % (len(identical), len(reruns))),
        ("wall-clock metrics outside timing.*", ", ".join(wall_names) if wall_names else "none"),
        ("wall time: runs (sum of omnisim runs)", "%.1f s (mean %.2f s)" % (total_wall, total_wall / max(1, len(records)))),
        ("wall time: whole soak", "%.1f s (generate %.1f, runs %.1f, reruns %.1f)" % (
            times["total_s"], times["generate_s"], times["runs_s"], times["reruns_s"])),
        ("slowest 5", ", ".join("%04d %s %.1f s" % (r["index"], r["family"], r["wall_s"]) for r in slowest)),
    ]
    text = ["", "omnisim soak: seed %d, %d scenarios, %d reruns, --jobs %d, %s (sha256 %s)" % (
        args.seed, args.count, len(reruns), args.jobs, omnisim, conditions["omnisim_sha256"][:16]),
            "%s to %s, %s CPUs, load average %.2f at the start, %.2f at the end; Python %s" % (
                conditions["started"], conditions["ended"], conditions["cpus"], conditions["load_average_start"][0],
                conditions["load_average_end"][0], conditions["python"]), ""]
    text.append(table(rows, ("check", "result")))
    text.append("")
    text.append(table([(k, v["runs"], v["exit_1"], v["failed"], "%.1f" % v["wall_s"], "%.2f" % (v["wall_s"] / v["runs"]))
                       for k, v in sorted(families.items())],
                      ("family", "runs", "exit 1", "failed", "wall s", "mean s")))
    text.append("")
    text.append("coverage (scenarios with each feature):")
    items = sorted(coverage.items())
    text.append("  " + "\n  ".join("%s %d" % (k, v) for k, v in items))
    failures = crashes + gen_bugs + nonfinite + nulls + resets + stage_nan + no_resets_metric
    if failures:
        text.append("")
        text.append("failures (scenario file, exit, symptom):")
        seen = set()
        for r in failures:
            if r["index"] in seen:
                continue
            seen.add(r["index"])
            sym = []
            if classify(r["exit"]) != "ok":
                sym.append("exit %s: %s" % (r["exit"], (r.get("stderr_tail") or "").strip().splitlines()[-1:]))
            if r["nonfinite_files"]:
                sym.append("nan/inf %s" % r["nonfinite_files"])
            if r["null_metrics"]:
                sym.append("null metrics %s" % r["null_metrics"][:6])
            if (r["physics_resets"] or 0) > 0:
                sym.append("physics resets %s" % r["physics_resets"])
            if r["stage_nan_counts"]:
                sym.append("stage NaN counts %s" % r["stage_nan_counts"])
            if classify(r["exit"]) == "ok" and r["physics_resets"] is None:
                sym.append("no run.physics_resets in metrics.json")
            text.append("  %s: %s" % (r["file"], "; ".join(sym)))
    bad_reruns = [x for x in reruns if not x["identical"]]
    if bad_reruns:
        text.append("")
        text.append("reruns that differ:")
        for x in bad_reruns:
            text.append("  %04d.yaml: %s" % (x["index"], "; ".join(x["differences"])))
    text.append("")
    text.append("PASSED" if passed else "FAILED")
    return {"seed": args.seed, "count": args.count, "omnisim": omnisim, "out": out, "passed": passed,
            "conditions": conditions,
            "exit_codes": codes, "crashes": [r["index"] for r in crashes],
            "generator_bugs": [r["index"] for r in gen_bugs], "nonfinite": [r["index"] for r in nonfinite],
            "null_metrics": [r["index"] for r in nulls], "physics_resets": [r["index"] for r in resets],
            "stage_nan": [r["index"] for r in stage_nan], "reruns": reruns,
            "reruns_identical": len(identical), "wall_clock_metrics_outside_timing": wall_names,
            "times_s": {k: round(v, 2) for k, v in times.items()}, "runs_wall_s": round(total_wall, 2),
            "slowest": [{"index": r["index"], "family": r["family"], "wall_s": r["wall_s"]} for r in slowest],
            "families": families, "coverage": coverage, "records": records, "text": "\n".join(text)}


def command_generate(args):
    m = generate(args.seed, args.count, os.path.abspath(args.out))
    fam = {}
    for s in m["scenarios"]:
        fam[s["family"]] = fam.get(s["family"], 0) + 1
    est = sum(s["estimated_s"] for s in m["scenarios"])
    print("wrote %d scenarios to %s (%s); estimated %.0f s of omnisim runs" % (
        args.count, args.out, ", ".join("%s %d" % kv for kv in sorted(fam.items())), est))
    return 0


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="soak.py", formatter_class=argparse.RawDescriptionHelpFormatter,
        description=__doc__.split("\n\n", 1)[1] if __doc__ else "")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    g = sub.add_parser("generate", help="write N seeded random scenario files DIR/NNNN.yaml",
                       description="Writes N scenario files DIR/NNNN.yaml drawn from (S, index) alone, the "
                                   "camera files they use (DIR/cameras/) and DIR/manifest.json.")
    g.add_argument("--seed", type=int, required=True, help="the soak's seed S (any integer >= 0)")
    g.add_argument("--count", type=int, required=True, help="how many scenarios (N)")
    g.add_argument("--out", required=True, help="the folder DIR")
    r = sub.add_parser("run", help="generate, run each through omnisim, check, rerun a sample, summarize",
                       description="Generates into DIR, runs each scenario with `omnisim run DIR/NNNN.yaml --out "
                                   "DIR/runs/NNNN`, checks exit codes (0 or 1), nan/inf tokens and null metrics in "
                                   "every CSV/JSON/YAML output, run.physics_resets == 0 and stage NaN counters, "
                                   "reruns --rerun scenarios into DIR/reruns/ and compares every output byte for "
                                   "byte (metrics.json without timing.*), prints a summary and writes "
                                   "DIR/summary.json. Exit status 0 only if every check passes.")
    r.add_argument("--seed", type=int, required=True, help="the soak's seed S")
    r.add_argument("--count", type=int, required=True, help="how many scenarios (N)")
    r.add_argument("--out", required=True, help="the folder DIR")
    r.add_argument("--jobs", type=int, default=1, help="omnisim runs at a time (default 1)")
    r.add_argument("--rerun", type=int, default=20, help="scenarios to run twice and compare (default 20)")
    r.add_argument("--omnisim", default="build/omnisim",
                   help="the omnisim program (default build/omnisim, relative to the repository root)")
    r.add_argument("--timeout", type=float, default=600.0, help="seconds before a run counts as hung (default 600)")
    r.add_argument("--progress", action="store_true", help="report progress on stderr even when it is not a terminal")
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 2
    if args.count < 0 or args.seed < 0:
        parser.error("--seed and --count must be >= 0")
    if args.command == "generate":
        return command_generate(args)
    if args.jobs < 1 or args.rerun < 0:
        parser.error("--jobs must be >= 1 and --rerun >= 0")
    return command_run(args)


if __name__ == "__main__":
    sys.exit(main())
