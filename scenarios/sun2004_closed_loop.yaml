# Sun, Cao and Hong (2004) in closed loop: Jiaolong drives a waypoint course over the field on
# its own estimate, never on the truth. The localization starts without the start pose
# (global, from the first frames), the EKF fuses every frame's landmarks with the odometry,
# and the controller gets the fused pose carried to each tick by the odometry. Two opponents
# cross its path. Scored: the final and mean deviation from the course (control.goal_error_m,
# control.cross_track_error_m.*), and every estimate against the truth.
name: sun2004_closed_loop
description: "Sun 2004: a waypoint course driven on the robot's own fused estimate"
world: robocup_msl_2004
duration: 40
seed: 5
metrics: [localization, control, odometry, timing]

robots:
  - name: jiaolong
    team: cyan
    height: 0.45
    mast_height: 0.60
    mirror_radius: 0.06
    mirror_height: 0.025
    start: {position: [-4.5, -2.5], yaw_deg: 30}
    # Worn wheels: dead reckoning alone would end far off the course.
    odometry: {translation_variance_per_metre: 0.004, rotation_variance_per_radian: 0.004,
               wheel_radius_scale: 1.03}
    cameras:
      - {name: omni, file: cameras/sun2004_conical.yaml, pose: {position: [0, 0, 0.60]},
         rate_hz: 15, sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
    perception: {type: sun2004, colours: colours/sun2004_conical.yaml}
    localization: {type: sun2004, use: fused}
    processing_time: 0.067
    controller:
      type: waypoint
      speed: 1.2
      waypoints:
        - {position: [-1.0, -2.5], yaw_deg: 0}
        - {position: [1.5, 0.0], yaw_deg: 90}
        - {position: [4.0, 2.5], yaw_deg: 0}
        - {position: [4.0, -2.5], yaw_deg: 270}
        - {position: [0.0, 2.5], yaw_deg: 180}
        - {position: [-4.0, 2.5], yaw_deg: 180}
        - {position: [-4.5, 0.0], yaw_deg: 0}

occluders:
  - {name: magenta_1, team: magenta, start: {position: [0.0, -3.5]},
     motion: {type: path, speed: 0.7, waypoints: [{position: [0.0, 3.5]}, {position: [0.0, -3.5]}]}}
  - {name: magenta_2, team: magenta, start: {position: [3.0, 3.5]},
     motion: {type: path, speed: 0.5, waypoints: [{position: [3.0, -3.5]}, {position: [3.0, 3.5]}]}}

frames: {every: 60}
expect:
  control.courses_done: {min: 1}
  control.goal_error_m: {max: 0.10}
  control.cross_track_error_m.mean: {max: 0.10}
  sun2004.fused.position_error_m.mean: {max: 0.10}
