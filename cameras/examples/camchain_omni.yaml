# A hand-written Kalibr camchain (kalibr_calibrate_cameras' camchain.yaml) of one omni camera:
# camera_model omni, intrinsics [xi, fu, fv, pu, pv], distortion_model radtan
# [k1, k2, r1, r2]. Numbers chosen, not a real calibration.
cam0:
  cam_overlaps: []
  camera_model: omni
  distortion_coeffs: [-0.1905, 0.0421, 0.0004, -0.0002]
  distortion_model: radtan
  intrinsics: [0.88, 305.7, 305.1, 375.2, 240.9]
  resolution: [752, 480]
  rostopic: /cam0/image_raw
