# RFC Stuttgart (seed 001), the decalibrations the paper discusses (Sec. III.B), as a stress:
# the omni mirror's centre in the image is 3 px right of and 2 px above where the software
# believes it (cameras/stuttgart_omni_centre_off.yaml is the belief, the render uses the true
# camera), and at t = 6 s the front camera's mount is knocked 3 degrees (a pan) by a ball.
# The ball lies still on the ground at 8 positions 1.4 to 2.8 m away, 2 s each. Beyond the
# paper: the omni camera's centre is re-estimated from its own images (the mirror's rim,
# `mirror_centre_frames`), and the online recalibration (`recalibrate: true`) watches the front
# camera's bearing against the omni camera's while the ball lies still, detects the knock and
# re-estimates the pan and tilt. stuttgart_decalibrated_paper (scripts/stuttgart_decalibrated.sh)
# is the same run without either: the paper's methods as they would suffer.
#
#   omnisim run stuttgart_decalibrated --out out/stuttgart_decalibrated
#   scripts/stuttgart_decalibrated.sh   # this run, the paper's robot's, and the plot
#
# Every method's error before and after the knock: docs/results/stuttgart.md.
name: stuttgart_decalibrated
description: "RFC Stuttgart: mirror centre off by (3, -2) px, front camera knocked 3 deg at t = 6 s, online recalibration"
world: robocup_msl_2004
duration: 16
seed: 1
metrics: [ball, timing]

robots:
  - name: rfc_1
    team: magenta
    start: {position: [-3.0, 0.0], yaw_deg: 0}
    height: 0.60
    mast_height: 0.785
    mirror_radius: 0.037
    mirror_height: 0.0165
    cameras:
      - {name: omni, file: cameras/stuttgart_omni.yaml, calibration: cameras/stuttgart_omni_centre_off.yaml,
         pose: {position: [0, 0, 0.80]}, rate_hz: 30, sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
      - {name: front, file: cameras/stuttgart_front.yaml,
         pose: {position: [0.25, 0, 0.50], rpy_deg: [-90, 0, -90]}, rate_hz: 30, phase_s: 0.0167,
         sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
    # Beyond the paper: the mirror's centre re-estimated from the rim in the first 5 omni
    # frames, and the front camera recalibrated online against the omni camera.
    perception: {type: stuttgart_ball, colours: colours/stuttgart.yaml, mirror_centre_frames: 5}
    localization: {type: stuttgart, name_prefix: stuttgart.decalibrated, recalibrate: true}
    controller: {type: scripted, commands: [{t: 0}]}

events:
  - {t: 6.0, robot: rfc_1, camera: front, rotate_deg: [0, 0, 3]}

ball:
  placements:
    every_s: 2.0
    positions:
      - [-1.551, -0.388]  # 1.5 m at -15 deg
      - [-1.030, 0.347]   # 2.0 m at +10 deg
      - [-1.207, -0.157]  # 1.8 m at -5 deg
      - [-0.651, 0.855]   # 2.5 m at +20 deg
      - [-1.608, 0.146]   # 1.4 m at +6 deg
      - [-0.933, -0.752]  # 2.2 m at -20 deg
      - [-1.358, 0.440]   # 1.7 m at +15 deg
      - [-0.227, -0.390]  # 2.8 m at -8 deg
