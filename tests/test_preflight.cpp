// The pre-flight check (plugin/src/preflight.cpp) against an independent
// evaluation of the same conditions on the reference.
#include "cddr/preflight.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cddr {
namespace {

std::shared_ptr<const Robot> paperRobot() {
  RobotParams p;
  p.anchors_m = regularPolygonAnchors(3, 1.0);
  p.pulleys.assign(3, Pulley{0.05, 0.0008, 0.01});
  return std::make_shared<const Robot>(p);
}

CartesianController circleController(double period_s, TensionLimits limits, ControllerParams cp = {}) {
  CircleParams c;
  c.period_s = period_s;
  return CartesianController(paperRobot(), makeCircle(c), makeExactAllocator(limits), cp);
}

TEST(Preflight, ThePapersCirclePassesEverySample) {
  const auto c = circleController(1.0, TensionLimits{1.0});
  const PreflightReport r = preflight(c, 1.0);
  EXPECT_EQ(r.samples, 1001);  // 0, 1 ms, ..., 1 s
  EXPECT_TRUE(r.ok()) << r.failed_samples << " failing samples";
  EXPECT_FALSE(r.torque.checked) << "no torque limits, nothing to check";
}

TEST(Preflight, AFastCircleWithATensionCapFailsWhereTheAllocatorDoes) {
  // The paper's circle in 0.5 s needs ~4x the acceleration; cap T at 25 N.
  const TensionLimits limits{1.0, 25.0};
  const auto c = circleController(0.5, limits);
  const PreflightReport r = preflight(c, 0.5);
  ASSERT_FALSE(r.ok()) << "expected the capped tensions to fail somewhere";
  // Independent check: W = M(X_R) Xdd_R (eq. 14 with zero error, eq. 11a'),
  // no gravity; the exact allocator on S(X_R), W at the same 1 ms samples.
  const Robot& robot = c.robot();
  const auto exact = makeExactAllocator(limits);
  double first = NAN;
  long failing = 0;
  for (long k = 0; k <= 500; ++k) {
    const double t = k * 1e-3;
    const Reference ref = c.trajectory().at(t);
    const Vec2 W = robot.massMatrix(robot.pose(ref.X)) * ref.Xdd;
    const Mat2N S = robot.structureMatrix(robot.pose(ref.X));
    if (exact->allocate(S, W).status != AllocationStatus::Optimal) {
      ++failing;
      if (std::isnan(first)) first = t;
    }
  }
  ASSERT_GT(failing, 0);
  EXPECT_DOUBLE_EQ(r.wrench.first_failure_s, first) << "first failing sample, pre-flight vs independent";
  EXPECT_EQ(r.wrench.failed_samples, failing);
  EXPECT_EQ(r.inside.failed_samples, 0);
  EXPECT_NEAR(r.failedFraction(), failing / 501.0, 1e-12);
  ASSERT_NE(r.firstFailure(), nullptr);
  EXPECT_EQ(r.firstFailure()->name, "wrench");
  // The stretches cover exactly the failing samples.
  long covered = 0;
  for (const auto& [a, b] : r.wrench.intervals) covered += std::lround((b - a) / 1e-3) + 1;
  EXPECT_EQ(covered, failing);
}

TEST(Preflight, APointOutsideTheFrameFailsFromTheStart) {
  const CartesianController c(paperRobot(), makeHold(Vec2(0.8, 0.0), 0.2), makeExactAllocator(TensionLimits{1.0}),
                              ControllerParams{});
  const PreflightReport r = preflight(c, 0.2);
  EXPECT_EQ(r.inside.failed_samples, r.samples);
  EXPECT_EQ(r.inside.first_failure_s, 0.0);
  EXPECT_DOUBLE_EQ(r.failedFraction(), 1.0);
}

TEST(Preflight, TorqueLimitsAreCheckedWhenSet) {
  ControllerParams cp;
  cp.tau_min_Nm = 0.0;
  cp.tau_max_Nm = 0.5;  // N m: r T <= 0.5 means T <= 10 N, below the circle's ~35 N peak
  const auto c = circleController(1.0, TensionLimits{1.0}, cp);
  const PreflightReport r = preflight(c, 1.0);
  EXPECT_TRUE(r.torque.checked);
  EXPECT_GT(r.torque.failed_samples, 0);
  EXPECT_EQ(r.wrench.failed_samples, 0) << "the tensions alone are feasible";
}

TEST(Preflight, FailingStretchesOfAllConditionsAreMerged) {
  // Stretches of different conditions that touch (within 1.5 steps) are one.
  PreflightReport r;
  r.step_s = 1e-3;
  r.inside.intervals = {{0.0, 0.1}, {0.5, 0.6}};
  r.wrench.intervals = {{0.101, 0.2}};
  r.torque.intervals = {{0.55, 0.7}, {0.9, 0.9}};
  const auto merged = r.failingStretches();
  const std::vector<std::pair<double, double>> expected{{0.0, 0.2}, {0.5, 0.7}, {0.9, 0.9}};
  EXPECT_EQ(merged, expected);
}

TEST(Preflight, BadArgumentsAreNamed) {
  const auto c = circleController(1.0, TensionLimits{1.0});
  EXPECT_THROW(preflight(c, 0.0), std::invalid_argument);
  EXPECT_THROW(preflight(c, 1.0, -1e-3), std::invalid_argument);
}

}  // namespace
}  // namespace cddr
