# optics: the camera and mirror models. Depends on Eigen alone, so render, vision and
# localization can all use it without pulling in OpenCV, OSMesa or Bullet.
omnisim_library(optics
  SOURCES
    src/types.cpp
    src/rim.cpp
    src/perspective.cpp
    src/hyperbolic.cpp
    src/conical.cpp
    src/fisheye.cpp
    src/central.cpp
    src/unified.cpp
    src/kannala_brandt.cpp
    src/double_sphere.cpp
    src/scaramuzza.cpp
    src/conversion.cpp
    src/fit.cpp
    src/camera.cpp
    src/sensor.cpp
  DEPS core Eigen3::Eigen)
