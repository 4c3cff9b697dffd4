"""Python stages for tests/python: each does what a C++ stage of the runner does, or fails."""
import numpy as np

import omnisim


class NoopPerception:
    """Finds nothing (as perception `none`), after checking what it is handed."""

    def __init__(self, context, params):
        self.frames = 0
        self.shapes = set()

    def process(self, frame):
        self.frames += 1
        self.shapes.add((frame.image.shape, frame.image.dtype.str, frame.image.flags.writeable))
        return None

    def metrics(self):
        return {}


class OdometryEstimator:
    """Dead reckoning from the known start pose: localization `odometry` (runner/builtins.cpp)."""

    def __init__(self, context, params):
        self.world_T_odom = context.known_world_T_robot_start

    def update(self, inp):
        return omnisim.Estimate(stamp=inp.odometry.stamp, valid=True,
                                world_T_robot=self.world_T_odom * inp.odometry.odom_T_robot)


class ConstantController:
    """One velocity command for the whole run (controller `scripted` with one entry at t = 0)."""

    def __init__(self, context, params):
        self.command_ = omnisim.Twist2(params["vx"], params["vy"], params["omega"])

    def command(self, inp):
        return self.command_


class RaisesAtFrame:
    """Divides by zero on frame `frame` of its camera."""

    def __init__(self, context, params):
        self.frame = params["frame"]

    def process(self, frame):
        if frame.index == self.frame:
            return 1 / 0
        return [omnisim.Detection(label="nothing", pixel=np.array([1.0, 2.0]))]


class CountingPerception:
    """Reports one metric: how many frames it saw."""

    def __init__(self, context, params):
        self.count = 0
        self.label = params["label"]

    def process(self, frame):
        self.count += 1
        return []

    def metrics(self):
        return {self.label + ".frames": float(self.count)}


class NoProcess:
    def __init__(self, context, params):
        pass
