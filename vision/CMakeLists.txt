# vision: Sun, Cao and Hong's omnidirectional vision (docs/sun2004_method.md): cylindrical
# projection, colour classes, blobs, distance calibration, ball tracking, and the perception
# step that turns an omni image into localization's observations. OpenCV, optics, config (for
# the strict colour-thresholds and world files), localization's data types (observations, field
# map, pose; none of its estimators) and scene (privately: the goal's geometry for the synthetic
# field); never Bullet, OSMesa, render or sim.
omnisim_library(vision
  SOURCES
    src/panorama.cpp
    src/calibration.cpp
    src/colour.cpp
    src/blobs.cpp
    src/range_calibration.cpp
    src/perception.cpp
    src/ball_tracker.cpp
    src/synthetic_field.cpp
    src/field_map_file.cpp
    src/ceiling_lights.cpp
  DEPS optics localization opencv_core opencv_imgproc
  PRIVATE_DEPS config scene)

# build/omnisim-bench-sun2004: vision + localization per 320x240 frame (docs/sun2004_method.md).
if(OMNISIM_BUILD_BENCHMARKS)
  add_executable(omnisim-bench-sun2004 ${PROJECT_SOURCE_DIR}/bench/sun2004_bench.cpp)
  target_link_libraries(omnisim-bench-sun2004 PRIVATE vision localization config benchmark::benchmark)
  target_compile_definitions(omnisim-bench-sun2004 PRIVATE OMNISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(omnisim-bench-sun2004 PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  omnisim_warnings(omnisim-bench-sun2004)
endif()

# build/omnisim-bench-gamallo: Gamallo et al.'s light detection, merit function, search and
# Monte Carlo step per image, single-threaded (docs/results/gamallo.md).
if(OMNISIM_BUILD_BENCHMARKS)
  add_executable(omnisim-bench-gamallo ${PROJECT_SOURCE_DIR}/bench/gamallo_bench.cpp)
  target_link_libraries(omnisim-bench-gamallo PRIVATE vision localization config opencv_imgproc benchmark::benchmark)
  target_compile_definitions(omnisim-bench-gamallo PRIVATE OMNISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  set_target_properties(omnisim-bench-gamallo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  omnisim_warnings(omnisim-bench-gamallo)
endif()
