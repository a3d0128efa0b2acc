// renderRun: a run directory -> frames (Scene -> Backend -> overlay) ->
// H.264 video and/or PNG frames, gnuplot plots, and the HTML report.
#include "cddr/render/render.hpp"

#include "cddr/render/overlay.hpp"
#include "cddr/render/plots.hpp"
#include "cddr/render/png_io.hpp"
#include "cddr/render/scene.hpp"
#include "cddr/render/timeseries.hpp"
#include "cddr/render/video.hpp"

#include "run_files.hpp"
#include "scene_file.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <stdexcept>

namespace fs = std::filesystem;

namespace cddr::render {

int frameCount(double t0_s, double t1_s, double fps) {
  if (!(t1_s >= t0_s) || !(fps > 0)) return 0;
  return int(std::floor((t1_s - t0_s) * fps + 1e-9)) + 1;
}

namespace {
double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

RenderResult renderRun(const std::string& run_dir, const RenderOptions& options) {
  const fs::path dir(run_dir);
  if (!fs::is_directory(dir)) throw std::runtime_error("run directory '" + run_dir + "' does not exist");
  const fs::path scene = dir / runfiles::kScene, csv = dir / runfiles::kTimeSeries;
  for (const auto& p : {scene, csv})
    if (!fs::exists(p)) throw std::runtime_error("missing '" + p.string() + "' (written by `cddr run`)");
  const runfiles::SceneFile sc = runfiles::loadScene(scene.string());
  const TimeSeries ts = TimeSeries::load(csv.string());
  auto progress = [&](const char* stage, double f) {
    if (options.progress) options.progress(stage, f);
  };

  RenderResult result;
  // Frames: sampled from the stored series at the video's frame rate, so
  // rendering never touches the simulation.
  const bool want_video = options.video && sc.video.enabled;
  if (want_video || options.keep_frames) {
    const auto t_start = std::chrono::steady_clock::now();
    const auto& v = sc.video;
    const SceneContext ctx = makeSceneContext(sc, ts);
    auto backend = makeBackend(options.backend, v.width, v.height);
    TextRenderer text;
    std::unique_ptr<VideoWriter> writer;
    if (want_video) {
      VideoSettings vs;
      vs.width_px = v.width;
      vs.height_px = v.height;
      vs.fps = v.fps;
      vs.preset = options.x264_preset;
      result.video_path = (dir / runfiles::kVideo).string();
      writer = std::make_unique<VideoWriter>(result.video_path, vs);
    }
    fs::path frames_dir = dir / runfiles::kFrames;
    if (options.keep_frames) fs::create_directories(frames_dir);

    const int n = frameCount(ts.startTime_s(), ts.endTime_s(), v.fps);
    Frame frame;
    for (int k = 0; k < n; ++k) {
      const double t = ts.startTime_s() + k / v.fps;
      const Scene scene = buildScene(ctx, ts, t);
      backend->draw(scene, frame);
      drawOverlay(frame, scene, text);
      if (writer) writer->write(frame);
      if (options.keep_frames) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%05d.png", k);
        writePng((frames_dir / name).string(), frame);
        result.files.push_back((frames_dir / name).string());
      }
      ++result.frames_written;
      progress("frames", double(k + 1) / n);
    }
    if (writer) {
      writer->finish();
      result.files.push_back(result.video_path);
    }
    result.video_seconds_wall = secondsSince(t_start);
  }

  if (options.plots) {
    const auto t_start = std::chrono::steady_clock::now();
    progress("plots", 0);
    // summary.json, when there is one, for the pre-flight shading (read
    // through the run-output contract; a plot-only render needs none).
    const fs::path summary_path = dir / runfiles::kSummary;
    std::optional<RunSummary> summary;
    if (fs::exists(summary_path)) summary = loadSummary(summary_path.string());
    for (auto& f : writeRunPlots((dir / runfiles::kPlots).string(), sc, ts, summary ? &*summary : nullptr))
      result.files.push_back(f);
    progress("plots", 1);
    result.plots_seconds_wall = secondsSince(t_start);
  }

  if (options.report) {
    const auto t_start = std::chrono::steady_clock::now();
    progress("report", 0);
    result.report_path = writeRunReport(run_dir);
    result.files.push_back(result.report_path);
    progress("report", 1);
    result.report_seconds_wall = secondsSince(t_start);
  }
  return result;
}

}  // namespace cddr::render
