// Whole runs of the paper's 3-cable circle (1 s, with feedforward): the
// simulated seconds per wall second that a user sees, for each plant,
// allocator and controller rate. Counter "realtime" = simulated s / wall s.
#include "run.hpp"

#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>

namespace {

std::string sourceDir() {
  const char* dir = std::getenv("CDDR_SOURCE_DIR");
  return dir ? dir : CDDR_SOURCE_DIR_DEFAULT;
}

// args: plant (0 reduced, 1 simbody), allocator (0 exact, 1 ipopt),
// controller rate in Hz (0 = continuous), cables (3 or 4).
void BM_PaperRun(benchmark::State& state) {
  const char* plant = state.range(0) ? "simbody" : "reduced";
  const char* method = state.range(1) ? "ipopt" : "exact";
  const long rate = state.range(2);
  const std::string file = sourceDir() + "/scenarios/paper/" +
                           (state.range(3) == 3 ? "three" : "four") + "_cable_feedforward.yaml";
  const auto s = cddr::scenario::loadScenario(
      file, {std::string("simulation.model=") + plant, std::string("allocator.method=") + method,
             "controller.rate_hz=" + std::to_string(rate)});
  long evaluations = 0;
  for (auto _ : state) {
    const auto out = cddr::runner::runScenario(s);
    if (!out.summary.completed) state.SkipWithError(out.summary.failure.c_str());
    evaluations = out.summary.control_evaluations;
    benchmark::DoNotOptimize(out.summary.peak_error_m);
  }
  state.SetLabel(std::string(plant) + ", " + method + ", " +
                 (rate ? std::to_string(rate) + " Hz" : "continuous"));
  state.counters["realtime"] = benchmark::Counter(
      s.simulation.duration * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["control_evals"] = static_cast<double>(evaluations);
}
BENCHMARK(BM_PaperRun)
    ->ArgNames({"simbody", "ipopt", "rate_hz", "cables"})
    ->Args({0, 0, 0, 3})
    ->Args({0, 0, 1000, 3})
    ->Args({1, 0, 0, 3})
    ->Args({1, 0, 1000, 3})
    ->Args({1, 1, 0, 3})
    ->Args({1, 1, 1000, 3})
    ->Args({1, 0, 1000, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
