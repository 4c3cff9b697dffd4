# tests/python: odometry_cpp.yaml's run with Python stages (stages_for_tests.py).
name: odometry_loop
description: "tests/python: the same stages in Python"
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
    perception: {type: python, module: stages_for_tests, class: NoopPerception}
    localization: {type: python, module: stages_for_tests, class: OdometryEstimator}
    controller: {type: python, module: stages_for_tests, class: ConstantController,
                 params: {vx: 0.8, vy: 0.2, omega: 0.0}}
