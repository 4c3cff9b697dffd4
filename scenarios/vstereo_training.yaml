# Omni-directional vertical stereo (seed 002): training frames for the colour classes of both
# cameras. The robot of scenes/vertical_stereo.yaml (the lower and upper hyperbolic cameras
# 0.40 and 0.70 m up, 256 x 240, with 2.5 grey levels of noise and 0.5 px blur) at 40 poses over
# the field, every heading; seven 75 mm radius orange balls stand round the field, on the floor
# and on grey stands up to 1.1 m (centre height), so that both cameras see balls near and far,
# above and below their horizons, and the four posts (a red, b green, c blue, d yellow) from
# every side. Every frame is written with its id image, from which `omnisim learn-colours`
# learns the thresholds file of the vertical stereo vision (vision/vstereo_detector.h):
#
#   omnisim run vstereo_training --out out/vstereo_training
#   omnisim learn-colours out/vstereo_training/frames --objects vertical_stereo --out colours/vstereo.yaml
#
# The poses were drawn once (Python's random, seed 13: x uniform in [-2.3, 2.3] m, y in
# [-1.4, 1.4] m, yaw uniform, at least 0.45 m from every ball and 0.4 m from every post) and are
# listed, so the file is the whole recipe.
name: vstereo_training
description: "vertical stereo: 40 labelled frames per camera (lower and upper) for learning the colour classes"
world: vertical_stereo_field
duration: 8.0
seed: 13
metrics: [timing]

robots:
  - name: stereo_robot
    team: cyan
    footprint: [0.40, 0.40]
    height: 0.30
    mast_height: 0.395
    mirror_radius: 0.0295
    mirror_height: 0.028
    placements:
      every_s: 0.2
      poses: [
        {position: [0.14, -0.80], yaw_deg: -73.9}, {position: [-0.31, 0.95], yaw_deg: 39.0}, {position: [-2.23, -0.63], yaw_deg: -127.2},
        {position: [1.13, 1.26], yaw_deg: 105.8}, {position: [-0.06, 0.71], yaw_deg: 23.1}, {position: [-0.32, -0.38], yaw_deg: -25.3},
        {position: [2.23, 0.53], yaw_deg: 19.5}, {position: [0.81, -0.16], yaw_deg: -116.4}, {position: [-1.37, 0.06], yaw_deg: -88.8},
        {position: [-0.04, -0.74], yaw_deg: -95.2}, {position: [-1.41, -0.37], yaw_deg: -153.6}, {position: [1.56, 0.39], yaw_deg: -122.5},
        {position: [-0.40, 1.03], yaw_deg: 139.0}, {position: [1.39, -0.83], yaw_deg: 127.3}, {position: [-1.67, 1.32], yaw_deg: 37.3},
        {position: [0.54, 0.23], yaw_deg: 32.8}, {position: [-0.73, -0.57], yaw_deg: -120.8}, {position: [0.85, -1.09], yaw_deg: -98.8},
        {position: [-1.98, 0.40], yaw_deg: 20.2}, {position: [0.20, -1.29], yaw_deg: -21.7}, {position: [-2.29, 1.39], yaw_deg: -136.3},
        {position: [0.45, -1.18], yaw_deg: -10.8}, {position: [-2.27, -0.46], yaw_deg: -1.2}, {position: [2.16, 0.05], yaw_deg: -9.3},
        {position: [-2.15, 0.00], yaw_deg: 147.7}, {position: [-1.11, 0.25], yaw_deg: -52.0}, {position: [-1.36, -0.42], yaw_deg: -166.3},
        {position: [1.19, 0.28], yaw_deg: -178.5}, {position: [-0.77, -0.59], yaw_deg: -23.4}, {position: [-1.71, -0.39], yaw_deg: -20.9},
        {position: [1.73, 1.37], yaw_deg: -164.3}, {position: [0.16, -1.04], yaw_deg: 109.3}, {position: [0.21, -1.05], yaw_deg: -178.2},
        {position: [-1.16, 1.03], yaw_deg: -126.1}, {position: [-1.32, 0.61], yaw_deg: 60.0}, {position: [2.00, 0.06], yaw_deg: 151.4},
        {position: [-1.67, 0.09], yaw_deg: 112.5}, {position: [0.15, -0.56], yaw_deg: 166.3}, {position: [1.04, -1.10], yaw_deg: 77.8},
        {position: [1.69, 1.40], yaw_deg: 111.3}]
    cameras:
      - {name: lower, file: cameras/vertical_stereo_lower.yaml, pose: {position: [0, 0, 0.40]},
         rate_hz: 5, phase_s: 0.1, sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
      - {name: upper, file: cameras/vertical_stereo_upper.yaml, pose: {position: [0, 0, 0.70]},
         rate_hz: 5, phase_s: 0.1, sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
    perception: {type: none}
    localization: {type: odometry}
    controller: {type: scripted, commands: [{t: 0}]}

# The balls (centre heights 0.075 to 1.1 m) and their stands, clear of every pose.
props:
  - sphere: {name: obstacle_ball_0, position: [0.000, 0.000, 0.700], radius: 0.075, colour: orange, specular: 0.4}
  - cylinder: {name: obstacle_stand_0, position: [0.000, 0.000, 0.3125], radius: 0.01, height: 0.625, colour: grey}
  - sphere: {name: obstacle_ball_1, position: [1.000, -0.600, 0.075], radius: 0.075, colour: orange, specular: 0.4}
  - sphere: {name: obstacle_ball_2, position: [-0.800, 0.700, 0.300], radius: 0.075, colour: orange, specular: 0.4}
  - cylinder: {name: obstacle_stand_2, position: [-0.800, 0.700, 0.1125], radius: 0.01, height: 0.225, colour: grey}
  - sphere: {name: obstacle_ball_3, position: [1.400, 0.900, 0.500], radius: 0.075, colour: orange, specular: 0.4}
  - cylinder: {name: obstacle_stand_3, position: [1.400, 0.900, 0.2125], radius: 0.01, height: 0.425, colour: grey}
  - sphere: {name: obstacle_ball_4, position: [-1.200, -0.900, 0.900], radius: 0.075, colour: orange, specular: 0.4}
  - cylinder: {name: obstacle_stand_4, position: [-1.200, -0.900, 0.4125], radius: 0.01, height: 0.825, colour: grey}
  - sphere: {name: obstacle_ball_5, position: [0.500, 1.100, 0.200], radius: 0.075, colour: orange, specular: 0.4}
  - cylinder: {name: obstacle_stand_5, position: [0.500, 1.100, 0.0625], radius: 0.01, height: 0.125, colour: grey}
  - sphere: {name: obstacle_ball_6, position: [-0.300, -1.200, 1.100], radius: 0.075, colour: orange, specular: 0.4}
  - cylinder: {name: obstacle_stand_6, position: [-0.300, -1.200, 0.5125], radius: 0.01, height: 1.025, colour: grey}

frames: {every: 1, ids: true}
