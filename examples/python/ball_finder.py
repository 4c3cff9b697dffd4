"""A ball finder written in Python, run by omnisim's closed loop (docs/python.md).

BallFinder (perception): OpenCV's HoughCircles on the orange of the image, the best circle's
centre unprojected through the frame's own camera model into a ray in the sensor frame.
BallOnFloor (localization): the robot's pose from its known start and the wheel odometry, and
the ball where the ray meets the plane of the ball's centre, reported for scoring as
`params.name` (the runner scores it against the truth at the frame's stamp).
"""
import cv2
import numpy as np

import omnisim


class BallFinder:
    def __init__(self, context, params):
        self.min_radius = int(params.get("min_radius_px", 2))
        self.max_radius = int(params.get("max_radius_px", 40))
        # Orange in OpenCV's HSV (H in [0, 180)).
        self.lower = np.array(params.get("hsv_low", [5, 120, 90]), dtype=np.uint8)
        self.upper = np.array(params.get("hsv_high", [22, 255, 255]), dtype=np.uint8)

    def process(self, frame):
        hsv = cv2.cvtColor(frame.image, cv2.COLOR_BGR2HSV)
        mask = cv2.inRange(hsv, self.lower, self.upper)
        mask = cv2.GaussianBlur(mask, (5, 5), 1.0)
        circles = cv2.HoughCircles(mask, cv2.HOUGH_GRADIENT, dp=1, minDist=20, param1=100,
                                   param2=6, minRadius=self.min_radius, maxRadius=self.max_radius)
        if circles is None:
            return []
        # The circle with the most orange inside.
        best, best_score = None, -1.0
        for u, v, r in circles[0]:
            disc = np.zeros_like(mask)
            cv2.circle(disc, (int(round(u)), int(round(v))), max(1, int(round(r))), 255, -1)
            score = float(mask[disc > 0].mean()) if (disc > 0).any() else 0.0
            if score > best_score:
                best, best_score = (float(u), float(v)), score
        directions, visible = frame.model.unproject(np.array([best]))
        if not visible[0]:
            return []
        return [omnisim.Detection(label="ball", pixel=np.array(best),
                                  sensor_direction=directions[0], score=best_score / 255.0)]


def pose_matrix(pose):
    """The 4 x 4 world_T_robot of a planar pose (the robot's base frame on the floor)."""
    c, s = np.cos(pose.yaw), np.sin(pose.yaw)
    m = np.eye(4)
    m[:2, :2] = [[c, -s], [s, c]]
    m[:2, 3] = [pose.x, pose.y]
    return m


class BallOnFloor:
    def __init__(self, context, params):
        self.world_T_odom = context.known_world_T_robot_start
        self.name = params["name"]
        self.ball_radius = float(params.get("ball_radius", 0.11))
        self.robot_T_sensor = {c.name: c.robot_T_sensor for c in context.cameras}
        self.found = 0

    def update(self, inp):
        world_T_robot = self.world_T_odom * inp.odometry.odom_T_robot
        estimate = omnisim.Estimate(stamp=inp.t, valid=True, world_T_robot=world_T_robot)
        scored = []
        for p in inp.perceptions:
            for d in p.detections:
                if d.label != "ball":
                    continue
                # The odometry now stands for the pose at the frame's stamp (the robot stands
                # still here; a moving robot would keep a pose history).
                world_T_sensor = pose_matrix(world_T_robot) @ self.robot_T_sensor[p.camera]
                origin = world_T_sensor[:3, 3]
                direction = world_T_sensor[:3, :3] @ d.sensor_direction
                if direction[2] >= -1e-6:
                    continue  # at or above the horizon: not on the floor
                t = (self.ball_radius - origin[2]) / direction[2]
                ball = origin + t * direction
                scored.append(omnisim.ScoredEstimate(name=self.name, stamp=p.stamp,
                                                     world_p_ball=ball[:2]))
                estimate.world_p_ball = ball
                self.found += 1
        estimate.scored = scored
        return estimate

    def metrics(self):
        return {self.name + ".frames_found": float(self.found)}
