omnisim_test(render_test SOURCES camera_grid_test.cpp DEPS render)
# The OSMesa renderer: geometry against the camera models, seams, sensor model, determinism.
omnisim_test(renderer_test
  SOURCES geometry_test.cpp seam_test.cpp sensor_test.cpp shutter_test.cpp camera_mount_test.cpp pillar_test.cpp
    toolbox_models_test.cpp checkerboard_test.cpp hall_test.cpp paint_test.cpp cone_sphere_test.cpp shadow_test.cpp batch_test.cpp
    glare_test.cpp museum_daylight_test.cpp
    render_test_util.cpp
  DEPS render config test_support opencv_imgcodecs opencv_calib3d)
omnisim_test(render_cli_test SOURCES render_cli_test.cpp DEPS test_support opencv_imgcodecs)
