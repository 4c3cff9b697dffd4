# Sun, Cao and Hong (2004): training frames for the colour classes. Jiaolong's conical camera
# (320 x 240, 2.5 grey levels of noise, 0.5 px blur) at 60 random poses over the field, with
# robots of both teams and the ball in view; every frame is written with its id image, from
# which `omnisim learn-colours` learns the thresholds file the sun2004 scenarios use:
#
#   omnisim run sun2004_training --out out/sun2004_training
#   omnisim learn-colours out/sun2004_training/frames --out colours/sun2004_conical.yaml
#
# The training poses (seed 7) are not the evaluation poses of sun2004_grid (a 0.5 m grid).
name: sun2004_training
description: "Sun 2004: 60 labelled training frames for learning the colour classes"
world: robocup_msl_2004
duration: 12
seed: 7
metrics: [timing]

robots:
  - name: jiaolong
    team: cyan
    height: 0.45
    mast_height: 0.60
    mirror_radius: 0.06
    mirror_height: 0.025
    placements: {every_s: 0.2, random: {count: 60, min: [-5.5, -3.5], max: [5.5, 3.5]}}
    cameras:
      - {name: omni, file: cameras/sun2004_conical.yaml, pose: {position: [0, 0, 0.60]},
         rate_hz: 5, sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
    perception: {type: none}
    localization: {type: odometry}
    controller: {type: scripted, commands: [{t: 0}]}

# Team mates and opponents just outside the side lines, where the placements cannot hit them.
occluders:
  - {name: cyan_2, team: cyan, start: {position: [-3.0, 4.4], yaw_deg: 0}}
  - {name: cyan_3, team: cyan, start: {position: [3.0, -4.4], yaw_deg: 90}}
  - {name: magenta_1, team: magenta, start: {position: [3.0, 4.4], yaw_deg: 180}}
  - {name: magenta_2, team: magenta, start: {position: [-3.0, -4.4], yaw_deg: 45}}

ball: {position: [0.0, 4.4]}

frames: {every: 1, ids: true}
