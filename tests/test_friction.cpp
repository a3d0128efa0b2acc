// Pulley Coulomb friction tau_f = -tau_c tanh(betad / w_s) (robot.hpp) in
// both plants: the breakaway threshold of a held pulley, the energy balance
// with friction on, and the agreement of the reduced and Simbody plants.
#include "cddr/simbody_plant.hpp"

#include "cddr/reduced_plant.hpp"
#include "taut_circle.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace cddr {
namespace {

// The paper's triangle (side 1 m, r = 0.05 m, J = 8e-4 kg m^2, c = 0.01 N m s)
// with friction tau_c, w_s on every pulley.
Robot frictionTriangle(double tauc_Nm, double ws_radps) {
  RobotParams p;
  p.anchors_m = regularPolygonAnchors(3, 1.0);
  Pulley pulley{0.05, 0.0008, 0.01};
  pulley.coulomb_Nm = tauc_Nm;
  pulley.coulomb_speed_radps = ws_radps;
  p.pulleys.assign(3, pulley);
  p.mass_kg = 1.0;
  return Robot(p);
}

TEST(Friction, ParametersAreValidatedWithFieldAndValue) {
  auto message = [](double tauc, double ws) -> std::string {
    try {
      frictionTriangle(tauc, ws);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message(-0.1, 1e-3).find("coulomb_Nm = -0.1"), std::string::npos) << message(-0.1, 1e-3);
  EXPECT_NE(message(0.1, 0.0).find("coulomb_speed_radps = 0"), std::string::npos) << message(0.1, 0.0);
  EXPECT_NE(message(0.1, NAN).find("coulomb_speed_radps"), std::string::npos);
  EXPECT_EQ(message(0.0, 1e-3), "");
  const Robot robot = frictionTriangle(0.05, 1e-3);
  const VecN tf = robot.frictionTorques((VecN(3) << 1.0, -1e-3, 0.0).finished());
  EXPECT_NEAR(tf[0], -0.05, 1e-12);                       // |betad| >> w_s: Coulomb level
  EXPECT_NEAR(tf[1], 0.05 * std::tanh(1.0), 1e-15);       // at w_s: tanh(1) of it
  EXPECT_EQ(tf[2], 0.0);
}

// Held at the centroid by T = 10 N in every cable (S T = 0), plus an extra
// torque delta on pulley 1. Returns the largest |beta_1 - beta_1(0)| (rad) and
// |X| (m) over the run.
struct Motion {
  double beta1_rad = 0, X_m = 0;
  bool anySlack = false;
};
Motion heldWithExtraTorque(const Robot& robot, double delta_Nm, double duration_s) {
  constexpr double kHoldTension_N = 10.0;
  VecN tau = robot.radii() * kHoldTension_N;
  tau[0] += delta_Nm;
  SimulationOptions opt;
  opt.duration_s = duration_s;
  opt.sample_hz = 200;
  opt.accuracy = 1e-9;
  const auto result = SimbodyPlant::simulateConstantTorques(robot, tau, opt);
  EXPECT_TRUE(result.completed) << result.failure;
  Motion m;
  const double beta10 = result.samples.front().beta_rad[0];
  for (const auto& row : result.samples) {
    m.beta1_rad = std::max(m.beta1_rad, std::abs(row.beta_rad[0] - beta10));
    m.X_m = std::max(m.X_m, row.X.norm());
    for (int s : row.slack) m.anySlack = m.anySlack || s;
  }
  return m;
}

TEST(Friction, AHeldPulleyNeedsTorqueBeyondTheFrictionLevelToMove) {
  // Creep bound. At the centroid of the equilateral triangle the generalized
  // force of delta on pulley 1, S R^-1 e_1 delta = -u_1 delta / r, points
  // along u_1; the mass matrix there is (m + 1.5 J / r^2) I and the friction
  // and damping are symmetric about the u_1 axis, so the mass moves along u_1
  // with betad_1 = b and betad_2 = betad_3 = -b / 2 (sum u_i = 0). Along that
  // line M_eff bdot = delta - tau_c (tanh(b / w_s) + tanh(b / (2 w_s))) - c (1.5 b),
  // a monotone first-order law from b = 0: b rises to the creep rate
  // b* = root of tanh(b / w_s) + tanh(b / (2 w_s)) = delta / tau_c (damping
  // neglected: it only lowers b*) and never exceeds it. Hence
  //   |beta_1 - beta_1(0)| <= b* t,  |X| = r |beta_1 - beta_1(0)| <= r b* t.
  // For delta < tau_c the single-pulley bound b* <= w_s atanh(delta / tau_c)
  // holds as well (power balance: delta b >= tau_c b tanh(b / w_s)).
  // The threshold of the coupled system is therefore 2 tau_c, not tau_c: the
  // breakaway is checked at 3 tau_c.
  constexpr double kTauc_Nm = 0.05, kWs_radps = 1e-3, kDuration_s = 0.5;
  const Robot robot = frictionTriangle(kTauc_Nm, kWs_radps);
  auto creepRate = [&](double delta) {  // bisection on the monotone left side
    double lo = 0, hi = 100 * kWs_radps;
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (lo + hi);
      (std::tanh(mid / kWs_radps) + std::tanh(mid / (2 * kWs_radps)) < delta / kTauc_Nm ? lo : hi) = mid;
    }
    return hi;
  };
  // Integrator (accuracy 1e-9) and constraint projection (1e-10 m) errors on
  // the displacement: 1e-8 rad / 1e-9 m absolute slack on the bound.
  constexpr double kIntegrationSlack_rad = 1e-8, kIntegrationSlack_m = 1e-9;
  for (double fraction : {0.5, 1.5}) {
    const double delta = fraction * kTauc_Nm;
    const double bStar = creepRate(delta);
    if (fraction < 1) {
      EXPECT_LE(bStar, kWs_radps * std::atanh(fraction) * (1 + 1e-12));
    }
    const Motion m = heldWithExtraTorque(robot, delta, kDuration_s);
    const double boundBeta = bStar * kDuration_s + kIntegrationSlack_rad;
    const double boundX = robot.radii()[0] * bStar * kDuration_s + kIntegrationSlack_m;
    std::printf("delta = %.2f tau_c: |dbeta_1| = %.3g rad (bound %.3g), |X| = %.3g m (bound %.3g)\n", fraction,
                m.beta1_rad, boundBeta, m.X_m, boundX);
    EXPECT_FALSE(m.anySlack);
    EXPECT_LE(m.beta1_rad, boundBeta) << "delta = " << delta << " N m: expected |dbeta_1| <= " << boundBeta
                                      << " rad, found " << m.beta1_rad;
    EXPECT_LE(m.X_m, boundX) << "delta = " << delta << " N m: expected |X| <= " << boundX << " m, found "
                             << m.X_m;
  }
  // Without friction the same 0.5 tau_c moves the mass by centimetres: the
  // "stay" above is the friction's doing. Along u_1 the net force is
  // delta / r = 0.5 N on M_eff = 1.48 kg against the viscous 1.5 c / r^2 =
  // 6 N s/m (time constant 0.25 s, terminal speed 0.083 m/s): ~1.7 cm in
  // 0.5 s. 1 cm is the lower bound checked.
  constexpr double kMovedX_m = 1e-2;
  const Motion free = heldWithExtraTorque(frictionTriangle(0.0, kWs_radps), 0.5 * kTauc_Nm, kDuration_s);
  std::printf("no friction, delta = 0.5 tau_c: |X| = %.3g m\n", free.X_m);
  EXPECT_GT(free.X_m, kMovedX_m) << "expected |X| > " << kMovedX_m << " m, found " << free.X_m;
  // Above the threshold: delta = 3 tau_c leaves (3 - 2) tau_c / r = 1 N net
  // along u_1 once sliding: twice the case above, ~3.4 cm in 0.5 s; again 1 cm.
  const Motion moved = heldWithExtraTorque(robot, 3.0 * kTauc_Nm, kDuration_s);
  std::printf("delta = 3.00 tau_c: |dbeta_1| = %.3g rad, |X| = %.3g m\n", moved.beta1_rad, moved.X_m);
  EXPECT_FALSE(moved.anySlack);
  EXPECT_GT(moved.X_m, kMovedX_m) << "expected |X| > " << kMovedX_m << " m, found " << moved.X_m;
}

TEST(Friction, EnergyBalancesWithFrictionOn) {
  // The constant unequal torques of test_simbody's energy test, now with
  // tau_c = 0.02 N m (w_s = 1e-3 rad/s): the mass accelerates, every cable
  // stays taut, and dKE = motor work - damping loss - friction loss.
  const Robot robot = frictionTriangle(0.02, 1e-3);
  const auto audit = testing::runConstantTorqueAudit(robot);
  if (::testing::Test::HasFailure()) return;  // the premise failed
  ASSERT_GT(audit.friction_loss_J, 1e-2 * audit.motor_work_J) << "friction must take a visible share";
  // Tolerance: as in test_simbody (trapezoid h = 5e-5 s on smooth powers,
  // ~1e-9 J; integrator ~1e-8 relative), plus the friction power's start-up:
  // the pulleys leave betad = 0 through the steep tanh region, where the
  // trapezoid error is at most tau_c w_s h per pulley ~ 1e-12 J. 1e-6
  // relative to the motor work, as there.
  constexpr double kRelTol = 1e-6;
  const double expected = audit.motor_work_J - audit.damping_loss_J - audit.friction_loss_J;
  const double residual = audit.kinetic_change_J - expected;
  std::printf("energy: dKE = %.9g J, motor = %.9g J, damping = %.9g J, friction = %.9g J, residual = %.3g J\n",
              audit.kinetic_change_J, audit.motor_work_J, audit.damping_loss_J, audit.friction_loss_J, residual);
  EXPECT_LT(std::abs(residual), kRelTol * audit.motor_work_J)
      << "expected dKE = " << expected << " J, found " << audit.kinetic_change_J << " J, tolerance "
      << kRelTol * audit.motor_work_J << " J";
}

TEST(Friction, ReducedAndSimbodyPlantsAgreeWithFrictionOn) {
  // test_simbody's agreement case (slow smooth circle, radius 0.1 m, period
  // 2 s, min tension 5 N) with uncompensated pulley friction tau_c = 0.02 N m,
  // w_s = 1e-2 rad/s: the friction changes tensions by tau_c / r = 0.4 N,
  // far from the 5 N margin, so every cable stays taut (checked) and both
  // plants integrate the same eq. (11') with the friction term.
  const auto runs = testing::runTautCircle(frictionTriangle(0.02, 1e-2));
  // Tolerances as in test_simbody's agreement test (1e-7 m, 1e-4 N: ten times
  // the accumulated integration error at accuracy 1e-9 over 2 s). The
  // friction is smooth (slope tau_c / w_s = 2 N m s at betad = 0, the pulley
  // rates cross zero a few times per period) and does not change the error
  // order, so the same tolerances apply.
  constexpr double kPosTol_m = 1e-7, kTensionTol_N = 1e-4;
  // The friction must matter: the tracking differs from the friction-free run.
  const auto c = ReducedPlant(testing::tautCircleController(frictionTriangle(0.0, 1e-2)))
                     .simulate(testing::tautCircleOptions());
  ASSERT_TRUE(c.completed) << c.failure;
  double frictionEffect = 0;
  for (size_t k = 0; k < std::min(c.samples.size(), runs.reduced.samples.size()); ++k)
    frictionEffect = std::max(frictionEffect, (runs.reduced.samples[k].X - c.samples[k].X).norm());
  std::printf("friction on: simbody vs reduced largest |dX| = %.3g m, |dT| = %.3g N; friction moves X by %.3g m\n",
              runs.worst_dX_m, runs.worst_dT_N, frictionEffect);
  EXPECT_GT(frictionEffect, 100 * kPosTol_m) << "friction effect " << frictionEffect << " m is too small to test";
  EXPECT_LT(runs.worst_dX_m, kPosTol_m) << "expected |dX| < " << kPosTol_m << " m, found " << runs.worst_dX_m << " m";
  EXPECT_LT(runs.worst_dT_N, kTensionTol_N)
      << "expected |dT| < " << kTensionTol_N << " N, found " << runs.worst_dT_N << " N";
}

}  // namespace
}  // namespace cddr
