# core: the small vocabulary every module shares, on Eigen alone: the angle constants, planar
# poses and twists, the seeded random streams and the parameter-rule error. Nothing here knows
# about files, images or physics, so optics and everything above it can use it.
omnisim_library(core
  SOURCES
    src/pose2.cpp
    src/random.cpp
  DEPS Eigen3::Eigen)
