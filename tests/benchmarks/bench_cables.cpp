// Cost against the number of cables: the paper's 3-cable robot
// (scenarios/paper/three_cable_feedforward.yaml, exact allocator, 1 kHz
// sampled control) on a regular n-gon of anchors, n = 3 .. 24, for each plant,
// on a circle that keeps every cable taut (smooth profile, period 2 s,
// min_tension 2 N: the paper's bang-bang circle slackens more cables as n
// grows, and slack events would be measured instead of n).
//
//   BM_CablesSetUp: a run of one 1 ms sample, which is nearly all set-up
//     (building the robot, controller and plant; Simbody: the system, its
//     topology and the initial assembly).
//   BM_CablesRun: a 1 s run, set-up included; counter "per_sim_s_ms" is the
//     wall time per simulated second without the set-up, (T(1 s) - T_setup)
//     with T_setup from the same run's 1 ms case (counter "setup_ms").
//
// The goal is a Simbody cost that grows no faster than about n^2; read the
// ratio of each row to the n = 3 row of the same plant from one run (the
// machine is shared).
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

cddr::scenario::Model polygonScenario(bool simbody, long cables, double duration_s) {
  return cddr::scenario::load(
      sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml",
      {std::string("simulation.model=") + (simbody ? "simbody" : "reduced"), "allocator.method=exact",
       "controller.rate_hz=1000", "robot.cables=" + std::to_string(cables), "allocator.min_tension=2",
       "trajectory.profile=smooth", "trajectory.period=2",
       "simulation.duration=" + std::to_string(duration_s)});
}

/// Wall time of one run of `s`, s.
double timedRun(const cddr::scenario::Model& s, benchmark::State* state) {
  const auto start = std::chrono::steady_clock::now();
  const auto out = cddr::runner::runScenario(s);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!out.summary.completed && state) state->SkipWithError(out.summary.failure.c_str());
  benchmark::DoNotOptimize(out.summary.peak_error_m);
  return wall;
}

// args: plant (0 reduced, 1 simbody), cables.
void BM_CablesSetUp(benchmark::State& state) {
  const auto s = polygonScenario(state.range(0) != 0, state.range(1), 0.001);
  for (auto _ : state) timedRun(s, &state);
  state.SetLabel(std::string(state.range(0) ? "simbody" : "reduced") + ", n = " + std::to_string(state.range(1)));
}

void BM_CablesRun(benchmark::State& state) {
  const auto s = polygonScenario(state.range(0) != 0, state.range(1), 1.0);
  const auto setup = polygonScenario(state.range(0) != 0, state.range(1), 0.001);
  double setup_s = 0;
  for (int k = 0; k < 3; ++k) setup_s += timedRun(setup, nullptr) / 3;  // outside the timed loop
  double wall_s = 0;
  for (auto _ : state) wall_s += timedRun(s, &state);
  state.SetLabel(std::string(state.range(0) ? "simbody" : "reduced") + ", n = " + std::to_string(state.range(1)));
  state.counters["setup_ms"] = 1e3 * setup_s;
  if (state.iterations() > 0)
    state.counters["per_sim_s_ms"] = 1e3 * (wall_s / static_cast<double>(state.iterations()) - setup_s) / 0.999;
}

void cableCounts(benchmark::internal::Benchmark* b) {
  b->ArgNames({"simbody", "cables"});
  for (long plant : {0, 1})
    for (long n : {3, 4, 6, 8, 12, 24}) b->Args({plant, n});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK(BM_CablesSetUp)->Apply(cableCounts);
BENCHMARK(BM_CablesRun)->Apply(cableCounts);

}  // namespace
