# libFuzzer harnesses for every input loader (fuzz/README.md; scripts/fuzz.sh runs them).
# Built only with -DOMNISIM_BUILD_FUZZERS=ON and clang; the top-level CMakeLists.txt then puts
# ASan, UBSan and libFuzzer's coverage instrumentation on every library they link.
# omnisim_fuzzer(NAME SOURCES ... DEPS ... [DEFINITIONS ...]): build/fuzz/NAME.
function(omnisim_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;DEFINITIONS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  target_compile_definitions(${name} PRIVATE OMNISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             ${ARG_DEFINITIONS})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  omnisim_warnings(${name})
endfunction()

omnisim_fuzzer(camera_file_fuzzer SOURCES camera_file_fuzzer.cpp DEPS config)
omnisim_fuzzer(world_file_fuzzer SOURCES world_file_fuzzer.cpp DEPS scene config)
omnisim_fuzzer(scene_file_fuzzer SOURCES scene_file_fuzzer.cpp DEPS scene config)
omnisim_fuzzer(scenario_file_fuzzer SOURCES scenario_file_fuzzer.cpp DEPS runner pipelines config)
omnisim_fuzzer(colours_fuzzer SOURCES colours_fuzzer.cpp DEPS vision config)
omnisim_fuzzer(beacon_map_fuzzer SOURCES beacon_map_fuzzer.cpp DEPS pipelines localization scene config)
set(stdin_sources stdin_rows_fuzzer.cpp ${PROJECT_SOURCE_DIR}/cli/camera_commands.cpp
                  ${PROJECT_SOURCE_DIR}/cli/args.cpp)
# cli/args.cpp maps runner::OutputWriteError to its exit code; camera_commands.cpp holds
# calibrate-check too (OpenCV's calibration, the scene's checkerboard).
set(stdin_deps config render runner scene opencv_imgcodecs opencv_calib3d opencv_ccalib)
omnisim_fuzzer(project_stdin_fuzzer SOURCES ${stdin_sources} DEPS ${stdin_deps})
omnisim_fuzzer(unproject_stdin_fuzzer SOURCES ${stdin_sources} DEPS ${stdin_deps}
               DEFINITIONS OMNISIM_FUZZ_UNPROJECT)
