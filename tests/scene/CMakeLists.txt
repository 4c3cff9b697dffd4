# tests for scene/: world and scene files, robot templates, poses, the goal's geometry.
omnisim_test(scene_test
  SOURCES
    world_files_test.cpp
    scene_files_test.cpp
    malformed_files_test.cpp
    robot_test.cpp
    goal_geometry_test.cpp
    pillar_test.cpp
    world_effects_test.cpp
  DEPS scene config test_support)
