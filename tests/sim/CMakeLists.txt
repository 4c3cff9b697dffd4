# tests for sim/ (physics, odometry, museum robot)
omnisim_test(sim_test
  SOURCES
    test_worlds.cpp
    ball_test.cpp
    robot_test.cpp
    odometry_test.cpp
    determinism_test.cpp
    museum_test.cpp
    model_test.cpp
  DEPS sim)
