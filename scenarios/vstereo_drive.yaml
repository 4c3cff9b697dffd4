# Omni-directional vertical stereo (seed 002): the paper's Sec. 4 drive, in closed loop. The
# robot of scenes/vertical_stereo.yaml starts at (-1.5, 0) facing +x and drives to (1.5, 0) on
# its own vision estimate (vstereo.fused: the filter of the four posts' bearings and the
# odometry), around the 75 mm ball on its 0.625 m stand at (0, 0) (the ball's centre 0.70 m up,
# Z = 0.30 m above the lower viewpoint), which it triangulates by eq. (1) from the radial match
# of its two 256 x 240, 10 Hz images (both with the sensor model on). Controller vstereo_avoid:
# 0.3 m/s, heading held, a clearance of 0.55 m centre to centre round the estimated ball (the
# body's half-diagonal 0.283 m, the ball's 0.075 m and 0.19 m to spare), stops within 2 cm of the
# goal by its estimate. The runner scores vstereo.drive.final_error_m and .min_clearance_m
# from the truth (approach_metrics, below); control.goal_error_m is the same final distance.
#
#   omnisim run vstereo_drive --out out/vstereo_drive
#   /usr/bin/python3 scripts/vstereo_figures.py drive out/vstereo_drive
name: vstereo_drive
description: "vertical stereo: (-1.5, 0) -> (1.5, 0) around the ball on its stand at (0, 0), on the fused vision estimate"
world: vertical_stereo_field
duration: 20.0
seed: 2
metrics: [localization, control, odometry, ball, timing]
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
    start: {position: [-1.5, 0.0], yaw_deg: 0}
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
    controller: {type: vstereo_avoid, goal: [1.5, 0.0], clearance: 0.55, speed: 0.3}

# The obstacle: the scenario's ball (so that vstereo.obstacle is scored against it), held on its
# stand as in scenes/vertical_stereo.yaml.
ball:
  radius: 0.075
  placements: {every_s: 20.0, hold: true, positions: [[0.0, 0.0, 0.70]]}
props:
  - cylinder: {name: obstacle_stand, position: [0, 0, 0.3125], radius: 0.01, height: 0.625, colour: grey}
  - cylinder: {name: obstacle_stand_foot, position: [0, 0, 0.005], radius: 0.12, height: 0.01, colour: grey}

# The drive's truth-side scores (docs/scenarios.md, "Approach metrics"): vstereo.drive.final_error_m
# (the true final distance from (1.5, 0)) and vstereo.drive.min_clearance_m (the closest true
# approach of the body's circumscribed circle, radius 0.283 m, to the ball's surface).
approach_metrics:
  - {name: vstereo.drive, robot: stereo_robot, goal: [1.5, 0.0]}
# The ball as an object the stereo finds, frame pair by frame pair: detected, missed (in range
# and in sight, not found), false (found where nothing is), and the found ones' error.
object_metrics:
  - {name: vstereo.drive.objects, estimate: vstereo.objects, robot: stereo_robot, objects: [ball], range: [0.3, 1.8]}

# The issue's targets: the goal within 50 mm, never within 0.15 m of the obstacle, no NaN.
expect:
  vstereo.drive.final_error_m: {max: 0.05}
  vstereo.drive.min_clearance_m: {min: 0.15}
  vstereo.nan_count: {max: 0}
