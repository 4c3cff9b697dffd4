# tests/python: a camera robot driving open loop on odometry, with the C++ stages; the same run
# as odometry_python.yaml, whose stages are Python classes (same name: same metrics.json).
name: odometry_loop
description: "tests/python: C++ stages (perception none, odometry, scripted)"
world: robocup_msl_2004
duration: 1.5
seed: 7
metrics: [localization, control, odometry]
robots:
  - name: r1
    team: cyan
    start: {position: [-2.5, -1.0], yaw_deg: 0}
    odometry: {translation_variance_per_metre: 0.0004, rotation_variance_per_radian: 0.0004}
    cameras:
      - {name: omni, file: cameras/default_hyperbolic.yaml, pose: {position: [0, 0, 0.80]},
         rate_hz: 5, sensor: {noise_sigma: 2.0}}
    perception: {type: none}
    localization: {type: odometry}
    controller: {type: scripted, commands: [{t: 0, vx: 0.8, vy: 0.2}]}
