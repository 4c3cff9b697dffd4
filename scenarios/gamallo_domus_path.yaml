# Gamallo et al. (seed 003), Sec. V: the guide robot drives a path of about 24 m through the
# Domus hall and takes one image a second, 60 images about 0.4 m apart. Its fisheye looks up
# from 1.8 m through an IR filter (lights bright, everything else dark), with sensor noise,
# blur and vignetting, and the camera support swings with the irregular floor (0.5 degree roll
# and pitch). On every image the paper's search localizes from scratch (gamallo.global) and the
# Monte Carlo filter with the odometry tracks (gamallo.mcl); the robot drives on the filter.
# docs/results/gamallo.md has the results.
name: gamallo_domus_path
description: Gamallo et al.'s experiment, 60 IR fisheye images along a 24 m path; paper's search and MCL on each
world: museum_domus
duration: 60
seed: 1

robots:
  - name: guide
    kind: guide
    start: {position: [-2.0, -6.0], yaw_deg: 0}
    cameras:
      - name: ceiling
        file: cameras/gamallo_fisheye.yaml
        pose: {position: [0, 0, 1.80]}
        rate_hz: 1
        phase_s: 0.5
        sensor: {ir_filter: true, noise_sigma: 2.0, blur_sigma: 0.7, vignetting: 0.15}
    mount_swing: {roll_deg: 0.5, pitch_deg: 0.5, correlation_length: 0.25}
    perception: {type: gamallo_lights}
    localization: {type: gamallo_mcl, seed_detections: 5, refine: true,
                   refine_tilt: true,
                   paper_baseline: true}
    processing_time: 0.05
    controller:
      type: waypoint
      speed: 0.4
      lookahead: 0.5
      final_tolerance: 0.05
      waypoints:
        - {position: [9.0, -6.0]}
        - {position: [13.0, -3.2]}
        - {position: [17.0, -3.2]}
        - {position: [17.0, 0.5]}

frames: {every: 10}
# The issue's targets (the search's time is machine-dependent and stays out of the exit code).
expect:
  gamallo.global.position_error_m.mean: {max: 0.10}
  gamallo.global.position_error_m.max: {max: 0.5}
  gamallo.global.heading_error_deg.mean: {max: 1.0}
  gamallo.mcl.position_error_m.max: {max: 0.3}
