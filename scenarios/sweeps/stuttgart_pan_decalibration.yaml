# RFC Stuttgart's combination error (Tables I and II's stuttgart.combination.*) on
# stuttgart_static's 14 still balls against the front camera's pan decalibration: the true mount
# (the renderer's) turned about the robot's z axis by the swept angle (`truth.mount.rotate_deg`:
# [roll, pitch, yaw], added to the camera, whose nominal pose the software keeps), no
# recalibration. The combination takes the bearing from the omni camera and the distance from
# the front camera's ball size; the perspective method's bearing takes the pan (plotted beside
# it). 5 pan angles x 5 seeds (the seed draws the sensor noise): 25 jobs. Run at full size:
# docs/results/sweeps.md.
#   omnisim sweep scenarios/sweeps/stuttgart_pan_decalibration.yaml --out out/sweeps/stuttgart_pan
#   omnisim merge out/sweeps/stuttgart_pan      # plots/: the errors below against the pan
#   omnisim report out/sweeps/stuttgart_pan --out stuttgart_pan.html
scenario: stuttgart_static
seeds: {from: 1, to: 5}
axes:
  robots.rfc_1.cameras.front.truth.mount.rotate_deg: [[0, 0, 0], [0, 0, 0.5], [0, 0, 1], [0, 0, 2], [0, 0, 3]]
plots: [stuttgart.combination.rel_error_pct.avg, stuttgart.combination.rel_error_pct.h,
        stuttgart.combination.abs_error.phi, stuttgart.perspective.abs_error.phi]
