# Sun et al. 2004, Case I's error (sun2004.case_I.position_error_m.mean and the rest of the
# scenario's metrics) over the 1380 poses of sun2004_grid, against the omni camera's height above
# the floor (the mirror's: the conical camera's sensor frame; its nominal 0.60 m, which the
# software is told too) and the image noise (noise_sigma, grey levels; 2.5 in sun2004_grid).
# 3 x 3 cells of 3 seeds: 27 jobs of 10 to 20 s each (docs/sweeps.md). Run at full size:
# docs/results/sweeps.md.
#   omnisim sweep scenarios/sweeps/sun2004_case1_height_noise.yaml --out out/sweeps/sun2004_case1
#   omnisim merge out/sweeps/sun2004_case1
scenario: sun2004_grid
seeds: [1, 2, 3]
axes:
  robots.jiaolong.cameras.omni.pose.position.2: [0.50, 0.60, 0.70]
  robots.jiaolong.cameras.omni.sensor.noise_sigma: [0, 2.5, 5]
# Case I refined by least squares (ours) and the paper's closed form, position and heading.
plots: [sun2004.case_I.position_error_m.mean, sun2004.case_I.heading_error_deg.mean,
        sun2004.paper.case_I.position_error_m.mean, sun2004.paper.case_I.heading_error_deg.mean]
