# localization: the robot's pose from landmark observations and odometry (docs/sun2004_method.md),
# and the ball's 3D position from RFC Stuttgart's omni + perspective stereo (docs/stuttgart_method.md).
# Eigen and optics only: never OpenCV, OSMesa or Bullet, so estimators run anywhere.
omnisim_library(localization
  SOURCES
    src/field_map.cpp
    src/measurement.cpp
    src/cases.cpp
    src/frame_localizer.cpp
    src/pose_filter.cpp
    src/gamallo_map.cpp
    src/gamallo_merit.cpp
    src/gamallo_search.cpp
    src/gamallo_mcl.cpp
    src/stuttgart.cpp
    src/stuttgart_ball_flight.cpp
    src/stuttgart_tracker.cpp
    src/stuttgart_calibration.cpp
    src/vstereo.cpp
    src/vstereo_pose.cpp
  DEPS optics core Eigen3::Eigen)
