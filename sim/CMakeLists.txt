# sim: the physics (Bullet, double precision). Bullet stays behind the interface: the public
# headers need only Eigen, so code that includes them does not see Bullet.
omnisim_library(sim
  SOURCES
    src/world.cpp
    src/ball.cpp
    src/wheels.cpp
    src/odometry.cpp
    src/robot.cpp
    src/kick.cpp
    src/path_follower.cpp
    src/simulation.cpp
  DEPS core Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::BULLET)
