# Sun, Cao and Hong (2004): sun2004_grid's global localization over the field under the
# paper's conditions (issue 14): the physical camera differs from the calibration the software
# has, and the field from the map it believes. Every value was chosen, its source beside it,
# before this scenario was first run; docs/results/sun2004.md ("Under the paper's conditions")
# puts the result beside the paper's claims and sun2004_grid's ideal run, and
# scenarios/sweeps/sun2004_real_sensitivity.yaml switches each effect off alone.
#
# The paper gives the camera (a conical mirror over a CCD, 320 x 240, 15 frames per second)
# and its range calibration (Lagrange interpolation of ball placements), but no calibration
# error and no field survey. The sizes are chosen, the same as for the other seed papers' rigs
# (stuttgart_static_real, vstereo_grid_real):
#   the image centre   1 px per axis: chosen, a calibrated camera's residual
#   the focal length   1 %: chosen
#   the mount          2 mm (x, y, z) and 0.5 degrees (roll, pitch, yaw): chosen, a mirror
#                      mast aligned by hand
#   the field          every goal and corner post 2 cm off where the map has it, the whole
#                      field 0.5 % long or short: chosen, a field laid out with a tape
# The paper's calibration is in the loop (added after the first runs of this profile, with
# sun2004_grid's calibration_frames: a floor marker at 1.25-5 m, sun2004_calibration's ball
# distances moved out of the 1.1 m that Jiaolong's body hides): sun2004.paper reads its ranges
# from the Lagrange table fitted on these frames, rendered through the physical camera, over
# the image circle found in them; the refined variants from the believed model at the image
# scale the same frames fit.
# Not modelled (docs/results/sun2004.md says what each would add): a mirror tilted or offset
# against its lens, the 2004 CCD's interlaced fields (the grid's robot stands still: they
# would not move it).
#
#   omnisim run sun2004_grid_real --out out/sun2004_grid_real
name: sun2004_grid_real
description: "Sun 2004: the 1380-pose grid under the paper's conditions (calibration, mount and field survey errors)"
world: robocup_msl_2004
duration: 276.1
seed: 1
survey: {sigma_m: 0.02, scale: {sigma: 0.005}}
metrics: [timing]

robots:
  - name: jiaolong
    team: cyan
    height: 0.45
    mast_height: 0.60
    mirror_radius: 0.06
    mirror_height: 0.025
    placements:
      every_s: 0.2
      grid: {min: [-5.5, -3.5], max: [5.5, 3.5], step: 0.5, yaw_deg: [0, 90, 180, 270]}
    cameras:
      - {name: omni, file: cameras/sun2004_conical.yaml, pose: {position: [0, 0, 0.60]},
         rate_hz: 5, phase_s: 0.1, sensor: {noise_sigma: 2.5, blur_sigma: 0.5},
         truth: {centre_px: {sigma: [1.0, 1.0]}, focal_scale: {sigma: 0.01},
                 mount: {position_m: {sigma: [0.002, 0.002, 0.002]}, rotate_deg: {sigma: [0.5, 0.5, 0.5]}}},
         calibration_frames: {pose: {position: [0, 0]}, distances_m: [1.25, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0],
                              check_m: [1.75, 2.25, 2.75, 3.25, 3.75, 4.25, 4.75],
                              azimuths_deg: [0, 45, 135, 180, 225, 315]}}
    perception: {type: sun2004, colours: colours/sun2004_conical.yaml}
    localization: {type: sun2004, use: frame, forced_cases: true}
    processing_time: 0.05
    controller: {type: scripted, commands: [{t: 0}]}

# The issue's target under this profile (Case I refined at most a third of the paper's closed
# form) compares two metrics; docs/results/sun2004.md checks it. No fixed threshold here.
