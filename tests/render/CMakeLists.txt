# Tests of render/: scenes and time series, OSMesa pixels and a golden image,
# the video written and decoded back, plots and reports (NoOp backend).
cddr_test(test_render_scene    SOURCES test_render_scene.cpp    LIBS cddr_render)
cddr_test(test_render_gl       SOURCES test_render_gl.cpp       LIBS cddr_render)
cddr_test(test_render_pipeline SOURCES test_render_pipeline.cpp LIBS cddr_render PkgConfig::CDDR_FFMPEG)
cddr_test(test_render_compare  SOURCES test_render_compare.cpp  LIBS cddr_render)
