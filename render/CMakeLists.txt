# cddr_render: frames (Scene -> OSMesa/NoOp backend), FreeType overlay,
# H.264 video (libavcodec/libavformat), gnuplot plots and HTML reports.
# It reads a run's output directory only (timeseries.csv, summary.json,
# scenario.yaml); it knows nothing of the simulation internals.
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
  src/report.cpp
  src/render.cpp
)
add_library(cddr::render ALIAS cddr_render)
target_include_directories(cddr_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(cddr_render PUBLIC cxx_std_17)
target_link_libraries(cddr_render
  PUBLIC cddr_scenario
  PRIVATE PkgConfig::CDDR_OSMESA PkgConfig::CDDR_FREETYPE PkgConfig::CDDR_PNG
          PkgConfig::CDDR_FFMPEG nlohmann_json::nlohmann_json)
target_compile_definitions(cddr_render PRIVATE
  CDDR_DEFAULT_FONT="/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"
  CDDR_DEFAULT_FONT_BOLD="/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf")
target_compile_options(cddr_render PRIVATE -Wall -Wextra)
