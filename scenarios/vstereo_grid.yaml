# Omni-directional vertical stereo (seed 002): the paper's Table 1. The robot of
# scenes/vertical_stereo.yaml (its lower and upper hyperbolic cameras 0.40 and 0.70 m up, 256 x 240
# at 10 Hz, both with 2.5 grey levels of sensor noise and 0.5 px blur, and the support pillar
# behind the axis) stands still at the origin, facing +x; the 75 mm radius ball is held in
# turn at every node of Table 1's grid around the lower camera's axis, L = 0.2 .. 1.8 m (step
# 0.2) from the axis and Z = 0 .. 0.7 m (step 0.1) above the lower viewpoint, at the azimuths
# 0, 90 and -90 degrees (clear of the pillar's sector at 180 and of the posts' bearings at
# +-26.5 and +-153.5 degrees), 0.4 s each: two frame pairs per position after the 0.15 s
# settle, six per cell. Each pair's matched balls, triangulated by eq. (1) and refused outside
# the common view, are the 3D ball estimate vstereo.obstacle (in the world through dead
# reckoning from the known start: the robot stands still, so Table 1 is the stereo's error
# alone); grid_metrics bins them into the cells (docs/scenarios.md, "Grid metrics"):
#
#   omnisim run vstereo_grid --out out/vstereo_grid
#   /usr/bin/python3 scripts/vstereo_figures.py grid out/vstereo_grid
#
# docs/results/vstereo.md holds the table beside the paper's.
name: vstereo_grid
description: "vertical stereo: the 75 mm ball on Table 1's grid (L 0.2-1.8 m, Z 0-0.7 m, 3 azimuths), eq. (1) errors per cell"
world: vertical_stereo_field
duration: 86.4
seed: 2
metrics: [localization, timing]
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
    localization: {type: vstereo, obstacle_pose: odometry}
    controller: {type: scripted, commands: [{t: 0}]}

ball:
  radius: 0.075
  placements:
    every_s: 0.4
    settle_s: 0.15
    hold: true
    grid: {L: [0.2, 1.8, 0.2], Z: [0.0, 0.7, 0.1], azimuths_deg: [0, 90, -90], robot: stereo_robot, camera: lower}

grid_metrics:
  - {name: vstereo.grid, estimate: vstereo.obstacle, robot: stereo_robot, camera: lower, L: [0.2, 1.8, 0.2], Z: [0.0, 0.7, 0.1]}

expect:
  vstereo.nan_count: {max: 0}
