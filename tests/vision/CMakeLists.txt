# tests for vision/: the projection table, calibration, colours, blobs and the seam, distance
# calibration, ball tracking and the whole perception step on synthetic frames; the field map
# comes from the shipped world through pipelines::FieldMapFromWorld, as in a run.
omnisim_test(vision_test
  SOURCES
    vision_fixtures.cpp
    panorama_test.cpp
    calibration_test.cpp
    colour_test.cpp
    blobs_test.cpp
    range_calibration_test.cpp
    ball_tracker_test.cpp
    perception_test.cpp
    ceiling_lights_test.cpp
    ball_detector_test.cpp
  DEPS vision localization config scene pipelines opencv_core opencv_imgproc)

# BallDetector on rendered frames of RFC Stuttgart's two cameras (the renderer, the scene file
# and the learned colours/stuttgart.yaml).
omnisim_test(ball_detector_render_test
  SOURCES ball_detector_render_test.cpp
  DEPS vision render scene config)

# VStereoDetector on rendered frames of the vertical stereo pair (scenes/vertical_stereo.yaml,
# colours/vstereo.yaml): post bearings, ball rays, radial matching, the rim and blocked sectors.
omnisim_test(vstereo_detector_test
  SOURCES vstereo_detector_test.cpp
  DEPS vision render scene config)
target_include_directories(vstereo_detector_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)  # vstereo_rig.h

# The vertical stereo's calibration in the loop (vision/vstereo_calibration.h) on rendered frames
# of decalibrated physical cameras: the mirror centre from its dark disc, the relative azimuth
# from the posts, the elevations from the posts' tops (the rig's pose from their bearings).
omnisim_test(vstereo_calibration_test
  SOURCES vstereo_calibration_test.cpp
  DEPS vision localization render scene config)
target_include_directories(vstereo_calibration_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)  # vstereo_rig.h
