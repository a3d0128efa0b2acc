// The stages of one paper run (3-cable circle, 1 s, feedforward; Simbody
// plant, exact allocator, controller at 1 kHz), each timed on its own so a
// slowdown can be traced to its stage:
//
//   BM_Stage_Simulate      runScenario (plant + controller + summary);
//                          counters: realtime (simulated s / wall s),
//                          allocate_ms and allocate_share (the part spent
//                          inside TensionAllocator::allocate, measured by a
//                          timing wrapper around the scenario's allocator),
//                          allocator_calls.
//   BM_Stage_Allocate      only the allocator calls of that run, replayed
//                          on the same (S, W) in a loop: the allocator alone.
//   BM_Stage_WriteOutputs  cddr::runner::writeOutputs of the run's result.
//   BM_Stage_Render        cddr::render::renderRun of the written run: video
//                          only (arg 0), or video + plots + report (arg 1).
//
// The scenario is scenarios/paper/three_cable_feedforward.yaml, found via
// CDDR_SOURCE_DIR (else the source dir compiled in).
#include <cddr/render/render.hpp>

#include <cddr/allocator.hpp>
#include <cddr/controller.hpp>
#include <cddr/simbody_plant.hpp>

#include "run.hpp"
#include "scenario.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

std::string stagesSourceDir() {
  const char* dir = std::getenv("CDDR_SOURCE_DIR");
#ifdef CDDR_SOURCE_DIR_DEFAULT
  return dir ? dir : CDDR_SOURCE_DIR_DEFAULT;
#else
  return dir ? dir : ".";
#endif
}

cddr::scenario::Model paperScenario() {
  return cddr::scenario::load(stagesSourceDir() + "/scenarios/paper/three_cable_feedforward.yaml",
                                      {"simulation.model=simbody", "allocator.method=exact",
                                       "controller.rate_hz=1000"});
}

// Forwards to another allocator, timing every call and recording its input.
class TimingAllocator final : public cddr::TensionAllocator {
 public:
  explicit TimingAllocator(const cddr::TensionAllocator& inner) : m_inner(inner) {}
  cddr::AllocationResult allocate(const Eigen::Matrix<double, 2, Eigen::Dynamic>& S,
                                  const Eigen::Vector2d& W) const override {
    const auto t0 = Clock::now();
    auto r = m_inner.allocate(S, W);
    m_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    ++m_calls;
    if (m_record) m_inputs.push_back({S, W, {}, {}});
    return r;
  }
  cddr::AllocationResult allocate(const Eigen::Matrix<double, 2, Eigen::Dynamic>& S, const Eigen::Vector2d& W,
                                  const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) const override {
    const auto t0 = Clock::now();
    auto r = m_inner.allocate(S, W, lower, upper);
    m_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    ++m_calls;
    if (m_record) m_inputs.push_back({S, W, lower, upper});
    return r;
  }
  // 3-row (platform) problems are not timed here; forwarded as they are.
  cddr::AllocationResult allocate(const StructureMatrix3& S, const Eigen::Vector3d& W) const override {
    return m_inner.allocate(S, W);
  }
  cddr::AllocationResult allocate(const StructureMatrix3& S, const Eigen::Vector3d& W, const Eigen::VectorXd& lower,
                                  const Eigen::VectorXd& upper) const override {
    return m_inner.allocate(S, W, lower, upper);
  }
  const cddr::TensionLimits& limits() const override { return m_inner.limits(); }
  std::string name() const override { return m_inner.name(); }

  struct Input {
    Eigen::Matrix<double, 2, Eigen::Dynamic> S;
    Eigen::Vector2d W;
    Eigen::VectorXd lower, upper;  // empty: the two-argument form
  };
  void reset(bool record) {
    m_seconds = 0;
    m_calls = 0;
    m_record = record;
    m_inputs.clear();
  }
  double seconds() const { return m_seconds; }
  long calls() const { return m_calls; }
  const std::vector<Input>& inputs() const { return m_inputs; }

 private:
  const cddr::TensionAllocator& m_inner;
  mutable double m_seconds = 0;
  mutable long m_calls = 0;
  bool m_record = false;
  mutable std::vector<Input> m_inputs;
};

// The scenario's plant and controller, with the allocator behind a timer.
struct TimedRun {
  cddr::scenario::Model model = paperScenario();
  std::shared_ptr<const cddr::CartesianController> base = model.controller;
  std::shared_ptr<TimingAllocator> timer = std::make_shared<TimingAllocator>(base->allocator());
  std::shared_ptr<const cddr::CartesianController> controller = std::make_shared<const cddr::CartesianController>(
      std::shared_ptr<const cddr::Robot>(base, &base->robot()),
      std::shared_ptr<const cddr::Trajectory>(base, &base->trajectory()), timer, base->params());
  std::unique_ptr<cddr::Plant> plant =
      cddr::makePlant(controller, model.scenario.plant, model.scenario.simulation.accuracy);

