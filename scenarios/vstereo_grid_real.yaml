# Omni-directional vertical stereo (seed 002), the paper's Table 1 under the paper's conditions
# (issue 14): vstereo_grid's grid, with the physical cameras differing from the calibration the
# software has. Every value below was chosen, its source beside it, before this scenario was
# first run; docs/results/vstereo.md ("Under the paper's conditions") puts its table beside the
# paper's and scenarios/sweeps/vstereo_real_sensitivity.yaml switches each effect off alone.
#
# The paper's rig (Sec. 3, Fig. 1): each camera a hyperboloidal mirror and a CCD camera at the
# two ends of an acrylic resin cylinder; two such cameras on one vertical axis; images of
# 256 x 240 from HITACHI IP5005 boards (already vstereo_grid's). The paper gives no calibration
# procedure and no tolerance, so the sizes below are chosen, each said as such:
#   the image centre      1 px per axis per camera: the mirror's image circle fitted on a
#                         256 x 240 image (its rim a few hundred pixels long) places the
#                         centre to about a pixel; chosen, not measured
#   the focal length      1 % per camera: chosen, a CCD lens focused by hand on the mirror
#   the mount             each camera 2 mm (x, y, z) and 0.5 degrees (roll, pitch, yaw) off
#                         its nominal place on the common axis: two separate assemblies on a
#                         pillar, aligned by eye; chosen
#   the mirrors           each tilted 0.5 degrees (x, y) and moved 0.5 mm (x, y, z) against
#                         its lens in the acrylic cylinder: chosen, fitted by hand (added with
#                         the misaligned mirror of 2026-12-24, before the first run that had it)
# Not modelled (docs/results/vstereo.md says what each would add): the refraction of the
# acrylic cylinder's wall, the viewpoint's shift by a misaligned mirror (millimetres: the
# renderer keeps one viewpoint; docs/cameras.md measures it, 0.75 px at this grid's nearest
# row), and the paper's own measurement of where the ball stood.
#
#   omnisim run vstereo_grid_real --out out/vstereo_grid_real
#   /usr/bin/python3 scripts/vstereo_figures.py grid out/vstereo_grid_real
name: vstereo_grid_real
description: "vertical stereo: Table 1's grid under the paper's conditions (calibration, mount and mirror errors of both cameras)"
world: vertical_stereo_field
duration: 86.4
seed: 2
metrics: [localization, timing]
# The renderer's sampling as in vstereo_grid (4 cube texels per pixel pitch, 4 x 4 rays per
# pixel; docs/results/vstereo.md, "The render's sampling"), so that this profile differs from
# the ideal run only by the profile's effects.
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
         rate_hz: 10, phase_s: 0.0, sensor: {noise_sigma: 2.5, blur_sigma: 0.5},
         truth: {centre_px: {sigma: [1.0, 1.0]}, focal_scale: {sigma: 0.01},
                 mount: {position_m: {sigma: [0.002, 0.002, 0.002]}, rotate_deg: {sigma: [0.5, 0.5, 0.5]}},
                 mirror_tilt_deg: {sigma: [0.5, 0.5]}, mirror_offset_m: {sigma: [0.0005, 0.0005, 0.0005]}}}
      - {name: upper, file: cameras/vertical_stereo_upper.yaml, pose: {position: [0, 0, 0.70]},
         rate_hz: 10, phase_s: 0.0, sensor: {noise_sigma: 2.5, blur_sigma: 0.5},
         truth: {centre_px: {sigma: [1.0, 1.0]}, focal_scale: {sigma: 0.01},
                 mount: {position_m: {sigma: [0.002, 0.002, 0.002]}, rotate_deg: {sigma: [0.5, 0.5, 0.5]}},
                 mirror_tilt_deg: {sigma: [0.5, 0.5]}, mirror_offset_m: {sigma: [0.0005, 0.0005, 0.0005]}}}
    # The calibration in the loop (docs/vstereo_method.md, "Calibration in the loop"; added
    # after the first runs of this profile, which matched almost nothing): each camera's
    # principal point from the dark disc at its mirror's centre in its first 10 frames
    # (`centre_frames`), and the upper camera's azimuths against the lower's from the four posts
    # in the first 10 frame pairs (`azimuth_pairs`); 10 of each: 1 s at 10 Hz, the medians of
    # frames that differ only by the sensor noise and the ball's first two places.
    # Not the elevations (`elevation_pairs`, the posts' tops: docs/vstereo_method.md): the
    # paper describes no calibration, and a rig matches along radial lines without it, so the
    # paper's conditions leave it out. scenarios/sweeps/vstereo_real_elevations.yaml runs this
    # profile with and without it (docs/results/realism.md).
    perception: {type: vstereo, colours: colours/vstereo.yaml, pillar_sectors: [[168.4, -168.4]], centre_frames: 10}
    localization: {type: vstereo, obstacle_pose: odometry, azimuth_pairs: 10}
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
