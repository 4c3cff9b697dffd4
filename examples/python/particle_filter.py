"""A particle-filter localizer written in Python, on Sun et al.'s landmarks (docs/python.md).

The perception is the C++ stage `sun2004` (goals and corner posts in the conical mirror's
image, as omnisim.Detection: label, sensor-frame direction, range on the floor); this estimator
is Python: particles moved by the wheel odometry's increments with noise, weighted by each
landmark's bearing and range, resampled when the effective sample size falls below half. The
map is the field's, given as `params` (the goals' centres and the corner posts by colour).
"""
import math

import numpy as np

import omnisim


def wrap(a):
    return (a + np.pi) % (2.0 * np.pi) - np.pi


class ParticleFilter:
    def __init__(self, context, params):
        self.rng = np.random.default_rng(context.seed)
        self.n = int(params.get("particles", 500))
        self.bearing_sigma = math.radians(float(params.get("bearing_sigma_deg", 3.0)))
        self.range_sigma = float(params.get("range_sigma_fraction", 0.15))
        self.odometry_sigma = float(params.get("odometry_sigma", 0.02))  # m and rad per tick
        self.landmarks = {k: np.array(v, dtype=float) for k, v in params["landmarks"].items()}
        self.name = params.get("name", "pf")
        start = context.known_world_T_robot_start
        self.particles = np.column_stack([
            start.x + self.rng.normal(0.0, 0.1, self.n),
            start.y + self.rng.normal(0.0, 0.1, self.n),
            start.yaw + self.rng.normal(0.0, math.radians(3.0), self.n)])
        self.weights = np.full(self.n, 1.0 / self.n)
        self.last_odom = None
        # Each camera's mount yaw, to turn sensor-frame bearings into robot-frame ones.
        self.sensor_yaw = {c.name: math.atan2(c.robot_T_sensor[1, 0], c.robot_T_sensor[0, 0])
                           for c in context.cameras}
        self.updates = 0

    def predict(self, odom):
        if self.last_odom is not None:
            delta = self.last_odom.inverse() * odom  # robot-frame increment
            moved = math.hypot(delta.x, delta.y) + abs(delta.yaw)
            sigma = self.odometry_sigma * moved + 1e-4
            x, y, yaw = self.particles.T
            dx = delta.x + self.rng.normal(0.0, sigma, self.n)
            dy = delta.y + self.rng.normal(0.0, sigma, self.n)
            dyaw = delta.yaw + self.rng.normal(0.0, sigma, self.n)
            c, s = np.cos(yaw), np.sin(yaw)
            self.particles = np.column_stack([x + c * dx - s * dy, y + s * dx + c * dy, wrap(yaw + dyaw)])
        self.last_odom = odom

    def weigh(self, perception):
        log_w = np.log(self.weights + 1e-300)
        used = 0
        for d in perception.detections:
            candidates = [v for k, v in self.landmarks.items() if k == d.label or k.startswith(d.label + "/")]
            if not candidates:
                continue
            bearing = math.atan2(d.sensor_direction[1], d.sensor_direction[0]) + self.sensor_yaw[perception.camera]
            best = None
            for lm in candidates:
                dx = lm[0] - self.particles[:, 0]
                dy = lm[1] - self.particles[:, 1]
                e = wrap(np.arctan2(dy, dx) - self.particles[:, 2] - bearing)
                ll = -0.5 * (e / self.bearing_sigma) ** 2
                if d.range is not None:
                    r = np.hypot(dx, dy)
                    ll = ll - 0.5 * ((r - d.range) / (self.range_sigma * max(d.range, 0.3))) ** 2
                best = ll if best is None else np.maximum(best, ll)
            log_w += best
            used += 1
        if used == 0:
            return
        log_w -= log_w.max()
        w = np.exp(log_w)
        self.weights = w / w.sum()
        self.updates += 1
        if 1.0 / np.sum(self.weights ** 2) < self.n / 2:
            positions = (self.rng.random() + np.arange(self.n)) / self.n
            idx = np.minimum(np.searchsorted(np.cumsum(self.weights), positions), self.n - 1)
            self.particles = self.particles[idx]
            self.weights = np.full(self.n, 1.0 / self.n)

    def mean(self):
        w = self.weights
        yaw = math.atan2(np.sum(w * np.sin(self.particles[:, 2])), np.sum(w * np.cos(self.particles[:, 2])))
        return omnisim.Pose2(float(np.sum(w * self.particles[:, 0])), float(np.sum(w * self.particles[:, 1])), yaw)

    def update(self, inp):
        self.predict(inp.odometry.odom_T_robot)
        scored = []
        for p in inp.perceptions:
            self.weigh(p)
            scored.append(omnisim.ScoredEstimate(name=self.name + ".pose", stamp=inp.t, world_T_robot=self.mean()))
        return omnisim.Estimate(stamp=inp.t, valid=True, world_T_robot=self.mean(), scored=scored)

    def metrics(self):
        return {self.name + ".updates": float(self.updates)}
