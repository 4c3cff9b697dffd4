# The sensitivity of the vertical stereo's Table 1 under the paper's conditions (issue 14):
# vstereo_grid_real as it is (cell 0: its render and its calibration in the loop included),
# then with each of its errors switched off alone (a drawn error by {sigma: 0}, which keeps the
# other errors' draws as they were), per camera
# (one_at_a_time), 2 seeds a cell (each seed draws its own errors). docs/results/vstereo.md
# ("Under the paper's conditions") has the table.
#   omnisim sweep scenarios/sweeps/vstereo_real_sensitivity.yaml --out out/sweeps/vstereo_real_sensitivity
#   omnisim merge out/sweeps/vstereo_real_sensitivity
scenario: vstereo_grid_real
seeds: [1, 2]
axes:
  robots.stereo_robot.cameras.lower.truth.centre_px: [{sigma: [0, 0]}]
  robots.stereo_robot.cameras.upper.truth.centre_px: [{sigma: [0, 0]}]
  robots.stereo_robot.cameras.lower.truth.focal_scale: [{sigma: 0}]
  robots.stereo_robot.cameras.upper.truth.focal_scale: [{sigma: 0}]
  robots.stereo_robot.cameras.lower.truth.mount.position_m: [{sigma: [0, 0, 0]}]
  robots.stereo_robot.cameras.upper.truth.mount.position_m: [{sigma: [0, 0, 0]}]
  robots.stereo_robot.cameras.lower.truth.mount.rotate_deg: [{sigma: [0, 0, 0]}]
  robots.stereo_robot.cameras.upper.truth.mount.rotate_deg: [{sigma: [0, 0, 0]}]
  robots.stereo_robot.cameras.lower.truth.mirror_tilt_deg: [{sigma: [0, 0]}]
  robots.stereo_robot.cameras.upper.truth.mirror_tilt_deg: [{sigma: [0, 0]}]
  robots.stereo_robot.cameras.lower.truth.mirror_offset_m: [{sigma: [0, 0, 0]}]
  robots.stereo_robot.cameras.upper.truth.mirror_offset_m: [{sigma: [0, 0, 0]}]
sampling: one_at_a_time
