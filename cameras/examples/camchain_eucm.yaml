# A Kalibr camchain with an extended unified (eucm) camera, which omnisim refuses (it has no
# such model: docs/cameras.md).
cam0:
  camera_model: eucm
  distortion_coeffs: []
  distortion_model: none
  intrinsics: [0.6, 1.1, 190.0, 190.0, 254.9, 256.9]
  resolution: [512, 512]
