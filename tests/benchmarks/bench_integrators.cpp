// Simbody's integrators on the paper's cases: cost and
// accuracy of each at simulation.accuracy 1e-5 .. 1e-9, under 1 kHz sampled
// control and continuous control, exact allocator (the allocator's cost is
// not what is compared; an Ipopt run pays per controller evaluation, counter
// control_evals).
//
//   BM_Integrator/<case>/<control>/<integrator>/<accuracy>
//     error_m       the largest |X - X_ref| over the 1 kHz output rows, m,
//                   against a tight reference run of the same case and
//                   control (RungeKuttaMerson at accuracy 1e-12);
//     event_dt_s    the largest |t - t_ref| over the cable events (slack,
//                   taut), s; -1 when the run's event list differs from the
//                   reference's in length, cable or kind;
//     steps, evals  integrator steps and evaluations of the equations of
//                   motion per simulated second; control_evals likewise.
//   BM_IntegratorReference/<case>/<control>
//     ref_spread_m  the reference itself against RungeKuttaFeldberg at 1e-12:
//                   how far error_m can be trusted.
//
// Read wall times as ratios within one run (the machine is shared).
// Run: ./build/cddr_bench --benchmark_filter=BM_Integrator --benchmark_repetitions=3
//        --benchmark_report_aggregates_only=true
#include "run.hpp"

#include <cddr/simbody_plant.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

using cddr::SimbodyIntegrator;
using cddr::SimulationResult;

std::string sourceDir() {
  const char* dir = std::getenv("CDDR_SOURCE_DIR");
  return dir ? dir : CDDR_SOURCE_DIR_DEFAULT;
}

struct Case {
  std::string name;  // three | four
  long rate_hz;      // 0: continuous
};

cddr::scenario::Model scenarioOf(const Case& c) {
  return cddr::scenario::load(sourceDir() + "/scenarios/paper/" + c.name + "_cable_feedforward.yaml",
                                      {"simulation.model=simbody", "allocator.method=exact",
                                       "controller.rate_hz=" + std::to_string(c.rate_hz)});
}

SimulationResult simulate(const Case& c, SimbodyIntegrator integrator, double accuracy) {
  const auto s = scenarioOf(c);
  cddr::SimbodyPlantOptions options;
  options.integrator = integrator;
  const cddr::SimbodyPlant plant(s.controller, options);
  cddr::SimulationOptions opt;
  opt.duration_s = s.scenario.simulation.duration_s;
  opt.sample_hz = s.scenario.simulation.sample_hz;
  opt.accuracy = accuracy;
  return plant.simulate(opt);
}

const SimulationResult& reference(const Case& c) {
  static std::map<std::pair<std::string, long>, SimulationResult> cache;
  auto key = std::make_pair(c.name, c.rate_hz);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, simulate(c, SimbodyIntegrator::RungeKuttaMerson, 1e-12)).first;
  return it->second;
}

double maxPositionError(const SimulationResult& r, const SimulationResult& ref) {
  if (r.samples.size() != ref.samples.size()) return std::numeric_limits<double>::infinity();
  double e = 0;
  for (std::size_t k = 0; k < r.samples.size(); ++k) e = std::max(e, (r.samples[k].X - ref.samples[k].X).norm());
  return e;
}

double maxEventShift(const SimulationResult& r, const SimulationResult& ref) {
  if (r.events.size() != ref.events.size()) return -1;
  double dt = 0;
  for (std::size_t k = 0; k < r.events.size(); ++k) {
    if (r.events[k].cable != ref.events[k].cable || r.events[k].kind != ref.events[k].kind) return -1;
    dt = std::max(dt, std::abs(r.events[k].t_s - ref.events[k].t_s));
  }
  return dt;
}

void integratorRun(benchmark::State& state, Case c, SimbodyIntegrator integrator, double accuracy) {
  const SimulationResult& ref = reference(c);
  SimulationResult last;
  for (auto _ : state) {
    last = simulate(c, integrator, accuracy);
    if (!last.completed) {
      state.SkipWithError(last.failure.c_str());
      break;
    }
  }
  const double duration = last.samples.empty() ? 1.0 : last.samples.back().t_s;
  state.counters["error_m"] = maxPositionError(last, ref);
  state.counters["event_dt_s"] = maxEventShift(last, ref);
  state.counters["steps"] = static_cast<double>(last.integrator_steps) / duration;
  state.counters["evals"] = static_cast<double>(last.integrator_evaluations) / duration;
  state.counters["control_evals"] = static_cast<double>(last.control_evaluations) / duration;
  state.counters["realtime"] = benchmark::Counter(duration * state.iterations(), benchmark::Counter::kIsRate);
}

void referenceSpread(benchmark::State& state, Case c) {
  const SimulationResult& ref = reference(c);
  SimulationResult other;
  for (auto _ : state) other = simulate(c, SimbodyIntegrator::RungeKuttaFeldberg, 1e-12);
  state.counters["ref_spread_m"] = maxPositionError(other, ref);
  state.counters["event_dt_s"] = maxEventShift(other, ref);
}

const std::vector<std::pair<SimbodyIntegrator, const char*>>& integrators() {
  static const std::vector<std::pair<SimbodyIntegrator, const char*>> v{
      {SimbodyIntegrator::RungeKuttaMerson, "RungeKuttaMerson"},
      {SimbodyIntegrator::RungeKutta3, "RungeKutta3"},
      {SimbodyIntegrator::RungeKuttaFeldberg, "RungeKuttaFeldberg"},
      {SimbodyIntegrator::RungeKutta2, "RungeKutta2"},
      {SimbodyIntegrator::Verlet, "Verlet"},
      {SimbodyIntegrator::SemiExplicitEuler2, "SemiExplicitEuler2"},
      {SimbodyIntegrator::CPodes, "CPodes"}};
  return v;
}

const bool registered = [] {
  for (const Case& c : {Case{"three", 1000}, Case{"three", 0}, Case{"four", 1000}, Case{"four", 0}}) {
    const std::string control = c.rate_hz ? std::to_string(c.rate_hz) + "Hz" : "continuous";
    benchmark::RegisterBenchmark(("BM_IntegratorReference/" + c.name + "/" + control).c_str(), referenceSpread, c)
        ->Unit(benchmark::kMillisecond)
        ->Iterations(1)
        ->UseRealTime();
    for (const auto& [integrator, name] : integrators())
      for (const double accuracy : {1e-5, 1e-6, 1e-7, 1e-8, 1e-9}) {
        // The second-order methods take 5-20 s a run beyond 1e-7 (measured
        // at 1 kHz: RK2 208 k evaluations per simulated second at 1e-8).
        const bool secondOrder =
            integrator == SimbodyIntegrator::RungeKutta2 || integrator == SimbodyIntegrator::SemiExplicitEuler2;
        if (secondOrder && accuracy < 1e-7) continue;
        std::ostringstream label;
        label << "BM_Integrator/" << c.name << "/" << control << "/" << name << "/" << accuracy;
        benchmark::RegisterBenchmark(label.str().c_str(), integratorRun, c, integrator, accuracy)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
      }
  }
  return true;
}();

}  // namespace
