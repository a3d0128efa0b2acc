// Rendering benchmarks (render/): frames per second of Scene -> OSMesa draw
// -> read-back at 1280x720, the same with the FreeType overlay, and the wall
// time of the whole video of the 1 s paper case (3 cables, feedforward,
// Fig. 9) at 60 fps 1280x720 — 61 frames drawn and H.264-encoded. Goal: the
// whole video under 1 s on a 2-core machine.
//
// The run directory is simulated once (reduced plant, exact allocator: fast)
// from scenarios/paper/three_cable_feedforward.yaml, found via
// CDDR_SOURCE_DIR or the current directory.
#include <cddr/render/backend.hpp>
#include <cddr/render/overlay.hpp>
#include <cddr/render/render.hpp>
#include <cddr/render/scene.hpp>
#include <cddr/render/timeseries.hpp>

#include "run.hpp"
#include "scenario.hpp"
#include "scene_file.hpp"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

namespace {

namespace fs = std::filesystem;

const std::string& paperRunDir() {
  static const std::string dir = [] {
    const char* src = std::getenv("CDDR_SOURCE_DIR");
    const std::string root = src ? src : ".";
    const auto s = cddr::scenario::load(root + "/scenarios/paper/three_cable_feedforward.yaml",
                                                {"simulation.model=reduced", "allocator.method=exact"});
    const auto out = (fs::temp_directory_path() / "cddr_bench_render_paper").string();
    cddr::runner::writeOutputs(out, cddr::runner::runScenario(s));
    return out;
  }();
  return dir;
}

struct PaperFrames {
  cddr::runfiles::SceneFile scenario;
  cddr::render::TimeSeries series;
  cddr::render::SceneContext context;
  PaperFrames()
      : scenario(cddr::runfiles::loadScene(paperRunDir() + "/" + cddr::runfiles::kScene)),
        series(cddr::render::TimeSeries::load(paperRunDir() + "/timeseries.csv")),
        context(cddr::render::makeSceneContext(scenario, series)) {}
};

void BM_RenderFrame_1280x720(benchmark::State& state) {
  PaperFrames p;
  auto backend = cddr::render::makeOSMesaBackend(1280, 720);
  cddr::render::Frame frame;
  backend->draw(cddr::render::buildScene(p.context, p.series, 0), frame);   // JIT warm-up
  int k = 0;
  const bool overlay = state.range(0) != 0;
  cddr::render::TextRenderer text;
  for (auto _ : state) {
    const double t = (k++ % 61) / 60.0;
    const auto scene = cddr::render::buildScene(p.context, p.series, t);
    backend->draw(scene, frame);   // includes glReadPixels + row flip
    if (overlay) cddr::render::drawOverlay(frame, scene, text);
    benchmark::DoNotOptimize(frame.rgba.data());
  }
  state.counters["frames_per_s"] = benchmark::Counter(double(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RenderFrame_1280x720)->Arg(0)->Arg(1)->ArgName("overlay")->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_WholeVideo_PaperCase_60fps_1280x720(benchmark::State& state) {
  const std::string dir = paperRunDir();
  cddr::render::RenderOptions o;
  o.plots = o.report = false;
  int frames = 0;
  for (auto _ : state) frames = cddr::render::renderRun(dir, o).frames_written;
  state.counters["frames"] = frames;
}
BENCHMARK(BM_WholeVideo_PaperCase_60fps_1280x720)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5)->Repetitions(3)->ReportAggregatesOnly(true);

}  // namespace
