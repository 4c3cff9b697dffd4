# tests for runner/ (scenarios, the closed loop, outputs) and `omnisim run` / `omnisim list`.
omnisim_test(runner_test
  SOURCES
    runner_test_util.cpp
    scenario_test.cpp
    bad_scenario_test.cpp
    no_truth_test.cpp
    closed_loop_test.cpp
    determinism_test.cpp
    outputs_test.cpp
    placements_scored_test.cpp
    ball_scenario_test.cpp
    match_test.cpp
    shots_test.cpp
    mount_events_test.cpp
    survey_test.cpp
    grid_test.cpp
    object_metrics_test.cpp
    stage_metrics_test.cpp
    reference_test.cpp
  DEPS runner pipelines test_support opencv_imgcodecs)
# object_metrics_test.cpp tests a part internal to runner/src (object_scores.h).
target_include_directories(runner_test PRIVATE ${PROJECT_SOURCE_DIR}/runner/src)
