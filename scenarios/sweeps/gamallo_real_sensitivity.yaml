# The sensitivity of Gamallo et al.'s experiment under the paper's conditions (issue 14):
# gamallo_domus_path_real as it is (cell 0), then with each of its effects switched off alone (a
# drawn error by {sigma: 0}, which keeps the other errors' draws as they were) (one_at_a_time),
# 8 seeds a cell (each seed draws its own survey, calibration and mount errors).
# docs/results/gamallo.md ("Under the paper's conditions") has the table.
#   omnisim sweep scenarios/sweeps/gamallo_real_sensitivity.yaml --out out/sweeps/gamallo_real_sensitivity
#   omnisim merge out/sweeps/gamallo_real_sensitivity
scenario: gamallo_domus_path_real
seeds: {from: 1, to: 8}
axes:
  survey.sigma_m: [0]
  survey.height_sigma_m: [0]
  robots.guide.cameras.ceiling.truth.centre_px: [{sigma: [0, 0]}]
  robots.guide.cameras.ceiling.truth.focal_scale: [{sigma: 0}]
  robots.guide.cameras.ceiling.truth.mount.rotate_deg: [{sigma: [0, 0, 0]}]
  robots.guide.cameras.ceiling.sensor.exposure_s: [0]
  robots.guide.cameras.ceiling.sensor.bloom: [0]
  robots.guide.mount_swing: [{roll_deg: 0, pitch_deg: 0}]
  render.daylight: [false]
  render.reflections: [false]
  robots.guide.cameras.ceiling.sensor.glare: [0]
sampling: one_at_a_time
