# tests for localization/: every case and the filter on synthetic observations computed from
# known poses (Eigen only, like the library).
omnisim_test(localization_test
  SOURCES
    synthetic_observations.cpp
    measurement_test.cpp
    cases_test.cpp
    frame_localizer_test.cpp
    pose_filter_test.cpp
  DEPS localization)
# tests for Gamallo et al.'s localization (localization/gamallo_*.h): Map(P) against the lens
# model, the merit function, the search, the symmetry report and the Monte Carlo filter; config
# only to read the shipped camera file.
omnisim_test(gamallo_localization_test
  SOURCES
    gamallo_fixtures.cpp
    gamallo_map_test.cpp
    gamallo_merit_test.cpp
    gamallo_search_test.cpp
    gamallo_mcl_test.cpp
  DEPS localization config test_support)
# tests for RFC Stuttgart's omni + perspective stereo (localization/stuttgart*.h): the four
# methods, the ball model and tracker, the pan/tilt calibration; config only to read the shipped
# camera files.
omnisim_test(stuttgart_localization_test
  SOURCES
    stuttgart_fixtures.cpp
    stuttgart_flight_truth.cpp
    stuttgart_test.cpp
    stuttgart_ball_flight_test.cpp
    stuttgart_tracker_test.cpp
    stuttgart_calibration_test.cpp
  DEPS localization config)
# tests for the omni-directional vertical stereo (localization/vstereo*.h): eq. (1), the common
# view and the radial epipolar range; eq. (2), its singular circle, the least-squares pose and the
# filter; config only to read the shipped camera files.
omnisim_test(vstereo_localization_test
  SOURCES
    vstereo_test.cpp
    vstereo_pose_test.cpp
  DEPS localization config)
