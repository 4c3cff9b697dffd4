# The omni camera of the plan test (cameras/stuttgart_omni.yaml's values, so that the test
# does not change when that file does).
model: hyperbolic
image: {width: 640, height: 480}
pinhole: {fx: 525, fy: 525, cx: 319.5, cy: 239.5}
mirror: {a: 0.045, b: 0.0397, rim_radius: 0.037, blind_radius: 0.0025}
