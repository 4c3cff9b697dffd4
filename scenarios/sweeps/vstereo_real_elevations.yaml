# The vertical stereo under the paper's conditions (vstereo_grid_real, issue 14) with and
# without the elevations calibrated in the loop from the four posts' tops (`elevation_pairs`,
# docs/vstereo_method.md): the profile leaves it out, as the paper describes no calibration; 10
# pairs is what the centres and the azimuths use. 2 seeds a cell (each seed draws its own
# errors). docs/results/realism.md ("Vertical omni stereo") has the table.
#   omnisim sweep scenarios/sweeps/vstereo_real_elevations.yaml --out out/sweeps/vstereo_real_elevations
#   omnisim merge out/sweeps/vstereo_real_elevations
scenario: vstereo_grid_real
seeds: [1, 2]
axes:
  robots.stereo_robot.localization.elevation_pairs: [0, 10]
plots: [vstereo.grid.mean_horizontal_error_mm]
