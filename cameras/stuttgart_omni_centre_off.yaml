# RFC Stuttgart (seed 001): what the robot's software believes of the omni camera in
# scenarios/stuttgart_decalibrated.yaml: cameras/stuttgart_omni.yaml with the mirror's centre in
# the image 3 px right of and 2 px above where it really is (Sec. III.B: "small decalibrations
# concerning the midpoint of the mirror in the image lead to deviations in this angle"). A
# scenario uses it as a camera's `calibration:` while the renderer uses the true file.
#
# Sensor frame: origin at the mirror's outer focus F1 (the single viewpoint), z up along the
# mirror axis; the camera's pinhole sits at the inner focus F2 = (0, 0, -2c).
# Sec. III.A: "directed upwards towards a hyperbolic mirror which is mounted 12 cm above the
#   camera"; "the height of a robot in RoboCup is limited to 80 cm which therefore is the
#   height of our mirror above ground". Read as: F1 - F2 = 2c = 0.12 m, and F1 (which lies at
#   the height of the mirror's rim, see rim_radius) 0.80 m above the floor. The mounting
#   itself belongs in the scenario: floor points are (x, y, -0.80) in this frame.
# The paper gives no mirror shape, lens or image size; those below are chosen.
model: hyperbolic
# chosen: 640x480, the usual RoboCup camera; the 160 px radius below needs at least 320 rows.
image: {width: 640, height: 480}
# the principal point: the true one (319.5, 239.5) plus (3, -2) px. fx = fy = 525: chosen so that the rim is imaged at radius 525 * 0.3045 = 160 px: Sec. III.B,
#   the distance of a point to the image centre "has a resolution of only 160 pixels in our
#   image". (A 4 mm lens at 7.5 um pixels.) Square pixels, centred principal point: chosen.
pinhole: {fx: 525, fy: 525, cx: 322.5, cy: 237.5}
# a = 0.045, b = 0.0397: chosen with c = sqrt(a^2 + b^2) = 0.0600 (2c = 0.12 m, Sec. III.A);
#   eccentricity 1.33, a 7.4 cm mirror.
# rim_radius = 0.037: chosen so that the rim sits 1.5 mm above F1 and is seen at elevation
#   +2.3 degrees: the camera sees nothing much above the mirror's height, as Sec. III.A says
#   (the front camera's view is "covered by the field of view of the omnidirectional camera
#   except for the upper part of the image showing obstacles above the height of the mirror").
# blind_radius = 0.0025: chosen, the reflection of the camera itself (a lens housing ~2 cm in
#   radius, 12 cm below F1, fills the central 9.5 degrees around the nadir).
mirror: {a: 0.045, b: 0.0397, rim_radius: 0.037, blind_radius: 0.0025}
