# RFC Stuttgart (seed 001), Sec. III.B: "using both camera systems it is possible to calibrate
# the pan and tilt of the perspective camera while the ball is near the robot, not moving and
# lying on the ground". The front camera is mounted 2 degrees off in pan and 1 degree in tilt
# (an event at t = 0 turns its true mount; the software keeps the nominal one), and the ball
# lies still on the ground at 6 places 1.3 to 2.2 m ahead, 1 s each.
#
#   omnisim stuttgart-calibrate stuttgart_calibration --out out/stuttgart_front_pose.yaml
#
# prints the pan and tilt it finds (expected: the event's, with the sign of each axis) and writes
# the camera-pose file a scenario's front camera can use as `pose_file:`.
name: stuttgart_calibration
description: "RFC Stuttgart: a still ball near the robot, the front camera 2 deg off in pan and 1 deg in tilt"
world: robocup_msl_2004
duration: 6
seed: 1
metrics: [timing]

robots:
  - name: rfc_1
    team: magenta
    start: {position: [-3.0, 0.0], yaw_deg: 0}
    height: 0.60
    mast_height: 0.785
    mirror_radius: 0.037
    mirror_height: 0.0165
    cameras:
      - {name: omni, file: cameras/stuttgart_omni.yaml, pose: {position: [0, 0, 0.80]},
         rate_hz: 30, sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
      - {name: front, file: cameras/stuttgart_front.yaml,
         pose: {position: [0.25, 0, 0.50], rpy_deg: [-90, 0, -90]}, rate_hz: 30, phase_s: 0.0167,
         sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
    perception: {type: stuttgart_ball, colours: colours/stuttgart.yaml}
    localization: {type: stuttgart}
    controller: {type: scripted, commands: [{t: 0}]}

# The true mount: 1 degree down (about the robot's y axis) and 2 degrees left (about its z).
events:
  - {t: 0.0, robot: rfc_1, camera: front, rotate_deg: [0, 1.0, 2.0]}

ball:
  placements:
    every_s: 1.0
    positions:
      - [-1.700, 0.000]   # 1.3 m ahead
      - [-1.530, -0.300]  # 1.5 m at -11 deg
      - [-1.300, 0.350]   # 1.7 m at +12 deg
      - [-1.150, -0.150]  # 1.9 m at -5 deg
      - [-0.900, 0.500]   # 2.2 m at +13 deg
      - [-1.060, -0.560]  # 2.0 m at -16 deg
