#!/usr/bin/env python3
"""Checks the ball positions of scenarios/stuttgart_static.yaml: every one inside the front
camera's view (with a margin) and hidden by no stand from either camera.

    python3 scripts/stuttgart_static_layout.py

Reads the `placements.positions` and `props` of the scenario (a plain-text scan of the
lines this file's layout uses) and casts rays from each camera's viewpoint (the omni mirror's
focus 0.80 m above the robot's centre, the front camera 0.25 m ahead and 0.50 m up, as the
scenario mounts them) to 16 points around the ball's outline, against every other stand (a
vertical cylinder). Exit status 1 when a position fails.
"""
import math
import re
import sys

SCENARIO = "scenarios/stuttgart_static.yaml"
BALL_R = 0.11
ROBOT = (-3.0, 0.0)  # the robot's start, facing +x
CAMERAS = [(0.0, 0.0, 0.80), (0.25, 0.0, 0.50)]  # robot frame
FRONT_HALF_FOV_DEG = (32.6, 25.6)  # cameras/stuttgart_front.yaml: 640 x 480 at f = 500 px
MARGIN_DEG = 2.0


def read_layout(path):
    balls, stands = [], []
    for line in open(path):
        m = re.match(r"\s*- \[(-?[\d.]+), (-?[\d.]+)(?:, (-?[\d.]+))?\]", line)
        if m:
            z = float(m.group(3)) if m.group(3) else BALL_R
            balls.append((float(m.group(1)) - ROBOT[0], float(m.group(2)) - ROBOT[1], z))
        m = re.search(r"cylinder: \{name: (\w+), position: \[(-?[\d.]+), (-?[\d.]+), (-?[\d.]+)\], "
                      r"radius: ([\d.]+), height: ([\d.]+)", line)
        if m:
            stands.append((float(m.group(2)) - ROBOT[0], float(m.group(3)) - ROBOT[1],
                           float(m.group(5)), float(m.group(6))))
    return balls, stands


def in_front_view(p):
    x, y, z = p[0] - CAMERAS[1][0], p[1], p[2]
    r = math.hypot(x, y)
    size = math.degrees(math.asin(BALL_R / math.sqrt(r * r + (CAMERAS[1][2] - z) ** 2)))
    across = abs(math.degrees(math.atan2(y, x))) + size
    up = abs(math.degrees(math.atan2(CAMERAS[1][2] - z, r))) + size
    return across < FRONT_HALF_FOV_DEG[0] - MARGIN_DEG and up < FRONT_HALF_FOV_DEG[1] - MARGIN_DEG


def hidden(p, stands):
    for c in CAMERAS:
        v = [p[i] - c[i] for i in range(3)]
        n = math.sqrt(sum(a * a for a in v))
        v = [a / n for a in v]
        a = [-v[1], v[0], 0.0]
        na = math.hypot(a[0], a[1])
        a = [q / na for q in a]
        b = [v[1] * a[2] - v[2] * a[1], v[2] * a[0] - v[0] * a[2], v[0] * a[1] - v[1] * a[0]]
        for k in range(16):
            th = 2 * math.pi * k / 16
            q = [p[i] + BALL_R * 1.05 * (math.cos(th) * a[i] + math.sin(th) * b[i]) for i in range(3)]
            for sx, sy, sr, top in stands:
                if math.hypot(p[0] - sx, p[1] - sy) < 1e-3:
                    continue  # the ball's own stand
                for i in range(1, 400):
                    t = i / 400
                    pt = [c[j] + t * (q[j] - c[j]) for j in range(3)]
                    if 0.0 <= pt[2] <= top and math.hypot(pt[0] - sx, pt[1] - sy) < sr * 1.5:
                        return True
    return False


def main():
    balls, stands = read_layout(SCENARIO)
    failed = 0
    for i, p in enumerate(balls):
        d, phi = math.hypot(p[0], p[1]), math.degrees(math.atan2(p[1], p[0]))
        ok_view, ok_clear = in_front_view(p), not hidden(p, stands)
        failed += not (ok_view and ok_clear)
        print(f"{i:2d}: d {d:4.2f} m  phi {phi:+5.1f} deg  h {p[2]:4.2f} m  "
              f"{'in view' if ok_view else 'OUT OF VIEW'}  {'clear' if ok_clear else 'HIDDEN'}")
    print(f"{len(balls)} positions, {len(stands)} stands, {failed} failing")
    return 1 if failed or len(balls) != 14 else 0


if __name__ == "__main__":
    sys.exit(main())
