// cddr_render's public entry points: turn a run's output directory
// (timeseries.csv, summary.json, scene.json, written by `cddr run`) into a
// video, plots and an HTML report. Rendering never touches the simulation.
//
//   cddr::render::RenderOptions o;           // video + plots + report
//   o.progress = [](const std::string& stage, double f) { ... };
//   auto r = cddr::render::renderRun("out/three_cable", o);
//
// Frame rate and size come from scene.json's video (the scenario's
// output.video: fps, width, height); enabled = false skips the video like
// video = false.
#pragma once

#include "cddr/render/backend.hpp"
#include "cddr/render/report.hpp"

#include <functional>
#include <string>
#include <vector>

namespace cddr::render {

struct RenderOptions {
  bool video = true;          ///< DIR/video.mp4
  bool keep_frames = false;   ///< also DIR/frames/frame_00000.png ...
  bool plots = true;          ///< DIR/plots/*.png
  bool report = true;         ///< DIR/report.html
  using Backend = BackendKind;
  Backend backend = Backend::OSMesa;
  std::string x264_preset = "ultrafast";  ///< see VideoSettings::preset
  /// stage is "frames", "plots" or "report"; fraction in [0, 1].
  std::function<void(const std::string& stage, double fraction)> progress;
};

struct RenderResult {
  int frames_written = 0;            ///< frames rendered (video and/or PNGs)
  std::vector<std::string> files;    ///< every file written
  double video_seconds_wall = 0;     ///< wall time of frames + encoding, s
  double plots_seconds_wall = 0;     ///< wall time of gnuplot, s
  double report_seconds_wall = 0;
  std::string video_path;            ///< "" when no video
  std::string report_path;           ///< "" when no report
};

/// Render a run directory. Throws std::runtime_error with a message naming
/// the file (and column/value) on bad input, or the failing library call.
RenderResult renderRun(const std::string& run_dir, const RenderOptions& options = {});

/// Number of video frames for a run from t0 to t1 at `fps`: frames at
/// t0 + k / fps for k = 0 .. floor((t1 - t0) fps + 1e-9), both ends included.
int frameCount(double t0_s, double t1_s, double fps);

}  // namespace cddr::render
