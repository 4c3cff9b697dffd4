# RFC Stuttgart (seed 001): training frames for the colour classes of both cameras. The robot of
# kick_chip (the hyperbolic omni camera 0.80 m up, the front perspective camera 0.50 m up, both
# 640 x 480 with 2.5 grey levels of noise and 0.5 px blur) at 60 poses 1.0 to 3.2 m from the
# ball, each heading at the ball to within 25 degrees, so that the front camera shows the ball in
# most frames (whole, or cut by the bottom border when close) and the omni camera in all; robots
# of both teams stand round the ball (0.9 m clear of every pose), the goals in the background.
# Every frame is written with its id image, from which `omnisim learn-colours` learns the
# thresholds file of the Stuttgart vision:
#
#   omnisim run stuttgart_training --out out/stuttgart_training
#   omnisim learn-colours out/stuttgart_training/frames --out colours/stuttgart.yaml
#
# The poses were drawn once (Python's random, seed 12: bearing from the ball uniform, distance
# uniform in [1.0, 3.2] m, inside the field, heading = bearing to the ball + U(-25, 25) deg) and
# are listed, so the file is the whole recipe.
name: stuttgart_training
description: "RFC Stuttgart: 60 labelled frames per camera (omni and front) for learning the colour classes"
world: robocup_msl_2004
duration: 12.2
seed: 12
metrics: [timing]

robots:
  - name: rfc_1
    team: magenta
    height: 0.60
    mast_height: 0.785
    mirror_radius: 0.037
    mirror_height: 0.0165
    placements:
      every_s: 0.2
      poses: [
        {position: [4.42, -0.09], yaw_deg: 179.2}, {position: [1.36, -0.50], yaw_deg: 45.1}, {position: [2.42, -2.45], yaw_deg: 108.2},
        {position: [1.06, 0.93], yaw_deg: -17.9}, {position: [-0.24, -0.83], yaw_deg: 18.7}, {position: [4.36, -1.31], yaw_deg: 121.6},
        {position: [-0.80, -0.82], yaw_deg: 22.3}, {position: [-0.67, -1.42], yaw_deg: 55.1}, {position: [0.88, -0.97], yaw_deg: 54.7},
        {position: [0.69, -0.14], yaw_deg: 34.3}, {position: [2.46, 3.39], yaw_deg: -74.7}, {position: [3.64, -1.61], yaw_deg: 139.4},
        {position: [0.85, -0.69], yaw_deg: 34.1}, {position: [4.78, 0.50], yaw_deg: -175.9}, {position: [-0.77, -0.19], yaw_deg: 6.6},
        {position: [3.48, 0.48], yaw_deg: -176.8}, {position: [4.06, -1.44], yaw_deg: 119.9}, {position: [2.29, -1.43], yaw_deg: 106.4},
        {position: [0.10, -0.35], yaw_deg: 4.2}, {position: [2.41, -1.71], yaw_deg: 124.4}, {position: [5.08, -0.07], yaw_deg: 156.5},
        {position: [0.40, 1.13], yaw_deg: -42.8}, {position: [2.03, 3.31], yaw_deg: -115.2}, {position: [2.31, -2.38], yaw_deg: 88.7},
        {position: [1.95, -0.72], yaw_deg: 64.0}, {position: [4.32, 2.45], yaw_deg: -112.2}, {position: [3.05, 0.32], yaw_deg: 172.4},
        {position: [1.34, 3.05], yaw_deg: -69.6}, {position: [1.72, -1.84], yaw_deg: 81.5}, {position: [-0.80, 1.28], yaw_deg: -36.1},
        {position: [2.75, -2.52], yaw_deg: 93.8}, {position: [-0.00, 1.04], yaw_deg: -10.4}, {position: [2.34, -1.22], yaw_deg: 111.8},
        {position: [1.89, -1.65], yaw_deg: 110.8}, {position: [4.21, 1.17], yaw_deg: -137.4}, {position: [-0.60, 0.93], yaw_deg: -17.8},
        {position: [4.53, 1.87], yaw_deg: -133.7}, {position: [3.77, -1.63], yaw_deg: 135.8}, {position: [-0.55, 0.03], yaw_deg: 26.4},
        {position: [1.12, 3.14], yaw_deg: -52.3}, {position: [4.67, 0.90], yaw_deg: -173.5}, {position: [0.55, -0.73], yaw_deg: 26.0},
        {position: [-0.30, 1.31], yaw_deg: -21.7}, {position: [4.48, 0.84], yaw_deg: -173.0}, {position: [1.95, -1.59], yaw_deg: 79.7},
        {position: [0.58, -0.61], yaw_deg: 42.4}, {position: [1.85, 2.75], yaw_deg: -64.8}, {position: [3.97, 0.15], yaw_deg: 159.6},
        {position: [1.87, -1.42], yaw_deg: 108.0}, {position: [0.21, 0.21], yaw_deg: -8.2}, {position: [1.41, -1.56], yaw_deg: 58.5},
        {position: [4.28, -0.21], yaw_deg: -175.6}, {position: [2.00, -1.71], yaw_deg: 107.7}, {position: [1.26, 1.61], yaw_deg: -58.7},
        {position: [1.87, 2.16], yaw_deg: -77.3}, {position: [3.63, 2.98], yaw_deg: -118.5}, {position: [2.19, 2.00], yaw_deg: -96.4},
        {position: [1.02, -0.83], yaw_deg: 51.1}, {position: [2.01, -0.80], yaw_deg: 105.8}, {position: [2.68, -2.68], yaw_deg: 107.8}]
    cameras:
      - {name: omni, file: cameras/stuttgart_omni.yaml, pose: {position: [0, 0, 0.80]},
         rate_hz: 5, phase_s: 0.1, sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
      # OpenCV frame (x right, y down, z forward): looking along the robot's +x, 0.50 m up.
      - {name: front, file: cameras/stuttgart_front.yaml,
         pose: {position: [0.25, 0, 0.50], rpy_deg: [-90, 0, -90]}, rate_hz: 5, phase_s: 0.1,
         sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
    perception: {type: none}
    localization: {type: odometry}
    controller: {type: scripted, commands: [{t: 0}]}

# Team mates and opponents round the ball, where the poses keep 0.9 m clear of them.
occluders:
  - {name: magenta_1, team: magenta, start: {position: [3.3, -0.7], yaw_deg: 150}}
  - {name: cyan_2, team: cyan, start: {position: [3.1, 1.5], yaw_deg: -120}}
  - {name: cyan_3, team: cyan, start: {position: [0.3, -1.7], yaw_deg: 60}}
  - {name: magenta_2, team: magenta, start: {position: [0.5, 2.1], yaw_deg: -30}}

ball: {position: [2.0, 0.3]}

frames: {every: 1, ids: true}
