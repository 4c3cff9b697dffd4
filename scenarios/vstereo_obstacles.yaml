# Omni-directional vertical stereo (seed 002) beyond the paper's one ball: several obstacles at
# once, some behind others, while the robot drives. The ball on its stand, a robot crossing
# back and forth, a robot standing behind a person-sized dark cylinder (hidden from the start),
# each found in both coaxial images (the ball by its colour, the robots and the person as dark
# `robot`-class blobs: their foot where they meet the floor, matched along the radial line and
# triangulated by eq. (1)), and matched to the truth per object by the runner
# (`object_metrics:`): detected, missed, hidden behind a nearer object, false.
#
#   omnisim run vstereo_obstacles --out out/vstereo_obstacles
#   /usr/bin/python3 scripts/vstereo_figures.py obstacles out/vstereo_obstacles
name: vstereo_obstacles
description: "vertical stereo: the ball, two robots and a person-sized cylinder found and matched per object while the robot drives"
world: vertical_stereo_field
duration: 16.0
seed: 3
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
    start: {position: [-1.5, 0.0], yaw_deg: 0}
    footprint: [0.40, 0.40]
    height: 0.30
    mast_height: 0.395
    mirror_radius: 0.0295
    mirror_height: 0.028
    pillar: {offset: [-0.06, 0.0], radius: 0.012, from_z: 0.423, to_z: 0.60, colour: [0.12, 0.12, 0.13]}
    cameras:
      - {name: lower, file: cameras/vertical_stereo_lower.yaml, pose: {position: [0, 0, 0.40]},
         rate_hz: 10, phase_s: 0.0, sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
      - {name: upper, file: cameras/vertical_stereo_upper.yaml, pose: {position: [0, 0, 0.70]},
         rate_hz: 10, phase_s: 0.0, sensor: {noise_sigma: 2.5, blur_sigma: 0.5}}
    # Obstacles: the dark `robot` class, never in the pixels that see the robot's own body (its
    # design: the 0.4 m square, 0.3 m high box; below it the lower camera sees no floor nearer
    # than 0.8 to 1.1 m); steeper than -54 degrees the upper camera sees the lower camera's
    # mirror and the pillar (dark too), so its obstacles start above that.
    perception: {type: vstereo, colours: colours/vstereo.yaml, pillar_sectors: [[168.4, -168.4]],
                 obstacles: [robot], self_body: {size: [0.40, 0.40], height: 0.30},
                 obstacle_min_elevation_deg: [-90.0, -54.0]}
    localization: {type: vstereo}
    controller:
      type: waypoint
      speed: 0.2
      waypoints: [{position: [-1.5, 0.0], yaw_deg: 0}, {position: [-0.4, 0.0]}, {position: [0.6, 0.15]},
                  {position: [1.5, 0.0]}]

occluders:
  - name: crossing
    team: magenta
    start: {position: [0.9, 0.8], yaw_deg: 180}
    motion: {type: path, speed: 0.3, loop: true, waypoints: [{position: [-0.7, 0.8]}, {position: [0.9, 0.8]}]}
  - name: behind
    team: magenta
    start: {position: [0.5, -1.0], yaw_deg: 90}

ball:
  radius: 0.075
  placements: {every_s: 16.0, hold: true, positions: [[0.4, -0.45, 0.70]]}
props:
  - cylinder: {name: ball_stand, position: [0.4, -0.45, 0.3125], radius: 0.01, height: 0.625, colour: grey}
  - cylinder: {name: person, position: [-0.5, -0.5, 0.85], radius: 0.2, height: 1.7, colour: [0.10, 0.10, 0.11]}

object_metrics:
  - {name: vstereo.objects_run, estimate: vstereo.objects, robot: stereo_robot,
     objects: [ball, crossing, behind, person], range: [1.2, 2.5]}

expect:
  vstereo.nan_count: {max: 0}
