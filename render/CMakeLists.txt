# cddr_render: frames (Scene -> OSMesa/NoOp backend), FreeType overlay,
# H.264 video (libavcodec/libavformat), gnuplot plots and HTML reports.
# It reads a run's output directory only (timeseries.csv, summary.json,
# scene.json, scenario.yaml as text) through the run-output contract; it
# knows nothing of the simulation internals.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CDDR_OSMESA REQUIRED IMPORTED_TARGET GLOBAL osmesa)          # libosmesa6-dev
pkg_check_modules(CDDR_FREETYPE REQUIRED IMPORTED_TARGET GLOBAL freetype2)     # libfreetype-dev
pkg_check_modules(CDDR_PNG REQUIRED IMPORTED_TARGET GLOBAL libpng)             # libpng-dev
pkg_check_modules(CDDR_FFMPEG REQUIRED IMPORTED_TARGET GLOBAL
  libavcodec libavformat libavutil libswscale)                          # libav*-dev

add_library(cddr_render
  src/timeseries.cpp
  src/scene.cpp
  src/backend_osmesa.cpp
  src/backend_noop.cpp
  src/overlay.cpp
  src/png_io.cpp
  src/video.cpp
  src/plots.cpp
  src/workspace_plots.cpp
  src/html.cpp
  src/run_report.cpp
  src/comparison.cpp
  src/scenario_diff.cpp
  src/sweep_report.cpp
  src/render.cpp
)
add_library(cddr::render ALIAS cddr_render)
# The headers alone (types and the module table), for build/cddr, which
# reaches the code through cddr_render_module.
add_library(cddr_render_api INTERFACE)
target_include_directories(cddr_render_api INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(cddr_render_api INTERFACE cxx_std_17)
target_link_libraries(cddr_render
  PUBLIC cddr_render_api cddr_runfiles
  PRIVATE PkgConfig::CDDR_OSMESA PkgConfig::CDDR_FREETYPE PkgConfig::CDDR_PNG
          PkgConfig::CDDR_FFMPEG nlohmann_json::nlohmann_json)
target_compile_definitions(cddr_render PRIVATE
  CDDR_DEFAULT_FONT="/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
  CDDR_DEFAULT_FONT_BOLD="/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf")
target_compile_options(cddr_render PRIVATE -Wall -Wextra)
# Position-independent so that the module below can take it in.
set_target_properties(cddr_render PROPERTIES POSITION_INDEPENDENT_CODE ON)

# cddr_render_module: the same code as a dlopen-able module, so build/cddr
# loads OSMesa and libav* only when it renders (scenarios/runner/
# render_module.cpp finds it next to the program or in ../lib/cddr/). Its
# version script exports the entry point alone; everything else, including
# its static copy of cddr_scenario, stays private to it.
add_library(cddr_render_module MODULE src/module.cpp)
target_link_libraries(cddr_render_module PRIVATE cddr_render)
target_compile_options(cddr_render_module PRIVATE -Wall -Wextra)
target_link_options(cddr_render_module PRIVATE
  -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/src/module.map)
set_target_properties(cddr_render_module PROPERTIES
  PREFIX "" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/module.map
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
install(TARGETS cddr_render_module LIBRARY DESTINATION lib/cddr)
