// The paper's reduced model (eq. 11 integrated directly) and the controller
// driving it.
#include "cddr/reduced_plant.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>

namespace cddr {
namespace {

std::shared_ptr<const Robot> triangle() {
  RobotParams p;
  p.anchors_m = regularPolygonAnchors(3, 1.0);
  p.pulleys.assign(3, Pulley{0.05, 0.0008, 0.01});
  return std::make_shared<const Robot>(p);
}

std::shared_ptr<const CartesianController> paperController(ControllerParams cp = {}) {
  return std::make_shared<CartesianController>(triangle(), makeCircle(CircleParams{}),
                                               makeExactAllocator(TensionLimits{1.0, 1e9}), cp);
}

TEST(ReducedPlant, TensionsOfEquation4ProduceTheMotion) {
  // eq. (1) and (5): m Xdd = S T. Xdd by central differences of the sampled
  // velocity (h = 1e-4 s; Xddd up to ~1e3 m/s^3 gives truncation ~1e-5 N
  // relative to forces ~100 N, and the bang-bang switch at 0.5 s is avoided).
  auto ctrl = paperController();
  SimulationOptions opt;
  opt.sample_hz = 10000;
  opt.accuracy = 1e-10;
  const auto r = ReducedPlant(ctrl).simulate(opt);
  ASSERT_TRUE(r.completed) << r.failure;
  constexpr double kTol_N = 1e-2;
  const double h = 1.0 / opt.sample_hz;
  for (size_t k = 1; k + 1 < r.samples.size(); k += 97) {
    const auto& row = r.samples[k];
    if (std::abs(row.t_s - 0.5) < 3 * h) continue;
    const Vec2 Xdd = (r.samples[k + 1].Xd - r.samples[k - 1].Xd) / (2 * h);
    const Vec2 ST = Mat2N(ctrl->robot().structureMatrix(ctrl->robot().pose(row.X))) * row.tension_N;
    ASSERT_LT((Xdd - ST).norm(), kTol_N) << "t = " << row.t_s << ": m Xdd = " << Xdd.transpose()
                                        << ", S T = " << ST.transpose();
  }
}

TEST(ReducedPlant, ConvergesAsTheAccuracyTightens) {
  // The DP5(4) integrator's global error scales with the requested accuracy:
  // 1e-6 and 1e-10 must agree to about 1e-6 m on a 0.2 m circle.
  auto ctrl = paperController();
  SimulationOptions coarse, fine;
  coarse.accuracy = 1e-6;
  fine.accuracy = 1e-10;
  const auto a = ReducedPlant(ctrl).simulate(coarse), b = ReducedPlant(ctrl).simulate(fine);
  double worst = 0;
  for (size_t k = 0; k < a.samples.size(); ++k) worst = std::max(worst, (a.samples[k].X - b.samples[k].X).norm());
  EXPECT_LT(worst, 1e-5) << "difference " << worst << " m";
  EXPECT_GT(worst, 0.0) << "two accuracies giving identical paths means the setting is ignored";
}

TEST(ReducedPlant, SampledControllerHoldsItsOutputBetweenSamples) {
  ControllerParams cp;
  cp.rate_hz = 100;  // 10 ms; output at 1 kHz
  auto ctrl = paperController(cp);
  const auto r = ReducedPlant(ctrl).simulate(SimulationOptions{});
  ASSERT_TRUE(r.completed) << r.failure;
  for (size_t k = 1; k < r.samples.size(); ++k) {
    const double t = r.samples[k].t_s;
    const bool newSample = std::abs(t * 100 - std::round(t * 100)) < 1e-9;
    if (!newSample)
      ASSERT_EQ(r.samples[k].control.tau_Nm, r.samples[k - 1].control.tau_Nm) << "torque changed at t = " << t;
    else
      ASSERT_NE(r.samples[k].control.tau_Nm, r.samples[k - 1].control.tau_Nm) << "no new sample at t = " << t;
  }
}

TEST(ReducedPlant, FeedforwardAloneTracksWhenTheModelIsExactAndNIsZero) {
  // With no damping, no pulley inertia effect on N (J -> tiny) and the
  // feedforward on, eq. (14) cancels M Xdd_R; the residual error comes from
  // N = S R^-1 J d/dt(dbeta/dX) Xd, which is O(J): with J 1000x smaller the
  // peak error must shrink by about as much as the gains leave.
  RobotParams p;
  p.anchors_m = regularPolygonAnchors(3, 1.0);
  p.pulleys.assign(3, Pulley{0.05, 0.0008, 0.01});
  auto run = [&](double J, double c) {
    RobotParams q = p;
    for (auto& pl : q.pulleys) { pl.inertia_kgm2 = J; pl.damping_Nms = c; }
    auto ctrl = std::make_shared<CartesianController>(std::make_shared<const Robot>(q), makeCircle(CircleParams{}),
                                                      makeExactAllocator(TensionLimits{1.0, 1e9}), ControllerParams{});
    const auto r = ReducedPlant(ctrl).simulate(SimulationOptions{});
    double peak = 0;
    for (const auto& row : r.samples) peak = std::max(peak, (row.control.ref.X - row.X).norm());
    return peak;
  };
  const double paper = run(0.0008, 0.01), ideal = run(0.0008e-3, 0.0);
  EXPECT_LT(ideal, 1e-2 * paper) << "paper-parameter peak " << paper << " m, near-ideal peak " << ideal << " m";
}

}  // namespace
}  // namespace cddr
