// The cases shared by test_simbody and test_friction. The high-fidelity
// regression case:
// a slow, smooth circle (radius 0.1 m, period 2 s, min_tension 5 N) on which
// every Simbody cable stays taut, run on both plants with the same
// controller at accuracy 1e-9, 200 samples per second.
#pragma once

#include "cddr/reduced_plant.hpp"
#include "cddr/simbody_plant.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <memory>

namespace cddr::testing {

struct TautCircleRuns {
  SimulationResult simbody, reduced;
  double worst_dX_m = 0;  ///< largest |X_simbody - X_reduced| over the samples
  double worst_dT_N = 0;  ///< largest |T_simbody - T_reduced| over samples and cables
};

inline std::shared_ptr<const CartesianController> tautCircleController(const Robot& robot) {
  CircleParams cp;
  cp.radius_m = 0.1;
  cp.period_s = 2.0;
  cp.profile = CircleProfile::Smooth;
  return std::make_shared<CartesianController>(std::make_shared<const Robot>(robot), makeCircle(cp),
                                               makeExactAllocator(TensionLimits{5.0, 1e9}), ControllerParams{});
}

inline SimulationOptions tautCircleOptions() {
  SimulationOptions opt;
  opt.duration_s = 2.0;
  opt.sample_hz = 200;
  opt.accuracy = 1e-9;
  return opt;
}

/// Runs both plants and checks the premise (both complete, same samples, no
/// slack event, every Simbody tension > 0) with gtest failures.
inline TautCircleRuns runTautCircle(const Robot& robot) {
  TautCircleRuns r;
  const auto ctrl = tautCircleController(robot);
  r.simbody = SimbodyPlant(ctrl).simulate(tautCircleOptions());
  r.reduced = ReducedPlant(ctrl).simulate(tautCircleOptions());
  EXPECT_TRUE(r.simbody.completed) << r.simbody.failure;
  EXPECT_TRUE(r.reduced.completed) << r.reduced.failure;
  EXPECT_EQ(r.simbody.samples.size(), r.reduced.samples.size());
  EXPECT_TRUE(r.simbody.events.empty()) << "a cable went slack: the premise of this test is broken";
  const size_t n = std::min(r.simbody.samples.size(), r.reduced.samples.size());
  for (size_t k = 0; k < n; ++k) {
    const auto& a = r.simbody.samples[k];
    const auto& b = r.reduced.samples[k];
    r.worst_dX_m = std::max(r.worst_dX_m, (a.X - b.X).norm());
    r.worst_dT_N = std::max(r.worst_dT_N, (a.tension_N - b.tension_N).cwiseAbs().maxCoeff());
    EXPECT_GT(a.tension_N.minCoeff(), 0.0) << "t = " << a.t_s;
  }
  return r;
}

/// The energy of a constant-torque run, from its rows alone (SI units, J):
/// kinetic energy of the mass and the pulleys, 1/2 m |Xd|^2 + 1/2 sum J betad^2;
/// work of the constant torques, tau . (beta_end - beta_start); work of the
/// constant load m g + F_ext, (m g + F_ext) . (X_end - X_start); and the
/// damping and friction losses, the trapezoidal rule on c betad^2 and on the
/// friction power sum tau_c tanh(betad / w_s) betad over the rows. Rigid taut
/// cables do no net work, so kinetic_change = motor_work + load_work -
/// damping_loss - friction_loss.
struct EnergyAudit {
  double kinetic_change_J = 0, motor_work_J = 0, load_work_J = 0, damping_loss_J = 0, friction_loss_J = 0;
};

inline EnergyAudit energyAudit(const Robot& robot, const VecN& tau, const SimulationResult& r) {
  EnergyAudit a;
  if (r.samples.size() < 2) return a;
  const auto kinetic = [&](const PlantSample& row) {
    return 0.5 * robot.params().mass_kg * row.Xd.squaredNorm() +
           0.5 * robot.inertias().dot(row.betad_radps.cwiseProduct(row.betad_radps));
  };
  const auto damping = [&](const PlantSample& row) {
    return robot.dampings().dot(row.betad_radps.cwiseProduct(row.betad_radps));
  };
  const PlantSample &first = r.samples.front(), &last = r.samples.back();
  a.kinetic_change_J = kinetic(last) - kinetic(first);
  a.motor_work_J = tau.dot(last.beta_rad - first.beta_rad);
  a.load_work_J = robot.knownWrench().head<2>().dot(last.X - first.X);
  for (size_t k = 1; k < r.samples.size(); ++k) {
    const PlantSample &p = r.samples[k - 1], &q = r.samples[k];
    const double h = q.t_s - p.t_s;
    a.damping_loss_J += 0.5 * h * (damping(p) + damping(q));
    a.friction_loss_J += 0.5 * h * (robot.frictionPower(p.betad_radps) + robot.frictionPower(q.betad_radps));
  }
  return a;
}

/// The energy-balance case shared by test_simbody and test_friction: no
/// controller, the constant unequal torques tau = (0.30, 0.10, 0.12) N m for
/// 0.15 s at accuracy 1e-9, sampled at 20 kHz (dense samples for the
/// trapezoidal loss integrals). Checks the premise with gtest failures: the
/// run completes, every cable stays taut, the mass moves (dKE > 1e-3 J).
inline EnergyAudit runConstantTorqueAudit(const Robot& robot) {
  SimulationOptions opt;
  opt.duration_s = 0.15;
  opt.sample_hz = 20000;
  opt.accuracy = 1e-9;
  const VecN tau = (VecN(3) << 0.30, 0.10, 0.12).finished();
  const auto result = SimbodyPlant::simulateConstantTorques(robot, tau, opt);
  EXPECT_TRUE(result.completed) << result.failure;
  for (const auto& row : result.samples)
    for (int i = 0; i < 3; ++i) EXPECT_EQ(row.slack[i], 0) << "cable " << i + 1 << " went slack at " << row.t_s;
  const EnergyAudit audit = energyAudit(robot, tau, result);
  EXPECT_GT(audit.kinetic_change_J, 1e-3) << "the mass must actually move";
  return audit;
}

}  // namespace cddr::testing
