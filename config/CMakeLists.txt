# config: strict reading of the YAML input files (camera files now; scenes and scenarios later).
omnisim_library(config
  SOURCES
    src/input_error.cpp
    src/yaml_reader.cpp
    src/camera_file.cpp
    src/yaml_document.cpp
  DEPS optics
  PRIVATE_DEPS yaml-cpp::yaml-cpp)
