# RFC Stuttgart (seed 001), the flying-ball test of Sec. IV (Figs. 6 and 7): three chip kicks
# away from a standing robot lift the ball off, fly 3 to 5 m and bounce on the carpet several
# times, while the omnidirectional and the front camera watch it, unsynchronized (30 Hz each,
# the front camera half a frame later). Every frame's estimate of the paper's four methods and
# of the tracker is scored in 3D at its frame's stamp: stuttgart.kick.<method>.rms_3d_m.
# The side and top views per method (docs/images/stuttgart_kick_*.png) come from scored.csv:
#
#   omnisim run stuttgart_kick --out out/stuttgart_kick
#   /usr/bin/python3 scripts/stuttgart_figures.py kick out/stuttgart_kick docs/images
name: stuttgart_kick
description: "RFC Stuttgart: three chip kicks that fly and bounce, unsynchronized cameras, Figs. 6 and 7"
world: robocup_msl_2004
duration: 12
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
      - {name: omni, file: cameras/stuttgart_omni.yaml, pose: {position: [0, 0, 0.80]},
         rate_hz: 30, sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
      - {name: front, file: cameras/stuttgart_front.yaml,
         pose: {position: [0.25, 0, 0.50], rpy_deg: [-90, 0, -90]}, rate_hz: 30, phase_s: 0.0167,
         sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
    perception: {type: stuttgart_ball, colours: colours/stuttgart.yaml}
    localization: {type: stuttgart, name_prefix: stuttgart.kick}
    controller: {type: scripted, commands: [{t: 0}]}

ball:
  # Each kick starts from rest 1.2 m ahead of the robot (a team mate's chip seen from behind).
  placements:
    every_s: 4.0
    positions: [[-1.8, 0.1], [-1.8, -0.3], [-1.8, 0.3]]
    # The first 0.2 s after each placement are not scored: a frame paired with one from before
    # the jump measures the teleport, not the ball.
    settle_s: 0.2
  kicks:
    - {t: 0.5, speed: 7.0, azimuth_deg: 0, elevation_deg: 40}
    - {t: 4.5, speed: 6.0, azimuth_deg: -6, elevation_deg: 30}
    - {t: 8.5, speed: 8.0, azimuth_deg: 6, elevation_deg: 45}

expect:
  ball.bounces: {min: 4}
