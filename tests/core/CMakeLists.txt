# tests for core/: the planar poses and the seeded random streams.
omnisim_test(core_test
  SOURCES
    pose2_test.cpp
    random_test.cpp
    streams_test.cpp
  DEPS core)
