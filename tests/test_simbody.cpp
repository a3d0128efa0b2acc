// The Simbody plant on its own: cable sign convention, statics, energy
// balance, the elastic cable, and the unilateral cable invariants.
#include "cddr/simbody_plant.hpp"

#include "cddr/reduced_plant.hpp"
#include "taut_circle.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace cddr {
namespace {

Robot paperTriangle(Vec2 gravity = Vec2::Zero()) {
  RobotParams p;
  p.anchors_m = regularPolygonAnchors(3, 1.0);
  p.pulleys.assign(3, Pulley{0.05, 0.0008, 0.01});
  p.mass_kg = 1.0;
  p.gravity_mps2 = gravity;
  return Robot(p);
}

std::shared_ptr<const CartesianController> controllerFor(const Robot& robot, ControllerParams cp = {}) {
  auto r = std::make_shared<const Robot>(robot);
  return std::make_shared<CartesianController>(r, makeHold(Vec2::Zero(), 1.0),
                                               makeExactAllocator(TensionLimits{1.0, 1e9}), cp);
}

/// Statics, eq. (5): the tensions T with S T = -F (F the constant force on
/// the mass: gravity m g plus F_ext) at the centroid, lifted so the smallest
/// is 2 N (the null space of S there is (1, 1, 1)).
VecN staticTensions(const Robot& robot, const Vec2& F_N) {
  const Mat2N S = robot.structureMatrix(Vec2::Zero());
  VecN T = S.transpose() * (S * S.transpose()).ldlt().solve(-F_N);
  T.array() += 2.0 - T.minCoeff();
  return T;
}

/// Open-loop run with tau = r T for 0.5 s: the mass stays at the origin and
/// the constraint multipliers are T. The equilibrium is exact; drift comes
/// from the integrator (accuracy 1e-7) and the constraint tolerance (1e-10 m):
/// micrometres at most. Multipliers solve the same linear system to round-off.
SimulationResult expectStaticHold(const Robot& robot, const VecN& T) {
  constexpr double kPosTol_m = 1e-6;
  constexpr double kTensionTol_N = 1e-6;
  SimulationOptions opt;
  opt.duration_s = 0.5;
  opt.sample_hz = 100;
  const auto result = SimbodyPlant(controllerFor(robot)).simulateOpenLoop(robot.radii().cwiseProduct(T), opt);
  EXPECT_TRUE(result.completed) << result.failure;
  for (const auto& row : result.samples) {
    EXPECT_LT(row.X.norm(), kPosTol_m) << "t = " << row.t_s << " X = " << row.X.transpose();
    for (int i = 0; i < robot.numCables(); ++i)
      EXPECT_NEAR(row.tension_N[i], T[i], kTensionTol_N) << "cable " << i + 1 << " at t = " << row.t_s;
  }
  return result;
}

TEST(SimbodyPlant, HoldsAWeightWithTheStaticTensionsOfEquation5) {
  // Gravity down; torques tau = r T with S T = -m g (eq. 5) hold the mass at
  // the origin, and the constraint multipliers are the tensions T.
  const Robot robot = paperTriangle(Vec2(0, -9.81));
  const auto result = expectStaticHold(robot, staticTensions(robot, Vec2(0, -9.81)));
  EXPECT_TRUE(result.events.empty());
}

TEST(SimbodyPlant, ExternalForceIsHeldByTheTensionsThatBalanceIt) {
  // A constant environment force F_ext = -F_R = (4, -3) N (the companion
  // paper's F_R) instead of gravity is held by the tensions of S T = -F_ext.
  const Robot base = paperTriangle();
  RobotParams p = base.params();
  p.external_force_N = Vec2(4, -3);
  const Robot robot(p);
  const VecN T = staticTensions(robot, p.external_force_N);
  expectStaticHold(robot, T);
  // And the same torques without the force do not hold it: the mass moves.
  SimulationOptions opt;
  opt.duration_s = 0.5;
  opt.sample_hz = 100;
  const auto free = SimbodyPlant(controllerFor(base)).simulateOpenLoop(base.radii().cwiseProduct(T), opt);
  EXPECT_GT(free.samples.back().X.norm(), 1e-3);
}

TEST(SimbodyPlant, EnergyBalancesUnderConstantTorques) {
  // No controller: constant, unequal torques accelerate the mass while all
  // cables stay taut (checked). Rigid taut cables do no net work, so
  // delta KE = motor work - damping loss.
  const Robot robot = paperTriangle();
  const auto audit = testing::runConstantTorqueAudit(SimbodyPlant(controllerFor(robot)));
  if (::testing::Test::HasFailure()) return;  // the premise failed
  // Trapezoid error on the damping integral (h = 5e-5 s) is ~1e-9 J; the
  // integrator at accuracy 1e-9 adds relative errors ~1e-8. 1e-6 relative.
  const double residual = audit.kinetic_change_J - (audit.motor_work_J - audit.damping_loss_J);
  std::printf("energy: dKE = %.9g J, motor work = %.9g J, damping = %.9g J, residual = %.3g J\n",
              audit.kinetic_change_J, audit.motor_work_J, audit.damping_loss_J, residual);
  EXPECT_LT(std::abs(residual), 1e-6 * audit.motor_work_J)
      << "dKE = " << audit.kinetic_change_J << " J, motor work = " << audit.motor_work_J
      << " J, damping loss = " << audit.damping_loss_J << " J";
}

TEST(SimbodyPlant, ACableWithoutTorqueThatIsPulledGoesSlackAtOnce) {
  // tau_3 < 0 unwinds pulley 3: the cable cannot push, so it must be slack
  // (and carry no tension) from the start.
  const Robot robot = paperTriangle();
  SimbodyPlant plant(controllerFor(robot));
  SimulationOptions opt;
  opt.duration_s = 0.05;
  opt.sample_hz = 1000;
  const auto result = plant.simulateOpenLoop((VecN(3) << 0.1, 0.1, -0.05).finished(), opt);
  ASSERT_TRUE(result.completed) << result.failure;
  for (const auto& row : result.samples) {
    EXPECT_EQ(row.slack[2], 1) << "t = " << row.t_s;
    EXPECT_EQ(row.tension_N[2], 0.0);
    EXPECT_GE(row.tension_N.head<2>().minCoeff(), 0.0);
  }
}

TEST(SimbodyPlant, AgreesWithTheReducedModelWhileEveryCableIsTaut) {
  // The high-fidelity regression (tests/taut_circle.hpp): every Simbody
  // tension stays above zero, so both plants integrate the same equations
  // (11) and differ only by integration error.
  const auto runs = testing::runTautCircle(paperTriangle());
  // Bound: relative accuracy 1e-9 on ~0.1 m positions gives local errors of
  // ~1e-10 m; over the 400 samples of 2 s they add up to at most ~1e-8 m,
  // and tensions (multipliers vs eq. 4) to ~1e-5 N; 1e-7 m and 1e-4 N leave a
  // margin of ten over that bound. Measured: 8e-12 m and 1.5e-8 N.
  constexpr double kPosTol_m = 1e-7, kTensionTol_N = 1e-4;
  std::printf("simbody vs reduced: largest |dX| = %.3g m, largest |dT| = %.3g N\n", runs.worst_dX_m,
              runs.worst_dT_N);
  EXPECT_LT(runs.worst_dX_m, kPosTol_m) << "largest position difference " << runs.worst_dX_m << " m";
  EXPECT_LT(runs.worst_dT_N, kTensionTol_N) << "largest tension difference " << runs.worst_dT_N << " N";
}

}  // namespace
}  // namespace cddr
