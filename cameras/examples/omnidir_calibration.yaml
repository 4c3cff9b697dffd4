%YAML:1.0
---
# A hand-written example in the form OpenCV's omnidir calibration sample
# (opencv_contrib/modules/ccalib/samples/omni_calibration.cpp, saveCameraParams) writes: the
# image size, camera_matrix (K), distortion_coefficients (D = k1, k2, p1, p2) and xi.
# Numbers chosen (a fisheye-like catadioptric camera), not a real calibration.
calibration_time: "Thu Dec 24 00:00:00 2026"
nFrames: 20
image_width: 640
image_height: 480
flags: 0
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 390.2, 0.0, 321.7, 0., 389.6, 238.4, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 4
   dt: d
   data: [ -0.21, 0.045, 0.0006, -0.0003 ]
xi: !!opencv-matrix
   rows: 1
   cols: 1
   dt: d
   data: [ 1.12 ]
rms: 0.31
