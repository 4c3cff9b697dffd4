%YAML:1.0
---
# A hand-written example of a cv::fisheye calibration saved with cv::FileStorage: K, D
# (k1..k4) and the image size. Numbers in the range of a 180-degree fisheye, chosen.
image_width: 640
image_height: 480
K: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 146.2, 0., 319.1, 0., 146.0, 240.6, 0., 0., 1. ]
D: !!opencv-matrix
   rows: 4
   cols: 1
   dt: d
   data: [ 0.021, -0.0043, 0.0011, -0.00012 ]
