# stuttgart_static_real with and without its reference error (the paper's manual measurement of
# where the ball lay, 1 cm per axis): what the ground truth's own error adds to the tables.
# docs/results/realism.md ("RFC Stuttgart") has the result.
#
#   omnisim sweep scenarios/sweeps/stuttgart_real_reference.yaml --out out/sweeps/stuttgart_real_reference
#   omnisim merge out/sweeps/stuttgart_real_reference
scenario: stuttgart_static_real
seeds: [1, 2]
axes:
  reference.ball_sigma_m: [0.01, 0]
