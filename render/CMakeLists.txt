# render: images of what the cameras see. The camera-model grid of `omnisim camera`, and the
# OSMesa scene renderer (docs/rendering.md): OpenGL 4.5 core, off-screen, llvmpipe on a CPU.
omnisim_library(render
  SOURCES
    src/camera_grid.cpp
    src/camera_rays.cpp
    src/environment.cpp
    src/gl_context.cpp
    src/glare.cpp
    src/id_legend.cpp
    src/meshes.cpp
    src/pieces.cpp
    src/renderer.cpp
    src/sensor_post.cpp
    src/shutter.cpp
    src/shaders.cpp
  DEPS core optics scene opencv_core opencv_imgproc
  PRIVATE_DEPS PkgConfig::OSMESA opencv_imgcodecs)
