# Sun, Cao and Hong (2004): global localization over the whole field. Jiaolong stands on a
# 0.5 m grid (23 x 15 points, x in [-5.5, 5.5], y in [-3.5, 3.5]) at four headings, one frame
# per pose, no other robot and no ball: every frame is a global localization from scratch.
# Scored: the error of each case (the paper's closed forms as sun2004.paper.case_*, refined by
# least squares as sun2004.case_*) and the share of poses in each case. Case IV (no landmark)
# moves the last fix by the odometry, and the odometry does not see the jumps between grid
# poses, so its errors here mean nothing (the case is rare on this field). With both goals and
# the posts in view, Cases II and III hardly occur by themselves, so each frame also solves
# them forced (each goal alone; each goal with the posts): sun2004.forced.case_II and _III. Camera noise 2.5
# grey levels, blur 0.5 px; the renderer shades the landmarks and varies the carpet.
# Calibration as the paper did it (Sec. 3.1), with a floor marker where the paper placed a
# ball: before the run the marker is rendered 1.25 to 5 m from Jiaolong at the centre spot,
# at six azimuths (calibration_frames); the perception finds the image circle in those frames
# and fits the paper's Lagrange table (sun2004.paper.*) and the camera model at a fitted image
# scale (the refined sun2004.*) on them; each table's residual at the held-out distances is
# sun2004.calibration.{paper,refined}.residual_m.*.
name: sun2004_grid
description: "Sun 2004: 1380 poses on a 0.5 m grid over the field, global localization per frame"
world: robocup_msl_2004
duration: 276.1
seed: 1
metrics: [timing]

robots:
  - name: jiaolong
    team: cyan
    height: 0.45
    mast_height: 0.60
    mirror_radius: 0.06
    mirror_height: 0.025
    placements:
      every_s: 0.2
      grid: {min: [-5.5, -3.5], max: [5.5, 3.5], step: 0.5, yaw_deg: [0, 90, 180, 270]}
    cameras:
      - {name: omni, file: cameras/sun2004_conical.yaml, pose: {position: [0, 0, 0.60]},
         rate_hz: 5, phase_s: 0.1, sensor: {noise_sigma: 2.5, blur_sigma: 0.5},
         calibration_frames: {pose: {position: [0, 0]}, distances_m: [1.25, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0],
                              check_m: [1.75, 2.25, 2.75, 3.25, 3.75, 4.25, 4.75],
                              azimuths_deg: [0, 45, 135, 180, 225, 315]}}
    perception: {type: sun2004, colours: colours/sun2004_conical.yaml}
    localization: {type: sun2004, use: frame, forced_cases: true}
    processing_time: 0.05
    controller: {type: scripted, commands: [{t: 0}]}

expect:
  sun2004.case_I.position_error_m.mean: {max: 0.10}
  sun2004.case_I.heading_error_deg.mean: {max: 1.0}
  sun2004.forced.case_II.position_error_m.mean: {max: 0.25}
  sun2004.forced.case_III.position_error_m.mean: {max: 0.25}
