# The default closed-loop scenario (./run.sh runs it): an RFC Stuttgart robot (seed 001: the
# hyperbolic omni camera and the front perspective camera, unsynchronized, 30 Hz each, with
# sensor noise) watches a ball 4.5 m away, which a chip kick sends flying towards it at t = 3 s.
# It tracks the ball from its rendered frames alone with the ballistic tracker
# (stuttgart.tracker: both cameras fused at their own stamps), drives to where the ball will
# land and meets it, while two opponents move about as occluders. Its own pose comes from the
# goals and corner posts in the omni image (Sun et al.'s landmark vision and EKF, from the known
# start), scored as stuttgart.pose. The printed metrics score the ball's estimate against the
# truth (stuttgart.*); trajectory.png draws both. docs/scenarios.md describes every key,
# docs/results/stuttgart.md the method.
name: default
description: "RFC Stuttgart robot, omni + front camera, tracks a chipped ball from its frames and meets it where it lands"
world: robocup_msl_2004
duration: 15
seed: 1
physics: {time_step: 0.001, output_interval: 0.01}

robots:
  # The body of scenes/msl_stuttgart.yaml: the mirror's focus F1 is 0.80 m above the floor.
  - name: rfc_1
    kind: msl
    team: magenta
    start: {position: [-4.0, -2.0], yaw_deg: 0}
    height: 0.60
    mast_height: 0.785
    mirror_radius: 0.037
    mirror_height: 0.0165
    cameras:
      - {name: omni, file: cameras/stuttgart_omni.yaml, pose: {position: [0, 0, 0.80]},
         rate_hz: 30, phase_s: 0, sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
      # OpenCV frame (x right, y down, z forward): looking along the robot's +x, 0.50 m up;
      # half a frame after the omni camera.
      - {name: front, file: cameras/stuttgart_front.yaml,
         pose: {position: [0.25, 0, 0.50], rpy_deg: [-90, 0, -90]}, rate_hz: 30, phase_s: 0.0167,
         sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
    perception: {type: stuttgart_ball, colours: colours/stuttgart.yaml, landmarks: true}
    localization: {type: stuttgart, use: tracker, pose: landmarks}
    processing_time: 0.03
    # Standoff 1.3 m: the front camera (0.5 m up, 0.25 m ahead, level, 25.6 degrees below its
    # axis at the image's lower edge) sees the whole ball on the floor from 1.29 m on, and the
    # robot's own body hides the floor within about 0.7 m from the omni camera. With 0.9 m and
    # a drive that stops where it is sent, the ball left the front image for the last 7 s.
    controller: {type: ball_intercept, standoff: 1.3}

occluders:
  - name: opponent_1
    team: cyan
    start: {position: [2.0, -1.0], yaw_deg: 180}
    motion: {type: random_walk, speed: 1.0, area: {min: [0.8, -3.0], max: [4.0, 3.0]}}
  - name: opponent_2
    team: cyan
    start: {position: [4.5, -2.0], yaw_deg: 180}
    motion:
      type: path
      speed: 0.8
      loop: true
      waypoints: [{position: [4.5, 2.0]}, {position: [4.5, -2.0]}]

ball:
  position: [0.0, 1.0]
  # RFC Stuttgart's experiment: a chip towards the robot that lifts off, flies about 4 m and
  # bounces.
  kicks:
    - {t: 3.0, speed: 7.0, azimuth_deg: 212, elevation_deg: 35}

frames: {every: 30}
expect:
  stuttgart.tracker.position_error_3d_m.mean: {max: 0.3}
  localization.position_error_m.max: {max: 0.5}
