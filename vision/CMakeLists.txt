# vision: Sun, Cao and Hong's omnidirectional vision (docs/sun2004_method.md): cylindrical
# projection, colour classes, blobs, distance calibration, ball tracking, and the perception
# step that turns an omni image into localization's observations. OpenCV, optics, config (for
# the strict colour-thresholds file), localization's data types (observations, field map, pose;
# none of its estimators) and scene (the goal's geometry and the ball's size for the synthetic
# field); never Bullet, OSMesa, render or sim.
omnisim_library(vision
  SOURCES
    src/panorama.cpp
    src/calibration.cpp
    src/colour.cpp
    src/blobs.cpp
    src/range_calibration.cpp
    src/perception.cpp
    src/sun2004_calibration.cpp
    src/ball_tracker.cpp
    src/synthetic_field.cpp
    src/ceiling_lights.cpp
    src/ball_detector.cpp
    src/vstereo_detector.cpp
    src/vstereo_calibration.cpp
  DEPS core optics localization scene opencv_core opencv_imgproc
  PRIVATE_DEPS config)
