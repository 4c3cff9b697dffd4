# Omni-directional vertical stereo (seed 002): localization from the four posts on, near and far
# from the singular circle (the paper's Fig. 8: the circle through all four posts, radius
# hypot(2.010, 1.000) = 2.245 m, where eq. (2)'s two circles coincide). The robot of
# scenes/vertical_stereo.yaml (both cameras 256 x 240, 10 Hz, sensor model on) drives, on its
# own fused estimate (the builtin waypoint controller, 0.25 m/s, heading held at 0), from the
# field's centre (1.2 m inside the circle: far) past (-1.7, 0.5) and (-1.95, 0.55) (0.47 and
# 0.22 m inside: near) onto the circle at 165 degrees, along it to 195 degrees (1.18 m on the
# circle, just outside the short side x = -2.010 between the posts a and b) and back inside.
# Every frame pair gives vstereo.paper (eq. (2), refused as singular on and near the circle),
# vstereo.lsq (the least-squares pose over all posts, with the filter's prediction as its prior
# where the bearings alone do not fix the pose) and vstereo.fused; vstereo.lsq.on_circle,
# .near_circle and .off_circle are the lsq fixes binned by the filter's predicted distance from
# the circle (within 0.1 m, within 0.45 m, beyond).
#
#   omnisim run vstereo_singular --out out/vstereo_singular
#   /usr/bin/python3 scripts/vstereo_figures.py singular out/vstereo_singular
name: vstereo_singular
description: "vertical stereo: eq. (2), least-squares and fused pose from the posts, from the centre onto and along the singular circle"
world: vertical_stereo_field
duration: 28.0
seed: 2
metrics: [localization, control, odometry, timing]
# The renderer's sampling of the image (docs/rendering.md): 4 cube texels per pixel pitch and
# 4 x 4 rays per pixel instead of the defaults' 1 and 2 x 2. The 75 mm ball is 3 px across at
# L = 1.8 m; at the defaults its outline is sampled about once per pixel, so its image moves in
# steps as it moves and the far cells carried errors of 20 to 45 mm fixed per position; at these
# values the image has converged for the vstereo cameras (docs/results/vstereo.md, "The render's
# sampling", measured with build/omnisim-vstereo-sweep). About twice the defaults' frame time.
render: {texels_per_pixel: 4, supersampling: 4}

robots:
  - name: stereo_robot
    team: cyan
    start: {position: [0.0, 0.0], yaw_deg: 0}
    footprint: [0.40, 0.40]
    height: 0.30
    mast_height: 0.395
    mirror_radius: 0.0295
    mirror_height: 0.028
    # scenes/vertical_stereo.yaml's support pillar (chosen there): it hides the lower camera's
    # azimuths within 11.5 degrees of 180 (scene::PillarBlockedSector), given to the perception
    # as `pillar_sectors` (the software does not read the scene).
    pillar: {offset: [-0.06, 0.0], radius: 0.012, from_z: 0.423, to_z: 0.60, colour: [0.12, 0.12, 0.13]}
    cameras:
      - {name: lower, file: cameras/vertical_stereo_lower.yaml, pose: {position: [0, 0, 0.40]},
         rate_hz: 10, phase_s: 0.0, sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
      - {name: upper, file: cameras/vertical_stereo_upper.yaml, pose: {position: [0, 0, 0.70]},
         rate_hz: 10, phase_s: 0.0, sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
    perception: {type: vstereo, colours: colours/vstereo.yaml, pillar_sectors: [[168.4, -168.4]]}
    localization: {type: vstereo}
    controller:
      type: waypoint
      speed: 0.25
      waypoints: [
        {position: [-1.0, 0.3], yaw_deg: 0}, {position: [-1.7, 0.5]}, {position: [-1.95, 0.55]},
        {position: [-2.169, 0.581]}, {position: [-2.211, 0.39]}, {position: [-2.236, 0.196]},
        {position: [-2.245, 0.0]}, {position: [-2.236, -0.196]}, {position: [-2.211, -0.39]},
        {position: [-2.169, -0.581]}, {position: [-1.6, -0.4]}, {position: [-0.8, -0.2]}]

# The issue's targets: lsq within 30 mm mean away from the circle and 60 mm on it, no NaN.
expect:
  vstereo.lsq.off_circle.position_error_m.mean: {max: 0.03}
  vstereo.lsq.on_circle.position_error_m.mean: {max: 0.06}
  vstereo.nan_count: {max: 0}
