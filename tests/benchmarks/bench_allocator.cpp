// Per-call cost of the tension allocators on the paper geometry.
//
//   BM_ExactAllocator/n      active-set solver (allocator_exact.cpp)
//   BM_IpoptAllocator/n      Ipopt, default IpoptSettings (cold start)
//   BM_IpoptAllocatorSeeded/n Ipopt with IpoptSettings::seed_from_exact = true
//
// n = 3: the paper's triangle (side 1 m, centroid at the origin);
// n = 4: the square of side 1 m centred at the origin.
//
// Rigid platform, 3 rows (S with force rows and moment row, W = (Fx, Fy, M)):
//   BM_ExactPlatform/n, BM_IpoptPlatform/n (cold), BM_IpoptPlatformSeeded/n
//     n = 4 and 8 cables from a 2 m x 1.5 m frame to a 0.2 m x 0.1 m
//     platform (cddr_test::evenPlatform), 360 poses round an ellipse with
//     the platform turning, W = S T_ref for tensions T_ref in [10, 40] N
//     (tests/allocator_platforms.hpp): every W reachable, the fast path.
//   BM_ExactPlatformUnreachable/n: the same poses with a moment of 300 N m
//     added, which no tensions in [1, 150] N make: the 3-row enumeration
//     (the exact fallback) on every call.
// Every call is a different problem: the pose X cycles around the circle of
// radius 0.2165 m (the paper's trajectory) and the wrench W, 10..40 N, turns
// with it, so no two consecutive calls share S or W. T_min = 1 N, T_max = 150 N
// (every problem feasible, so Ipopt never takes the infeasible path).
//
// No BENCHMARK_MAIN here: main() comes from another translation unit.
#include "cddr/allocator.hpp"

#include "../allocator_platforms.hpp"

#include <benchmark/benchmark.h>

#include <Eigen/Core>

#include <cmath>
#include <vector>

namespace {

using StructureMatrix = Eigen::Matrix<double, 2, Eigen::Dynamic>;

constexpr double kPi = 3.14159265358979323846;
constexpr int kPoses = 360;  // poses per revolution

std::vector<Eigen::Vector2d> anchorsFor(int n) {
  if (n == 3) {
    const double r3 = std::sqrt(3.0);
    return {Eigen::Vector2d(-0.5, -0.5 / r3), Eigen::Vector2d(0.5, -0.5 / r3),
            Eigen::Vector2d(0.0, 1.0 / r3)};
  }
  // Square of side 1 m centred at the origin, counter-clockwise.
  return {Eigen::Vector2d(-0.5, -0.5), Eigen::Vector2d(0.5, -0.5), Eigen::Vector2d(0.5, 0.5),
          Eigen::Vector2d(-0.5, 0.5)};
}

struct Problem {
  StructureMatrix S;
  Eigen::Vector2d W;
};

/// kPoses problems around the circle; S = [-u_1 ... -u_n], u_i = (X - A_i)/|X - A_i|.
std::vector<Problem> makeProblems(int n) {
  const auto anchors = anchorsFor(n);
  std::vector<Problem> problems;
  problems.reserve(kPoses);
  for (int k = 0; k < kPoses; ++k) {
    const double phi = 2 * kPi * k / kPoses;
    const Eigen::Vector2d radial(std::cos(phi), std::sin(phi));
    const Eigen::Vector2d tangent(-std::sin(phi), std::cos(phi));
    const Eigen::Vector2d X = 0.2165 * radial;
    Problem p;
    p.S.resize(2, n);
    for (int i = 0; i < n; ++i) p.S.col(i) = -(X - anchors[i]).normalized();
    // 10..40 N, mostly tangential with a varying radial part.
    const double magnitude = 25 + 15 * std::sin(3 * phi);
    p.W = magnitude * (0.8 * tangent - 0.6 * std::cos(5 * phi) * radial).normalized();
    problems.push_back(p);
  }
  return problems;
}

/// Allocates the problems (anything with members S and W, 2 or 3 rows) in
/// turn, one per benchmark iteration.
template <class Problems>
void runProblems(benchmark::State& state, const cddr::TensionAllocator& alloc, const Problems& problems) {
  size_t k = 0;
  long iterations = 0;
  long failures = 0;
  for (auto _ : state) {
    const auto& p = problems[k];
    k = (k + 1) % problems.size();
    const cddr::AllocationResult r = alloc.allocate(p.S, p.W);
    benchmark::DoNotOptimize(r.tensions_N.data());
    iterations += r.iterations;
    if (r.status != cddr::AllocationStatus::Optimal) ++failures;
  }
  const double calls = static_cast<double>(state.iterations());
  state.counters["solver_iter"] = calls > 0 ? iterations / calls : 0.0;
  state.counters["non_optimal"] = static_cast<double>(failures);
}

void runAllocator(benchmark::State& state, const cddr::TensionAllocator& alloc) {
  runProblems(state, alloc, makeProblems(static_cast<int>(state.range(0))));
}

const cddr::TensionLimits kLimits{1.0, 150.0};

void BM_ExactAllocator(benchmark::State& state) {
  const auto alloc = cddr::makeExactAllocator(kLimits);
  runAllocator(state, *alloc);
}

void BM_IpoptAllocator(benchmark::State& state) {
  cddr::IpoptSettings cold;
  cold.seed_from_exact = false;
  const auto alloc = cddr::makeIpoptAllocator(kLimits, cold);
  runAllocator(state, *alloc);
}

void BM_IpoptAllocatorSeeded(benchmark::State& state) {
  cddr::IpoptSettings settings;
  settings.seed_from_exact = true;
  const auto alloc = cddr::makeIpoptAllocator(kLimits, settings);
  runAllocator(state, *alloc);
}

/// The 3-row platform path; `extra_moment_Nm` is added to every W (0: all
/// reachable).
void runPlatform(benchmark::State& state, const cddr::TensionAllocator& alloc, double extra_moment_Nm) {
  auto problems = cddr_test::platformPath(cddr_test::evenPlatform(static_cast<int>(state.range(0))), kPoses);
  for (auto& p : problems) p.W[2] += extra_moment_Nm;
  runProblems(state, alloc, problems);
}

void BM_ExactPlatform(benchmark::State& state) {
  runPlatform(state, *cddr::makeExactAllocator(kLimits), 0.0);
}

void BM_ExactPlatformUnreachable(benchmark::State& state) {
  runPlatform(state, *cddr::makeExactAllocator(kLimits), 300.0);
}

void BM_IpoptPlatform(benchmark::State& state) {
  cddr::IpoptSettings cold;
  cold.seed_from_exact = false;
  runPlatform(state, *cddr::makeIpoptAllocator(kLimits, cold), 0.0);
}

void BM_IpoptPlatformSeeded(benchmark::State& state) {
  runPlatform(state, *cddr::makeIpoptAllocator(kLimits), 0.0);
}

}  // namespace

BENCHMARK(BM_ExactAllocator)->Arg(3)->Arg(4);
BENCHMARK(BM_ExactPlatform)->Arg(4)->Arg(8);
BENCHMARK(BM_ExactPlatformUnreachable)->Arg(4)->Arg(8)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IpoptPlatform)->Arg(4)->Arg(8)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IpoptPlatformSeeded)->Arg(4)->Arg(8)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IpoptAllocator)->Arg(3)->Arg(4)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_IpoptAllocatorSeeded)->Arg(3)->Arg(4)->Unit(benchmark::kMicrosecond);
