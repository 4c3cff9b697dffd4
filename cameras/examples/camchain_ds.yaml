# A hand-written Kalibr camchain with a double-sphere camera (camera_model ds, intrinsics
# [xi, alpha, fu, fv, pu, pv], distortion_model none) and an equidistant one (camera_model
# pinhole, distortion_model equidistant [k1, k2, k3, k4]), in the range of the TUM VI
# dataset's 195-degree fisheyes. Numbers chosen.
cam0:
  T_cam_imu:
  - [-0.9995, 0.0297, -0.0105, 0.0475]
  - [0.0075, -0.0992, -0.9950, -0.0472]
  - [-0.0306, -0.9946, 0.0989, -0.0683]
  - [0.0, 0.0, 0.0, 1.0]
  cam_overlaps: [1]
  camera_model: ds
  distortion_coeffs: []
  distortion_model: none
  intrinsics: [-0.196, 0.629, 156.8, 156.7, 254.9, 256.9]
  resolution: [512, 512]
  rostopic: /cam0/image_raw
cam1:
  camera_model: pinhole
  distortion_coeffs: [0.00348, 0.000715, -0.00205, 0.000203]
  distortion_model: equidistant
  intrinsics: [190.98, 190.97, 254.93, 256.90]
  resolution: [512, 512]
  rostopic: /cam1/image_raw
