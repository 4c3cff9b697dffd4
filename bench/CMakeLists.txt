# build/omnisim-bench: Google Benchmark programs (docs/physics.md quotes the numbers).
add_library(bench_scene STATIC bench_scene.cpp)
target_link_libraries(bench_scene PUBLIC render scene config)
target_compile_definitions(bench_scene PRIVATE OMNISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
omnisim_warnings(bench_scene)

add_executable(omnisim-bench physics_bench.cpp render_bench.cpp runner_bench.cpp)
target_link_libraries(omnisim-bench PRIVATE bench_scene sim render scene config runner benchmark::benchmark)
target_compile_definitions(omnisim-bench PRIVATE OMNISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(omnisim-bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
omnisim_warnings(omnisim-bench)

# build/omnisim-render-frames: a fixed number of benchmark frames, for instruction counts under
# callgrind (docs/benchmarks.md).
add_executable(omnisim-render-frames render_frames.cpp)
target_link_libraries(omnisim-render-frames PRIVATE bench_scene render opencv_imgcodecs)
set_target_properties(omnisim-render-frames PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
omnisim_warnings(omnisim-render-frames)

# build/omnisim-render-compare: one rendered image against another, the level differences
# (docs/benchmarks.md, a change to the renderer measured).
add_executable(omnisim-render-compare render_compare.cpp)
target_link_libraries(omnisim-render-compare PRIVATE opencv_core opencv_imgcodecs)
set_target_properties(omnisim-render-compare PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
omnisim_warnings(omnisim-render-compare)

# build/omnisim-render-fillrate: llvmpipe's fill rate at a frame's sizes against the renderer
# (docs/benchmarks.md, "The fill rate"); it uses render/'s GL helpers (gl_context.h) directly.
add_executable(omnisim-render-fillrate render_fillrate.cpp)
target_link_libraries(omnisim-render-fillrate PRIVATE bench_scene render PkgConfig::OSMESA)
target_include_directories(omnisim-render-fillrate PRIVATE ${PROJECT_SOURCE_DIR}/render/src)
set_target_properties(omnisim-render-fillrate PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
omnisim_warnings(omnisim-render-fillrate)

# build/omnisim-bench-sun2004: vision + localization per 320x240 frame (docs/sun2004_method.md).
add_executable(omnisim-bench-sun2004 sun2004_bench.cpp)
target_link_libraries(omnisim-bench-sun2004 PRIVATE vision localization pipelines scene config benchmark::benchmark)
target_compile_definitions(omnisim-bench-sun2004 PRIVATE OMNISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(omnisim-bench-sun2004 PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
omnisim_warnings(omnisim-bench-sun2004)

# build/omnisim-bench-gamallo: Gamallo et al.'s light detection, merit function, search and
# Monte Carlo step per image, single-threaded (docs/results/gamallo.md).
add_executable(omnisim-bench-gamallo gamallo_bench.cpp)
target_link_libraries(omnisim-bench-gamallo PRIVATE vision localization pipelines scene config opencv_imgproc benchmark::benchmark)
target_compile_definitions(omnisim-bench-gamallo PRIVATE OMNISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(omnisim-bench-gamallo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
omnisim_warnings(omnisim-bench-gamallo)

# build/omnisim-bench-stuttgart-vision: RFC Stuttgart's ball detection in both 640x480 cameras
# of a rendered frame pair (docs/results/stuttgart.md).
add_executable(omnisim-bench-stuttgart-vision stuttgart_vision_bench.cpp)
target_link_libraries(omnisim-bench-stuttgart-vision PRIVATE vision localization render scene config benchmark::benchmark)
target_compile_definitions(omnisim-bench-stuttgart-vision PRIVATE OMNISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(omnisim-bench-stuttgart-vision PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
omnisim_warnings(omnisim-bench-stuttgart-vision)

# build/omnisim-bench-vstereo: vertical omni stereo's detection, radial matching, eq. (1), eq. (2),
# least-squares pose and filter per 256x240 frame pair (docs/results/vstereo.md).
add_executable(omnisim-bench-vstereo vstereo_bench.cpp)
target_link_libraries(omnisim-bench-vstereo PRIVATE vision localization render scene config benchmark::benchmark)
target_compile_definitions(omnisim-bench-vstereo PRIVATE OMNISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(omnisim-bench-vstereo PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
omnisim_warnings(omnisim-bench-vstereo)

# build/omnisim-vstereo-sweep: the vertical stereo pair's ball rays and eq. (1) over Table 1's grid
# under chosen render and detector settings, a measurement (docs/results/vstereo.md, "The
# render's sampling"); its rig is the detector test's (tests/support/vstereo_rig.h).
add_executable(omnisim-vstereo-sweep vstereo_sweep.cpp)
target_link_libraries(omnisim-vstereo-sweep PRIVATE vision render scene config opencv_imgcodecs opencv_imgproc)
target_include_directories(omnisim-vstereo-sweep PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(omnisim-vstereo-sweep PRIVATE OMNISIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(omnisim-vstereo-sweep PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
omnisim_warnings(omnisim-vstereo-sweep)