  cddr::SimulationResult simulate() const {
    cddr::SimulationOptions opt;
    opt.duration_s = model.scenario.simulation.duration_s;
    opt.sample_hz = model.scenario.simulation.sample_hz;
    opt.accuracy = model.scenario.simulation.accuracy;
    return plant->simulate(opt);
  }
};

void BM_Stage_Simulate(benchmark::State& state) {
  TimedRun run;
  double allocSeconds = 0, wall = 0;
  long calls = 0;
  for (auto _ : state) {
    run.timer->reset(false);
    const auto t0 = Clock::now();
    const auto result = run.simulate();
    wall += std::chrono::duration<double>(Clock::now() - t0).count();
    if (!result.completed) state.SkipWithError(result.failure.c_str());
    allocSeconds += run.timer->seconds();
    calls = run.timer->calls();
    benchmark::DoNotOptimize(result.samples.data());
  }
  const double n = static_cast<double>(state.iterations());
  state.SetLabel("simbody, exact, 1000 Hz");
  state.counters["realtime"] =
      benchmark::Counter(run.model.scenario.simulation.duration_s * n, benchmark::Counter::kIsRate);
  state.counters["allocate_ms"] = 1e3 * allocSeconds / n;
  state.counters["allocate_share"] = wall > 0 ? allocSeconds / wall : 0.0;
  state.counters["allocator_calls"] = static_cast<double>(calls);
}
BENCHMARK(BM_Stage_Simulate)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Stage_Allocate(benchmark::State& state) {
  TimedRun run;
  run.timer->reset(true);
  run.simulate();
  const std::vector<TimingAllocator::Input> inputs = run.timer->inputs();
  const cddr::TensionAllocator& alloc = run.base->allocator();
  for (auto _ : state) {
    for (const auto& in : inputs) {
      const auto r = in.lower.size() ? alloc.allocate(in.S, in.W, in.lower, in.upper) : alloc.allocate(in.S, in.W);
      benchmark::DoNotOptimize(r.tensions_N.data());
    }
  }
  state.SetLabel("allocator calls of one run, exact");
  state.counters["calls_per_run"] = static_cast<double>(inputs.size());
  state.counters["s_per_call"] = benchmark::Counter(
      static_cast<double>(inputs.size()) * state.iterations(),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);  // s per call
}
BENCHMARK(BM_Stage_Allocate)->Unit(benchmark::kMillisecond)->UseRealTime();

const cddr::runner::RunOutput& paperRunOutput() {
  static const cddr::runner::RunOutput out = cddr::runner::runScenario(paperScenario());
  return out;
}

void BM_Stage_WriteOutputs(benchmark::State& state) {
  const auto& out = paperRunOutput();
  const std::string dir = (fs::temp_directory_path() / "cddr_bench_stages_write").string();
  size_t files = 0;
  for (auto _ : state) files = cddr::runner::writeOutputs(dir, out).size();
  state.counters["files"] = static_cast<double>(files);
  state.counters["rows"] = static_cast<double>(out.result.samples.size());
}
BENCHMARK(BM_Stage_WriteOutputs)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Stage_Render(benchmark::State& state) {
  const std::string dir = (fs::temp_directory_path() / "cddr_bench_stages_render").string();
  cddr::runner::writeOutputs(dir, paperRunOutput());
  cddr::render::RenderOptions o;
  o.video = true;
  o.plots = o.report = state.range(0) != 0;
  cddr::render::RenderResult r;
  double video = 0, plots = 0, report = 0;
  for (auto _ : state) {
    r = cddr::render::renderRun(dir, o);
    video += r.video_seconds_wall;
    plots += r.plots_seconds_wall;
    report += r.report_seconds_wall;
  }
  const double n = static_cast<double>(state.iterations());
  state.SetLabel(state.range(0) ? "video + plots + report" : "video only");
  state.counters["frames"] = r.frames_written;
  state.counters["video_ms"] = 1e3 * video / n;
  state.counters["plots_ms"] = 1e3 * plots / n;
  state.counters["report_ms"] = 1e3 * report / n;
}
BENCHMARK(BM_Stage_Render)->Arg(0)->Arg(1)->ArgName("plots_report")->Unit(benchmark::kMillisecond)
    ->UseRealTime()->Iterations(2);

}  // namespace
