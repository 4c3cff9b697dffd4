# A particle-filter localizer written in Python (particle_filter.py) on Sun et al.'s landmarks:
# the C++ perception `sun2004` finds the goals and corner posts in the conical mirror's image,
# the Python filter fuses them with the wheel odometry, and the waypoint controller drives on its
# estimate: 20 s of scenarios/sun2004_closed_loop.yaml's course, with its worn wheels. Scored:
# localization.* (the estimate the controller used) and pf.pose.* (per frame).
#   ./build/omnisim run examples/python/particle_filter.yaml
name: python_particle_filter
description: "Python stages: a particle filter on Sun 2004's landmarks, in closed loop"
world: robocup_msl_2004
duration: 20
seed: 5
metrics: [localization, control, odometry]

robots:
  - name: jiaolong
    team: cyan
    height: 0.45
    mast_height: 0.60
    mirror_radius: 0.06
    mirror_height: 0.025
    start: {position: [-4.5, -2.5], yaw_deg: 30}
    odometry: {translation_variance_per_metre: 0.004, rotation_variance_per_radian: 0.004,
               wheel_radius_scale: 1.03}
    cameras:
      - {name: omni, file: cameras/sun2004_conical.yaml, pose: {position: [0, 0, 0.60]},
         rate_hz: 15, sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
    perception: {type: sun2004, colours: colours/sun2004_conical.yaml}
    processing_time: 0.067
    localization:
      type: python
      module: particle_filter
      class: ParticleFilter
      params:
        particles: 500
        name: pf
        bearing_sigma_deg: 2.0
        range_sigma_fraction: 0.4
        odometry_sigma: 0.05
        # world robocup_msl_2004: goals' centres on the goal lines, corner posts by the colour
        # of their outer bands (the side's goal colour); NAME/k: candidates of one label.
        landmarks:
          goal_yellow: [6.0, 0.0]
          goal_blue: [-6.0, 0.0]
          post_yellow/1: [6.5, 4.5]
          post_yellow/4: [6.5, -4.5]
          post_blue/2: [-6.5, 4.5]
          post_blue/3: [-6.5, -4.5]
    controller:
      type: waypoint
      speed: 1.2
      waypoints:
        - {position: [-1.0, -2.5], yaw_deg: 0}
        - {position: [1.5, 0.0], yaw_deg: 90}
        - {position: [4.0, 2.5], yaw_deg: 0}
        - {position: [4.0, -2.5], yaw_deg: 270}
