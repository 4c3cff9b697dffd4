# gamallo_domus_path with visitors: six people (cylinders 1.9 m tall, 0.25 m in radius), three
# walking with the guide and three through the hall. From a lens 1.8 m up they can only hide
# lights low over the horizon, which the detector drops anyway (docs/results/gamallo.md). And a
# fifth of the 30 lights is switched off, drawn with the seed (`lights_off:`).
name: gamallo_domus_crowd
description: gamallo_domus_path among six visitors 1.9 m tall, a fifth of the lights switched off
world: museum_domus
duration: 60
seed: 1
lights_off: {share: 0.2}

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

occluders:
  # A tour group around the guide.
  - {name: visitor_1, kind: guide, radius: 0.25, height: 1.9, mast_height: 1.95,
     start: {position: [-3.0, -5.0]}, motion: {type: follow, robot: guide, offset: [-1.0, 1.0], speed: 0.6}}
  - {name: visitor_2, kind: guide, radius: 0.25, height: 1.9, mast_height: 1.95,
     start: {position: [-3.0, -7.0]}, motion: {type: follow, robot: guide, offset: [-1.0, -1.0], speed: 0.6}}
  - {name: visitor_3, kind: guide, radius: 0.25, height: 1.9, mast_height: 1.95,
     start: {position: [-3.5, -6.0]}, motion: {type: follow, robot: guide, offset: [-1.5, 0.0], speed: 0.6}}
  # Visitors walking through the hall.
  - {name: visitor_4, kind: guide, radius: 0.25, height: 1.9, mast_height: 1.95,
     start: {position: [4.0, -4.0]}, motion: {type: random_walk, speed: 0.6, area: {min: [0.0, -9.0], max: [10.0, -3.0]}}}
  - {name: visitor_5, kind: guide, radius: 0.25, height: 1.9, mast_height: 1.95,
     start: {position: [11.0, -8.0]}, motion: {type: random_walk, speed: 0.6, area: {min: [8.0, -9.0], max: [16.0, -3.0]}}}
  - {name: visitor_6, kind: guide, radius: 0.25, height: 1.9, mast_height: 1.95,
     start: {position: [15.0, -5.0]}, motion: {type: path, speed: 0.5, waypoints: [{position: [15.0, -8.0]}, {position: [15.0, -4.0]}]}}

frames: {every: 10}
