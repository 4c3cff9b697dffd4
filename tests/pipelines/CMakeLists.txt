# tests for pipelines/ (the seed papers' systems as runner stages) and their command-line
# tools; the short rendered runs are the CI subset of the shipped sun2004 scenarios.
omnisim_test(pipelines_test
  SOURCES
    ${PROJECT_SOURCE_DIR}/tests/localization/synthetic_observations.cpp
    sun2004_pipeline_test.cpp
    world_maps_test.cpp
  DEPS pipelines runner vision localization scene config test_support)
target_include_directories(pipelines_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/localization)

# Gamallo et al.'s pipeline (pipelines/gamallo.h): stages, estimator, the CI subset of its scenarios.
omnisim_test(gamallo_pipeline_test
  SOURCES gamallo_pipeline_test.cpp
  DEPS pipelines runner localization scene config test_support)

# RFC Stuttgart's pipeline (pipelines/stuttgart.h): stages, metric names, the CI subset of its
# scenarios and `omnisim stuttgart-calibrate`'s arguments.
omnisim_test(stuttgart_pipeline_test
  SOURCES stuttgart_pipeline_test.cpp drive_to_test.cpp
  DEPS pipelines runner localization scene config test_support)
# drive_to_test.cpp tests a helper internal to pipelines/src.
target_include_directories(stuttgart_pipeline_test PRIVATE ${PROJECT_SOURCE_DIR}/pipelines/src)

# Omni-directional vertical stereo's pipeline (pipelines/vstereo.h): stages, metric names, the CI
# subset of its scenarios.
omnisim_test(vstereo_pipeline_test
  SOURCES vstereo_pipeline_test.cpp
  DEPS pipelines runner localization scene config test_support)
# Its ball-size check is a helper internal to pipelines/src.
target_include_directories(vstereo_pipeline_test PRIVATE ${PROJECT_SOURCE_DIR}/pipelines/src)

# Sun et al.'s calibration in the loop (vision/sun2004_calibration.h, `calibration_frames:`):
# the fitted tables against the truth camera, ideal and decalibrated; the stage's metrics.
omnisim_test(sun2004_calibration_test
  SOURCES sun2004_calibration_test.cpp
  DEPS pipelines runner vision scene config test_support)

# The museum's emitters mirrored in its floor against every Gamallo scenario's camera
# (docs/scenes.md, "Daylight and reflections"): a geometric bound, nothing rendered.
omnisim_test(floor_reflections_test
  SOURCES floor_reflections_test.cpp
  DEPS pipelines runner scene config)
