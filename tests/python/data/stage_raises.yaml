# tests/python: a Python perception that raises on its camera's frame 2 (t = 0.4 s).
name: stage_raises
description: "tests/python: a Python stage raises"
world: robocup_msl_2004
duration: 1.5
seed: 7
metrics: [localization]
robots:
  - name: r1
    team: cyan
    start: {position: [-2.5, -1.0], yaw_deg: 0}
    odometry: {translation_variance_per_metre: 0.0004, rotation_variance_per_radian: 0.0004}
    cameras:
      - {name: omni, file: cameras/default_hyperbolic.yaml, pose: {position: [0, 0, 0.80]},
         rate_hz: 5, sensor: {noise_sigma: 2.0}}
    perception: {type: python, module: stages_for_tests, class: RaisesAtFrame, params: {frame: 2}}
    localization: {type: odometry}
    controller: {type: scripted, commands: [{t: 0, vx: 0.8}]}
