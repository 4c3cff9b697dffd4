cmake_minimum_required(VERSION 3.22)
project(omnisim VERSION 0.1.0 LANGUAGES CXX)

# omnisim: simulation-in-the-loop testbed for omnidirectional robot vision.
# Module dependency arrows point one way (see docs/architecture.md):
#   optics (Eigen only) <- config (yaml-cpp) <- render (OpenCV, OSMesa) <- cli
#   sim (Bullet), vision (OpenCV), localization (Eigen) join as they land.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(OMNISIM_WERROR "Treat compiler warnings as errors (on in ./test.sh and CI)" OFF)
option(OMNISIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(OMNISIM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(OMNISIM_SANITIZE
  "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer (./test.sh --sanitize)" OFF)
option(OMNISIM_BUILD_FUZZERS "Build the libFuzzer harnesses in fuzz/ (clang only; scripts/fuzz.sh)" OFF)

# ASan + UBSan, float-cast-overflow included (GCC's `undefined` leaves it out), every report
# fatal so that a finding fails its test; on every target, tests included (./test.sh
# --sanitize builds build-sanitize/ this way). The fuzzers need clang and the same sanitizers,
# and libFuzzer's coverage instrumentation on the code they reach.
if(OMNISIM_BUILD_FUZZERS AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "omnisim: OMNISIM_BUILD_FUZZERS needs clang (libFuzzer): "
                      "configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
if(OMNISIM_SANITIZE OR OMNISIM_BUILD_FUZZERS)
  set(OMNISIM_SANITIZER_FLAGS
      -fsanitize=address,undefined,float-cast-overflow -fno-sanitize-recover=all
      -fno-omit-frame-pointer)
  if(OMNISIM_BUILD_FUZZERS)
    list(APPEND OMNISIM_SANITIZER_FLAGS -fsanitize=fuzzer-no-link)
  endif()
  add_compile_options(${OMNISIM_SANITIZER_FLAGS})
  add_link_options(${OMNISIM_SANITIZER_FLAGS})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(OmnisimDependencies)
include(OmnisimTargets)

# The Python package `omnisim` and `type: python` stages (python/, docs/python.md): on when
# pybind11 is found; off in the sanitizer build (a plain python3 cannot load ASan code). With it
# the libraries are position-independent, to link into the extension module.
set(OMNISIM_PYTHON_DEFAULT OFF)
if(pybind11_FOUND AND NOT OMNISIM_SANITIZE AND NOT OMNISIM_BUILD_FUZZERS)
  set(OMNISIM_PYTHON_DEFAULT ON)
endif()
option(OMNISIM_BUILD_PYTHON "Build the Python package omnisim (pybind11) and Python stages"
       ${OMNISIM_PYTHON_DEFAULT})
if(OMNISIM_BUILD_PYTHON AND NOT pybind11_FOUND)
  omnisim_missing("pybind11 with Python 3's headers" "pybind11-dev python3-dev")
endif()

# The binaries land at the top of the build tree: build/omnisim, build/omnisim-bench.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_subdirectory(core)
add_subdirectory(optics)
add_subdirectory(config)
add_subdirectory(sim)
add_subdirectory(scene)
add_subdirectory(localization)
add_subdirectory(vision)
add_subdirectory(render)
add_subdirectory(runner)
add_subdirectory(pipelines)
add_subdirectory(sweep)
if(OMNISIM_BUILD_PYTHON)
  add_subdirectory(python)
endif()
add_subdirectory(cli)

if(OMNISIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(OMNISIM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

if(OMNISIM_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
