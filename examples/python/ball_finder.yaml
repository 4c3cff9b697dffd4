# A ball finder written in Python (ball_finder.py): OpenCV's HoughCircles on the orange of RFC
# Stuttgart's hyperbolic omni camera, each circle's centre unprojected through the camera model
# and put on the floor from the robot's known pose. The robot stands still; the ball lies at the
# six ground positions of scenarios/stuttgart_static.yaml, one a second. Scored by the runner
# against the truth at each frame's stamp: ball_finder.ball.position_error_m.*.
#   ./build/omnisim run examples/python/ball_finder.yaml
name: python_ball_finder
description: "Python stages: HoughCircles ball finder on the Stuttgart omni camera"
world: robocup_msl_2004
duration: 6
seed: 1
metrics: [ball]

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
         rate_hz: 10, sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
    perception: {type: python, module: ball_finder, class: BallFinder,
                 params: {min_radius_px: 2, max_radius_px: 40}}
    localization: {type: python, module: ball_finder, class: BallOnFloor,
                   params: {name: ball_finder.ball}}
    controller: {type: scripted, commands: [{t: 0}]}

ball:
  placements:
    every_s: 1.0
    settle_s: 0.2
    positions:
      - [-0.107, -0.754]
      - [-1.142, -0.395]
      - [-1.411, -0.189]
      - [-1.002, 0.091]
      - [-0.150, 0.482]
      - [-0.304, 1.292]
