# pipelines: the seed papers' systems as runner stages (perception and localization types a
# scenario picks by name), registered by AddPipelines. Sits above runner, vision and
# localization; nothing below depends on it.
omnisim_library(pipelines
  SOURCES
    src/pipelines.cpp
    src/sun2004.cpp
    src/gamallo.cpp
    src/stuttgart.cpp
    src/vstereo.cpp
    src/msl_match.cpp
    src/world_maps.cpp
    src/mirror_landmarks.cpp
  DEPS runner
  PRIVATE_DEPS vision localization config scene opencv_core opencv_imgproc)

# build/omnisim-gamallo-figures: runs a Gamallo et al. scenario and draws the path, error and
# frame figures of docs/results/gamallo.md (docs/images/gamallo_*.png).
add_executable(omnisim-gamallo-figures tools/gamallo_figures.cpp)
target_link_libraries(omnisim-gamallo-figures PRIVATE pipelines runner scene localization config
                      opencv_core opencv_imgproc opencv_imgcodecs)
set_target_properties(omnisim-gamallo-figures PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
omnisim_warnings(omnisim-gamallo-figures)
