# Omni-directional vertical stereo (seed 002), "Localization and obstacles detection using
# omni-directional vertical stereo vision": two identical coaxial omnidirectional cameras, each
# a hyperboloidal mirror facing down over a CCD camera facing up (Sec. 2, Figs. 1, 3, 5).
# This file is the UPPER of the two cameras: its viewpoint lies 0.30 m above the lower camera's
# (BASELINE, below). vertical_stereo_lower.yaml is the other one, with the same parameters.
# docs/seed_cameras.md gives what it sees.
#
# Sensor frame: origin at the mirror's outer focus F1 (the viewpoint OM_i of Sec. 2), z up along
# the common axis; the pinhole sits at F2 = (0, 0, -2c).
# BASELINE: 0.30 m between the two viewpoints (bz_2 - bz_1 of eq. (1)). chosen: the paper gives
#   no number. Each unit (camera, 2c = 7.0 cm, mirror, acrylic cylinder) is about 15 cm tall,
#   and a support pillar holds the upper unit (Sec. 3: "occlusion occurs by the support pillar
#   in the image of lower camera"), so the viewpoints lie further apart than one unit; Table 1
#   keeps the horizontal error near 40 mm at L = 1.8 m, which with ~1 degree per pixel asks
#   for a baseline of about 0.3 m (subpixel ball centres). The scenario mounts the cameras.
# The paper gives no mirror or lens parameters; all numbers below but the image size are chosen.
model: hyperbolic
# Sec. 3: "two image capture/processing boards (HITACHI IP5005, 256 x 240 pixel)".
image: {width: 256, height: 240}
# fy = 364, fx = 291.2: chosen. A 4:3 video frame digitised as 256 x 240 has pixels 1.25 times
#   wider than tall, so fx = 0.8 fy and the mirror is imaged as an ellipse. fy puts the rim at
#   116 px vertically (93 px horizontally), filling the 240 rows (a ~5.5 mm lens on a 1/3"
#   CCD). cx, cy: the image centre, chosen.
pinhole: {fx: 291.2, fy: 364, cx: 127.5, cy: 119.5}
# a = 0.030, b = 0.018: chosen (c = 0.0350, eccentricity 1.17, asymptote 59 degrees above the
#   horizontal), a deep mirror that reaches well above the horizon.
# rim_radius = 0.0295: chosen so that the rim is seen at elevation +37.5 degrees. Table 1 is
#   the paper's only evidence of the field of view: a 75 mm ball is found by both cameras
#   at (L, Z) = (200, 0), (400, 200), (600, 300), (800, 500), (1000, 600), (1400, 700) mm but not
#   one row higher. With Z measured from the lower viewpoint, a whole ball in view of the lower
#   camera fits every cell but (1200, 700) for an upper field limit of 36.6 to 38.5 degrees.
# blind_radius = 0.0015: chosen, the camera's own reflection (a board camera ~2 cm in radius,
#   7 cm below F1) and the needle at the mirror's centre ("equipped with a needle to suppress
#   diffused reflection", Sec. 2): nothing within 17 degrees of the nadir is seen, so the
#   field spans elevations -72.9 to +37.5 degrees, about 1 degree per pixel vertically
#   (0.4 px per degree radially near the blind centre). Table 1 bounds it too: the paper's
#   upper camera saw the whole ball at (L, Z) = (200, 0) mm, whose lowest edge lies 68.3
#   degrees below the upper viewpoint. (Until 2026-12-23 this was 0.002, a blind centre at
#   -67 degrees, and that cell was not seen.)
mirror: {a: 0.030, b: 0.018, rim_radius: 0.0295, blind_radius: 0.0015}
