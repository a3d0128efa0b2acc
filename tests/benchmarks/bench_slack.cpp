// The two methods for rigid cables side by side in one run (README, "The
// slack model"): the event-driven plant (Simbody's error-controlled
// integrator, `simulation.integrator: auto`, accuracy 1e-6) and the time
// stepper (`time_stepping`) at h = 1, 0.5 and 0.1 ms, on the paper's 3- and
// 4-cable cases (exact allocator, 1 kHz and continuous control) and on a
// slack-heavy vertical case (4 cables, 2.9 kg, a 56 mm bang-bang circle in
// 1.14 s with the static allocation: its cables slacken and tighten again
// about 20 times a second).
//
// Counters: realtime = simulated s / wall s; for the time stepper its error
// against the event-driven run of the same case (made once, outside the
// timing): err_X_mm, the largest distance between the two end-effector
// positions over the 1 kHz output samples; err_T_N, the median over the
// samples at which both runs have every cable taut of the largest tension
// difference (an impact is an instant's impulse in the event-driven plant,
// which no sample shows, and one step's tension P / h in the time stepper,
// so samples near a re-tightening cannot agree; the median leaves them
// out); slack_events of each.
#include "run.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

namespace {

std::string sourceDir() {
  const char* dir = std::getenv("CDDR_SOURCE_DIR");
  return dir ? dir : CDDR_SOURCE_DIR_DEFAULT;
}

// case: 0 the paper's 3 cables, 1 its 4 cables, 2 the slack-heavy vertical one.
std::vector<std::string> caseOverrides(long which, long rate_hz) {
  std::vector<std::string> o{"allocator.method=exact", "controller.rate_hz=" + std::to_string(rate_hz)};
  if (which == 2)
    for (const char* s : {"robot.cables=4", "robot.gravity=[0, -9.81]", "robot.mass=2.884717893823121",
                          "robot.pulley.radius=0.04390223072991943", "robot.pulley.inertia=0.0009233570141983252",
                          "robot.pulley.damping=0.03025254676882137", "controller.kp=7163.152343417818",
                          "controller.kd=40.20751777565594", "controller.allocation=static",
                          "trajectory.radius=0.055765722601724424", "trajectory.period=1.1364886897659945",
                          "allocator.min_tension=1.0", "simulation.duration=2.0"})
      o.push_back(s);
  return o;
}

std::string caseFile(long which) {
  return sourceDir() + "/scenarios/paper/" + (which == 1 ? "four" : "three") + "_cable_feedforward.yaml";
}

const char* caseName(long which) {
  return which == 0 ? "paper 3 cables" : which == 1 ? "paper 4 cables" : "slack-heavy vertical";
}

// The median over the rows at which both runs have every cable taut of the
// largest tension difference, N (NaN: no such row).
double medianTautTensionError(const std::vector<cddr::PlantSample>& a, const std::vector<cddr::PlantSample>& b) {
  std::vector<double> d;
  for (size_t k = 0; k < a.size() && k < b.size(); ++k) {
    const bool taut = std::none_of(a[k].slack.begin(), a[k].slack.end(), [](int f) { return f != 0; }) &&
                      std::none_of(b[k].slack.begin(), b[k].slack.end(), [](int f) { return f != 0; });
    if (taut) d.push_back((a[k].tension_N - b[k].tension_N).cwiseAbs().maxCoeff());
  }
  if (d.empty()) return std::nan("");
  std::nth_element(d.begin(), d.begin() + static_cast<long>(d.size() / 2), d.end());
  return d[d.size() / 2];
}

// The event-driven reference of a case, made once.
const cddr::runner::RunOutput& reference(long which, long rate_hz) {
  static std::map<std::pair<long, long>, cddr::runner::RunOutput> made;
  auto it = made.find({which, rate_hz});
  if (it == made.end()) {
    std::vector<std::string> o = caseOverrides(which, rate_hz);
    o.push_back("output.sample_hz=1000");
    it = made.emplace(std::make_pair(which, rate_hz), cddr::runner::runScenario(cddr::scenario::load(caseFile(which), o)))
             .first;
  }
  return it->second;
}

// args: case (0, 1, 2), controller rate in Hz (0 = continuous), time step in
// us (0: the event-driven plant).
void BM_RigidCableMethod(benchmark::State& state) {
  const long which = state.range(0), rate = state.range(1), step_us = state.range(2);
  std::vector<std::string> o = caseOverrides(which, rate);
  o.push_back("output.sample_hz=1000");
  if (step_us > 0) {
    o.push_back("simulation.integrator=time_stepping");
    o.push_back("simulation.time_step=" + std::to_string(step_us * 1e-6));
  }
  const auto s = cddr::scenario::load(caseFile(which), o);
  cddr::runner::RunOutput out;
  for (auto _ : state) {
    out = cddr::runner::runScenario(s);
    if (!out.summary.completed) state.SkipWithError(out.summary.failure.c_str());
    benchmark::DoNotOptimize(out.summary.peak_error_m);
  }
  state.SetLabel(std::string(caseName(which)) + ", " + (rate ? std::to_string(rate) + " Hz" : "continuous") + ", " +
                 (step_us > 0 ? "time stepping h = " + std::to_string(step_us) + " us" : "event-driven"));
  state.counters["realtime"] =
      benchmark::Counter(s.scenario.simulation.duration_s * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["slack_events"] = static_cast<double>(out.summary.slack_events);
  state.counters["steps"] = static_cast<double>(out.summary.integrator_steps);
  if (step_us == 0 || !out.summary.completed) return;
  const cddr::runner::RunOutput& ref = reference(which, rate);
  const auto& a = out.result.samples;
  const auto& b = ref.result.samples;
  double errX = 0;
  for (size_t k = 0; k < a.size() && k < b.size(); ++k) errX = std::max(errX, (a[k].X - b[k].X).norm());
  const double errT = medianTautTensionError(a, b);
  state.counters["err_X_mm"] = 1e3 * errX;
  state.counters["err_T_N"] = errT;
  state.counters["ref_slack_events"] = static_cast<double>(ref.summary.slack_events);
}
BENCHMARK(BM_RigidCableMethod)
    ->ArgNames({"case", "rate_hz", "h_us"})
    ->ArgsProduct({{0, 1}, {0, 1000}, {0, 1000, 500, 100}})
    ->ArgsProduct({{2}, {0, 1000}, {0, 1000, 500, 100}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
