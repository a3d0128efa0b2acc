# Tests of render/: scenes and time series, OSMesa pixels and a golden image,
# the video written and decoded back, plots and reports (NoOp backend).
# synthetic_run.hpp (all but test_render_gl) edits summary.json with nlohmann::json.
cddr_test(test_render_scene    SOURCES test_render_scene.cpp    LIBS cddr_render cddr_scenario cddr::plugin nlohmann_json::nlohmann_json)
cddr_test(test_render_gl       SOURCES test_render_gl.cpp       LIBS cddr_render cddr_scenario)
cddr_test(test_render_pipeline SOURCES test_render_pipeline.cpp LIBS cddr_render cddr_scenario PkgConfig::CDDR_FFMPEG nlohmann_json::nlohmann_json)
cddr_test(test_render_compare  SOURCES test_render_compare.cpp  LIBS cddr_render cddr_scenario nlohmann_json::nlohmann_json)
cddr_test(test_render_plots    SOURCES test_render_plots.cpp    LIBS cddr_render cddr_scenario nlohmann_json::nlohmann_json)
