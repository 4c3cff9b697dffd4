# tests for config/
omnisim_test(config_test SOURCES camera_file_test.cpp yaml_reader_test.cpp toolbox_import_test.cpp yaml_document_test.cpp
  DEPS config test_support)
# The malformed-file rows also run the omnisim program: build it before the test.
add_dependencies(config_test omnisim)
