# Sun, Cao and Hong (2004): "during the game there are 8 robots on the field; occlusion is
# inevitable". Jiaolong drives a loop over the field on its fused estimate while 3 team mates
# and 4 opponents wander about in front of the goals and posts, and the ball is kicked along
# the floor now and then. Scored: how often each case occurs and its error (sun2004.case_*,
# the paper's closed forms as sun2004.paper.case_*), the fused estimate (sun2004.fused) and
# the ball (sun2004.ball). The localization starts without knowing the start pose. With the
# corner posts in view, a hidden goal makes Case III, not Case II (sun2004_grid measures
# Case II forced).
name: sun2004_occlusion
description: "Sun 2004: 8 robots on the field, a driven loop, the ball kicked around; cases under occlusion"
world: robocup_msl_2004
duration: 60
seed: 3
metrics: [localization, control, timing]

robots:
  - name: jiaolong
    team: cyan
    height: 0.45
    mast_height: 0.60
    mirror_radius: 0.06
    mirror_height: 0.025
    start: {position: [-3.0, -2.0], yaw_deg: 0}
    cameras:
      - {name: omni, file: cameras/sun2004_conical.yaml, pose: {position: [0, 0, 0.60]},
         rate_hz: 15, sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
    perception: {type: sun2004, colours: colours/sun2004_conical.yaml}
    localization: {type: sun2004, use: fused}
    processing_time: 0.05
    controller:
      type: waypoint
      speed: 1.0
      waypoints:
        - {position: [3.0, -2.0], yaw_deg: 90}
        - {position: [3.0, 2.0], yaw_deg: 180}
        - {position: [-3.0, 2.0], yaw_deg: 270}
        - {position: [-3.0, -2.0], yaw_deg: 0}
        - {position: [3.0, -2.0], yaw_deg: 90}
        - {position: [3.0, 2.0], yaw_deg: 180}
        - {position: [-3.0, 2.0], yaw_deg: 270}
        - {position: [-3.0, -2.0], yaw_deg: 0}

occluders:
  - {name: cyan_2, team: cyan, start: {position: [-5.0, 0.5]},
     motion: {type: random_walk, speed: 0.6, area: {min: [-5.6, -2.0], max: [-4.2, 2.0]}}}
  - {name: cyan_3, team: cyan, start: {position: [-1.0, 1.0]},
     motion: {type: random_walk, speed: 1.0, area: {min: [-2.5, -1.2], max: [2.5, 1.2]}}}
  - {name: cyan_4, team: cyan, start: {position: [2.0, 3.2]},
     motion: {type: random_walk, speed: 1.0, area: {min: [0.0, 2.8], max: [5.5, 3.7]}}}
  - {name: magenta_1, team: magenta, start: {position: [5.0, -0.5]},
     motion: {type: random_walk, speed: 0.6, area: {min: [4.2, -2.0], max: [5.6, 2.0]}}}
  - {name: magenta_2, team: magenta, start: {position: [1.0, -1.0]},
     motion: {type: random_walk, speed: 1.0, area: {min: [-2.5, -1.2], max: [2.5, 1.2]}}}
  - {name: magenta_3, team: magenta, start: {position: [-2.0, -3.2]},
     motion: {type: random_walk, speed: 1.0, area: {min: [-5.5, -3.7], max: [0.0, -2.8]}}}
  # Marking Jiaolong: 0.8 m ahead of it, wherever it goes.
  - {name: magenta_4, team: magenta, start: {position: [-2.2, -2.0]},
     motion: {type: follow, robot: jiaolong, offset: [0.8, 0.0], speed: 2.0}}

ball:
  position: [0.0, -0.3]
  kicks:
    - {t: 2.0, speed: 3.0, azimuth_deg: 200}
    - {t: 15.0, speed: 3.5, from: [2.0, 0.0], azimuth_deg: 120}
    - {t: 28.0, speed: 3.0, from: [-2.0, 0.5], azimuth_deg: -30}
    - {t: 41.0, speed: 4.0, from: [0.0, 1.5], azimuth_deg: 250}
    - {t: 52.0, speed: 3.0, from: [1.0, -1.0], azimuth_deg: 160}

frames: {every: 150}
expect:
  sun2004.fused.position_error_m.mean: {max: 0.10}
  sun2004.case_III.position_error_m.mean: {max: 0.25}
