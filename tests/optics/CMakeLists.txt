# tests for optics/
# optics_test: the models on their own (Eigen only, like the library).
omnisim_test(optics_test
  SOURCES
    invariants_test.cpp
    fisheye_test.cpp
    conical_bruteforce_test.cpp
    validate_test.cpp
    camera_test.cpp
    conversion_test.cpp
    fit_test.cpp
    misaligned_hyperbolic_test.cpp
  DEPS optics)

# optics_opencv_test: the hyperbolic and unified models against OpenCV's unified model
# (cv::omnidir), the Kannala-Brandt model against cv::fisheye.
# The only user of OpenCV's contrib module ccalib (libopencv-contrib-dev): required here, for
# this test, and by none of the libraries.
find_package(OpenCV QUIET COMPONENTS ccalib)
if(NOT OpenCV_FOUND)
  omnisim_missing("OpenCV contrib module ccalib (cv::omnidir, for optics_opencv_test)"
                  "libopencv-contrib-dev")
endif()
omnisim_test(optics_opencv_test
  SOURCES
    hyperbolic_omnidir_test.cpp
    toolbox_opencv_test.cpp
  DEPS optics opencv_core opencv_calib3d opencv_ccalib)

# optics_viewpoint_test: the image error of a misaligned hyperbolic mirror's one-viewpoint
# approximation, on the seed cameras as their files give them (config reads the files).
omnisim_test(optics_viewpoint_test
  SOURCES viewpoint_shift_test.cpp
  DEPS optics config)
# It solves the exact pixel with the Gauss-Newton that Project uses, internal to optics/src.
target_include_directories(optics_viewpoint_test PRIVATE ${PROJECT_SOURCE_DIR}/optics/src)
