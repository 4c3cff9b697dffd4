# pipelines: the seed papers' systems as runner stages (perception and localization types a
# scenario picks by name), registered by AddPipelines. Sits above runner, vision and
# localization; nothing below depends on it.
omnisim_library(pipelines
  SOURCES
    src/pipelines.cpp
    src/sun2004.cpp
  DEPS runner
  PRIVATE_DEPS vision localization config scene opencv_core opencv_imgproc)
