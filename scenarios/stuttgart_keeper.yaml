# RFC Stuttgart (seed 001) in closed loop, beyond the paper: a goalkeeper with the paper's rig
# (the omni camera and the front camera, unsynchronized) defends the blue goal against 50
# seeded shots, chips and flat kicks from random points 3 to 8 m from the goal. It drives on
# the ball's estimate to where the predicted path crosses its line (controller
# stuttgart_keeper). The runner classifies every shot (`defends:`): saved, goal or off target,
# and writes stuttgart.keeper.tracker.save_rate = saved / on target.
# The keeper knows where it is from the goals and corner posts in its omni image (Sun et al.'s
# landmark vision and EKF, `landmarks: true` and `pose: landmarks`; scored as
# stuttgart.keeper.pose): on dead reckoning alone the saves and the goal posts turn it, and
# after a minute it guards the wrong line.
#
#   omnisim run stuttgart_keeper --out out/stuttgart_keeper
#
# The keeper driven by each of the paper's methods instead: scripts/stuttgart_keeper.sh runs
# this file with `use:` and `score_as:` set to each method (stuttgart.keeper.<method>.*).
name: stuttgart_keeper
description: "RFC Stuttgart: a goalkeeper with the omni + front rig against 50 chips and flat shots"
world: robocup_msl_2004
duration: 152
seed: 1
metrics: [ball, timing]
# 18,000 frames a run: rendered at 1x supersampling and without the sensor model's noise and
# blur (which cost more than the rendering on llvmpipe), so that the five runs of
# scripts/stuttgart_keeper.sh fit in half an hour on two cores. The static and kick scenarios
# measure the methods with the noise on.
render: {supersampling: 1}

robots:
  - name: keeper
    team: magenta
    start: {position: [-5.6, 0.0], yaw_deg: 0}
    height: 0.60
    mast_height: 0.785
    mirror_radius: 0.037
    mirror_height: 0.0165
    cameras:
      - {name: omni, file: cameras/stuttgart_omni.yaml, pose: {position: [0, 0, 0.80]}, rate_hz: 30}
      - {name: front, file: cameras/stuttgart_front.yaml,
         pose: {position: [0.25, 0, 0.50], rpy_deg: [-90, 0, -90]}, rate_hz: 30, phase_s: 0.0167}
    processing_time: 0.02
    perception: {type: stuttgart_ball, colours: colours/stuttgart.yaml, landmarks: true}
    localization: {type: stuttgart, name_prefix: stuttgart.keeper, use: tracker, pose: landmarks}
    controller: {type: stuttgart_keeper, goal: goal_blue}
    defends: {goal: goal_blue, score_as: stuttgart.keeper.tracker}

ball:
  position: [-2.0, 0.0]
  # Chips low enough to dip under the 1 m crossbar more often than not (the keeper's body is
  # 0.6 m tall: a chip that passes above it cannot be saved).
  shots: {count: 50, every_s: 3.0, first_s: 1.0, goal: goal_blue, distance: [3, 8], speed: [6, 10],
          chip_share: 0.4, chip_elevation_deg: [10, 22]}
