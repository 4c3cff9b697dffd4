# scene: the world, its moving bodies and its cameras, as data; world and scene files.
omnisim_library(scene
  SOURCES
    src/pose.cpp
    src/elements.cpp
    src/robot.cpp
    src/pillar.cpp
    src/checkerboard.cpp
    src/world_file.cpp
    src/world_effects.cpp
    src/scene_file.cpp
  DEPS optics Eigen3::Eigen
  PRIVATE_DEPS config)
# Bare world names resolve in <data root>/worlds; the data root is $OMNISIM_DATA_DIR, else this
# source tree.
target_compile_definitions(scene PRIVATE OMNISIM_DEFAULT_DATA_DIR="${PROJECT_SOURCE_DIR}")
