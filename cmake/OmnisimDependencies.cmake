# Finds every third-party dependency. Each comes from a Debian 12 package; when one is
# missing, configuration stops with a message that names the package to install.

include(FindPackageHandleStandardArgs)
find_package(PkgConfig QUIET)

function(omnisim_missing what debian_package)
  message(FATAL_ERROR
    "omnisim: ${what} not found. Install the Debian package '${debian_package}' "
    "(apt-get install ${debian_package}), or run ./test.sh which installs what is missing.")
endfunction()

find_package(Eigen3 3.3 QUIET NO_MODULE)
if(NOT TARGET Eigen3::Eigen)
  omnisim_missing("Eigen3" "libeigen3-dev")
endif()

find_package(yaml-cpp QUIET)
if(NOT yaml-cpp_FOUND)
  omnisim_missing("yaml-cpp" "libyaml-cpp-dev")
endif()
# Debian 12's yaml-cpp 0.7 exports a target without namespace.
if(TARGET yaml-cpp AND NOT TARGET yaml-cpp::yaml-cpp)
  add_library(yaml-cpp::yaml-cpp ALIAS yaml-cpp)
endif()

find_package(OpenCV QUIET COMPONENTS core imgproc imgcodecs)
if(NOT OpenCV_FOUND)
  omnisim_missing("OpenCV (core, imgproc, imgcodecs)" "libopencv-dev")
endif()
# OpenCV's contrib module ccalib (cv::omnidir) is needed by one test only, optics_opencv_test:
# tests/optics/CMakeLists.txt requires it there; no library uses it.

if(NOT PKG_CONFIG_FOUND)
  omnisim_missing("pkg-config" "pkg-config")
endif()
pkg_check_modules(OSMESA QUIET IMPORTED_TARGET osmesa)
if(NOT OSMESA_FOUND)
  omnisim_missing("OSMesa (off-screen Mesa)" "libosmesa6-dev")
endif()

# Bullet in double precision, so that physics is reproducible and accurate at field scale.
pkg_check_modules(BULLET QUIET IMPORTED_TARGET bullet-float64)
if(NOT BULLET_FOUND)
  omnisim_missing("Bullet physics (bullet-float64)" "libbullet-dev")
endif()

if(OMNISIM_BUILD_TESTS)
  find_package(GTest QUIET)
  if(NOT GTest_FOUND)
    omnisim_missing("GoogleTest" "googletest")
  endif()
endif()
if(OMNISIM_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(NOT benchmark_FOUND)
    omnisim_missing("Google Benchmark" "libbenchmark-dev")
  endif()
endif()

# The Python package (python/, docs/python.md): pybind11 (Debian's pybind11-dev) over Debian's
# own Python 3 (python3-dev; numpy for the arrays), not whichever python3 is first on the PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the package is built for")
endif()
find_package(Python3 QUIET COMPONENTS Interpreter Development)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
