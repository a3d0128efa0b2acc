// One control step of a 1 kHz controller: encoder angles -> forward
// kinematics -> eq. (14) -> tension allocation -> motor torques. A real
// controller must leave most of each millisecond free.
#include "run.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdlib>
#include <string>

namespace {

std::string sourceDir() {
  const char* dir = std::getenv("CDDR_SOURCE_DIR");
  return dir ? dir : CDDR_SOURCE_DIR_DEFAULT;
}

// args: cables (3 or 4), allocator (0 exact, 1 ipopt seeded, 2 ipopt cold).
void BM_ControlStep(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int method = static_cast<int>(state.range(1));
  const std::string file = sourceDir() + "/scenarios/paper/" + (n == 3 ? "three" : "four") +
                           "_cable_feedforward.yaml";
  const auto s = cddr::scenario::load(
      file, {std::string("allocator.method=") + (method == 0 ? "exact" : "ipopt"),
             std::string("allocator.ipopt_seed_from_exact=") + (method == 1 ? "true" : "false")});
  const auto controller = s.controller;
  const cddr::Robot& robot = controller->robot();
  // Encoder readings along the reference circle, slightly off it (1 mm) so
  // the feedback terms are active; 1000 poses, one per millisecond.
  std::vector<cddr::VecN> beta, betad;
  for (int k = 0; k < 1000; ++k) {
    const double t = k * 1e-3;
    const auto ref = controller->trajectory().at(t);
    const cddr::Vec2 X = ref.X + cddr::Vec2(1e-3, -1e-3);
    beta.push_back(robot.pulleyAngles(robot.pose(X)));
    betad.push_back(robot.dBetadq(robot.pose(X)) * ref.Xd);
  }
  size_t k = 0;
  for (auto _ : state) {
    const auto out = controller->compute(k * 1e-3, beta[k], betad[k]);
    benchmark::DoNotOptimize(out.tau_Nm.data());
    k = (k + 1) % beta.size();
  }
  state.SetLabel(std::to_string(n) + " cables, " +
                 (method == 0 ? "exact" : method == 1 ? "ipopt seeded" : "ipopt cold"));
}
BENCHMARK(BM_ControlStep)
    ->ArgNames({"cables", "allocator"})
    ->Args({3, 0})->Args({4, 0})->Args({3, 1})->Args({4, 1})->Args({3, 2})->Args({4, 2})
    ->Unit(benchmark::kMicrosecond);

}  // namespace
