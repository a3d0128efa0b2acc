// Whole runs of the paper's circle (1 s, with feedforward, 3 or 4 cables):
// the simulated seconds per wall second that a user sees, for each plant,
// allocator and controller rate. Counter "realtime" = simulated s / wall s.
//
// The shipped paper scenarios run the Simbody plant with the Ipopt allocator
// and continuous control (the controller at every integrator stage: counter
// control_evals; one full Ipopt solve per integrator step, the stages
// continuing its active set: allocator.anchor_per_step, counter solves).
// Goal: those runs at >= 2x real time. The machine is shared and
// its load varies, so read an Ipopt row against the exact-allocator row of
// the same case from the same run: they differ only in the allocator.
// BM_ShippedPaperCase runs the eight shipped files as they are, with only
// the allocator (and anchoring) changed.
#include "run.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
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
  const auto s = cddr::scenario::load(
      file, {std::string("simulation.model=") + plant, std::string("allocator.method=") + method,
             "controller.rate_hz=" + std::to_string(rate)});
  long evaluations = 0;
  double wall_s = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const auto out = cddr::runner::runScenario(s);
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!out.summary.completed) state.SkipWithError(out.summary.failure.c_str());
    evaluations = out.summary.control_evaluations;
    benchmark::DoNotOptimize(out.summary.peak_error_m);
  }
  state.SetLabel(std::string(plant) + ", " + method + ", " +
                 (rate ? std::to_string(rate) + " Hz" : "continuous"));
  state.counters["realtime"] = benchmark::Counter(
      s.scenario.simulation.duration_s * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["control_evals"] = static_cast<double>(evaluations);
  // Wall time of the whole run per controller evaluation: an Ipopt row minus
  // the exact row of the same case is what one Ipopt solve costs inside a
  // run (caches shared with the plant), as opposed to BM_IpoptAllocator*.
  if (evaluations > 0 && state.iterations() > 0)
    state.counters["us_per_eval"] = 1e6 * wall_s / (static_cast<double>(state.iterations()) * evaluations);
}
BENCHMARK(BM_PaperRun)
    ->ArgNames({"simbody", "ipopt", "rate_hz", "cables"})
    ->Args({0, 0, 0, 3})
    ->Args({0, 0, 1000, 3})
    ->Args({0, 1, 0, 3})
    ->Args({1, 0, 0, 3})
    ->Args({1, 0, 1000, 3})
    ->Args({1, 1, 0, 3})
    ->Args({1, 1, 1000, 3})
    ->Args({1, 0, 1000, 4})
    ->Args({1, 0, 0, 4})
    ->Args({1, 1, 0, 4})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// args: case (0-7: the shipped scenarios below), allocator (0 exact, 1 ipopt
// anchored per step, as shipped; 2 ipopt, a full solve at every evaluation).
void BM_ShippedPaperCase(benchmark::State& state) {
  static const char* const kCases[] = {
      "three_cable_feedforward",          "three_cable_no_feedforward",
      "four_cable_feedforward",           "four_cable_no_feedforward",
      "torque/three_cable_feedforward_torque", "torque/three_cable_no_feedforward_torque",
      "torque/four_cable_feedforward_torque",  "torque/four_cable_no_feedforward_torque"};
  const std::string name = kCases[state.range(0)];
  const long mode = state.range(1);
  const auto s = cddr::scenario::load(
      sourceDir() + "/scenarios/paper/" + name + ".yaml",
      {std::string("allocator.method=") + (mode ? "ipopt" : "exact"),
       std::string("allocator.anchor_per_step=") + (mode == 2 ? "false" : "true")});
  long evaluations = 0, continued = 0;
  for (auto _ : state) {
    const auto out = cddr::runner::runScenario(s);
    if (!out.summary.completed) state.SkipWithError(out.summary.failure.c_str());
    evaluations = out.summary.control_evaluations;
    continued = out.summary.continued_allocations;
    benchmark::DoNotOptimize(out.summary.peak_error_m);
  }
  state.SetLabel(name + (mode == 0 ? ", exact" : mode == 1 ? ", ipopt anchored" : ", ipopt every evaluation"));
  state.counters["realtime"] = benchmark::Counter(
      s.scenario.simulation.duration_s * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["control_evals"] = static_cast<double>(evaluations);
  state.counters["solves"] = static_cast<double>(evaluations - continued);
}
BENCHMARK(BM_ShippedPaperCase)
    ->ArgNames({"case", "allocator"})
    ->ArgsProduct({{0, 1, 2, 3, 4, 5, 6, 7}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
