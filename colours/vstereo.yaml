# The vertical stereo pair's colour classes (seed 002; vision/vstereo_detector.h): the two
# 256 x 240 hyperbolic cameras (cameras/vertical_stereo_lower.yaml, _upper.yaml) on the
# vertical_stereo_field world, with 2.5 grey levels of noise and 0.5 px blur. Made by
#
#   omnisim run vstereo_training --out out/vstereo_training
#   omnisim learn-colours out/vstereo_training/frames --objects vertical_stereo --out colours/vstereo.yaml
#
# Colour classes in HLS for omnisim's vision (docs/sun2004_method.md): hue in degrees,
# an arc from the first value counter-clockwise to the second; lightness, saturation in [0, 1].
format: omnisim_colour_classes
description: "learned by omnisim learn-colours from 80 frames of out/vstereo_training/frames"
classes:
  - {name: goal_blue, hue_deg: [209.0, 227.0], lightness: [0.3129, 0.5380], saturation: [0.4149, 0.6714]}
  - {name: goal_yellow, hue_deg: [45.0, 63.0], lightness: [0.3639, 0.5616], saturation: [0.4855, 0.6871]}
  - {name: ball, hue_deg: [25.0, 45.0], lightness: [0.3522, 0.7694], saturation: [0.4659, 0.9929]}
  - {name: robot, hue_deg: [0.0, 360.0], lightness: [0.1678, 0.3851], saturation: [0.0000, 0.1263]}
  - {name: carpet, hue_deg: [115.0, 137.0], lightness: [0.4620, 0.5969], saturation: [0.2502, 0.4204]}
  - {name: post_red, hue_deg: [351.0, 9.0], lightness: [0.3600, 0.5773], saturation: [0.4149, 0.5929]}
  - {name: post_green, hue_deg: [119.0, 141.0], lightness: [0.3208, 0.5263], saturation: [0.2933, 0.4910]}
