# runner: scenarios and the closed loop (docs/scenarios.md). Scenario files, the stage
# interfaces (perception, localization, control) and their registry, the loop over the physics
# and the renderer, and the outputs (truth.csv, estimates.csv, metrics.json, world.json).
omnisim_library(runner
  SOURCES
    src/builtins.cpp
    src/camera_truth.cpp
    src/grid_scores.cpp
    src/ground.cpp
    src/object_scores.cpp
    src/metric_table.cpp
    src/outputs.cpp
    src/world_json.cpp
    src/registry.cpp
    src/run.cpp
    src/scenario_file.cpp
    src/world_physics.cpp
  DEPS config optics scene sim render opencv_core
  PRIVATE_DEPS opencv_imgproc opencv_imgcodecs)
