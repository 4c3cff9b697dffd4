# gamallo_domus_path_real with and without its reference error (the laser localizer whose pose
# labelled each image: 5 cm and 1 degree a reading): what the paper's ground truth adds to its
# figures. docs/results/realism.md ("Gamallo et al.") has the result.
#
#   omnisim sweep scenarios/sweeps/gamallo_real_reference.yaml --out out/sweeps/gamallo_real_reference
#   omnisim merge out/sweeps/gamallo_real_reference
scenario: gamallo_domus_path_real
seeds: [1, 2, 3, 4, 5, 6, 7, 8]
axes:
  reference: [{position_sigma_m: 0.05, heading_sigma_deg: 1.0}, {position_sigma_m: 0, heading_sigma_deg: 0}]
