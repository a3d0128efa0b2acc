// The Simbody plant on its own: cable sign convention, statics, energy
// balance, the elastic cable, and the unilateral cable invariants.
#include "cddr/simbody_plant.hpp"

#include "cddr/reduced_plant.hpp"
#include "taut_circle.hpp"

#include "../plugin/src/cable_lcp.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>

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

/// Statics, eq. (5): the tensions T with S T = -F (F the constant force on
/// the mass: gravity m g plus F_ext) at the centroid, lifted so the smallest
/// is 2 N (the null space of S there is (1, 1, 1)).
VecN staticTensions(const Robot& robot, const Vec2& F_N) {
  const Mat2N S = robot.structureMatrix(robot.pose(Vec2::Zero()));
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
  const auto result = SimbodyPlant::simulateConstantTorques(robot, robot.radii().cwiseProduct(T), opt);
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
  const auto free = SimbodyPlant::simulateConstantTorques(base, base.radii().cwiseProduct(T), opt);
  EXPECT_GT(free.samples.back().X.norm(), 1e-3);
}

TEST(SimbodyPlant, EnergyBalancesUnderConstantTorques) {
  // No controller: constant, unequal torques accelerate the mass while all
  // cables stay taut (checked). Rigid taut cables do no net work, so
  // delta KE = motor work - damping loss.
  const Robot robot = paperTriangle();
  const auto audit = testing::runConstantTorqueAudit(robot);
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
  SimulationOptions opt;
  opt.duration_s = 0.05;
  opt.sample_hz = 1000;
  const auto result = SimbodyPlant::simulateConstantTorques(robot, (VecN(3) << 0.1, 0.1, -0.05).finished(), opt);
  ASSERT_TRUE(result.completed) << result.failure;
  // It starts slack, and the event log says so at t = 0.
  ASSERT_FALSE(result.events.empty()) << "no event for the cable that starts slack";
  EXPECT_EQ(result.events.front().t_s, 0.0);
  EXPECT_EQ(result.events.front().cable, 2);
  EXPECT_EQ(result.events.front().kind, CableEventKind::Slack);
  for (const auto& row : result.samples) {
    EXPECT_EQ(row.slack[2], 1) << "t = " << row.t_s;
    EXPECT_EQ(row.tension_N[2], 0.0);
    EXPECT_GE(row.tension_N.head<2>().minCoeff(), 0.0);
  }
}

TEST(SimbodyPlant, ATensionDipWithinOneStepIsNotMissed) {
  // Case 229 of scenarios/sweeps/monte_carlo_mass_inertia.yaml: the paper
  // circle without feedforward, m = 0.87676 kg, J = 6.4392e-4 kg m^2, exact
  // allocator, continuous control, accuracy 1e-6. With only Simbody's
  // step-end witnesses a cable's tension dipped below zero and back between
  // two step ends: the samples showed -0.477 N with the cable still taut,
  // and one slack event instead of two. With the event stepper's checks
  // inside a step (README, "The slack model") taut rigid cables never push:
  // every sample's tension >= -1e-9 N, the promised floor (a taut cable's
  // witness is T + 5e-10 N, so the stepper leaves none below -5e-10 N).
  RobotParams p = paperTriangle().params();
  p.mass_kg = 0.8767611642040142;
  for (auto& pulley : p.pulleys) pulley.inertia_kgm2 = 0.0006439204486124096;
  ControllerParams params;
  params.feedforward = false;
  const auto ctrl = std::make_shared<CartesianController>(std::make_shared<const Robot>(Robot(p)),
                                                          makeCircle(CircleParams{}),
                                                          makeExactAllocator(TensionLimits{1.0, 1e9}), params);
  SimulationOptions opt;
  opt.accuracy = 1e-6;
  const auto r = SimbodyPlant(ctrl).simulate(opt);
  ASSERT_TRUE(r.completed) << r.failure;
  double lowest = 0, at = 0;
  for (const auto& row : r.samples)
    if (row.tension_N.minCoeff() < lowest) lowest = row.tension_N.minCoeff(), at = row.t_s;
  EXPECT_GE(lowest, -1e-9) << "a taut cable pushed with " << lowest << " N at t = " << at
                           << " s (tolerance -1e-9 N)";
  int slack = 0;
  for (const auto& e : r.events) slack += e.kind == CableEventKind::Slack;
  EXPECT_EQ(slack, 2) << "slack events";
}

/// The plants' agreement on the taut circle. Bound: relative accuracy 1e-9
/// on ~0.1 m positions gives local errors of ~1e-10 m; over the 400 samples
/// of 2 s they add up to at most ~1e-8 m, and tensions (multipliers vs eq. 4)
/// to ~1e-5 N; 1e-7 m and 1e-4 N leave a margin of ten over that bound.
/// Measured: 8e-12 m and 1.5e-8 N (the paper's triangle).
constexpr double kTautPosTol_m = 1e-7, kTautTensionTol_N = 1e-4;
void expectTautCircleAgreement(const testing::TautCircleRuns& runs, const char* robot) {
  std::printf("%s: simbody vs reduced: largest |dX| = %.3g m, largest |dT| = %.3g N\n", robot, runs.worst_dX_m,
              runs.worst_dT_N);
  EXPECT_LT(runs.worst_dX_m, kTautPosTol_m) << robot << ": largest position difference " << runs.worst_dX_m << " m";
  EXPECT_LT(runs.worst_dT_N, kTautTensionTol_N) << robot << ": largest tension difference " << runs.worst_dT_N << " N";
}

TEST(SimbodyPlant, AgreesWithTheReducedModelWhileEveryCableIsTaut) {
  // The high-fidelity regression (tests/taut_circle.hpp): every Simbody
  // tension stays above zero, so both plants integrate the same equations
  // (11) and differ only by integration error.
  expectTautCircleAgreement(testing::runTautCircle(paperTriangle()), "paper triangle");
}

// ------------------------------------------------------ the cable LCP

/// The unique split of the k cables into taut (T = A_FF^-1 a0_F >= 0) and
/// slack (w = A T - a0 >= 0) found by trying all 2^k of them.
Eigen::VectorXd enumerateSplits(const Eigen::MatrixXd& A, const Eigen::VectorXd& a0, double tol) {
  const int k = static_cast<int>(a0.size());
  for (unsigned mask = 0; mask < (1u << k); ++mask) {
    std::vector<int> F;
    for (int i = 0; i < k; ++i)
      if (mask & (1u << i)) F.push_back(i);
    Eigen::VectorXd T = Eigen::VectorXd::Zero(k);
    if (!F.empty()) {
      Eigen::MatrixXd AFF(F.size(), F.size());
      Eigen::VectorXd aF(F.size());
      for (size_t a = 0; a < F.size(); ++a) {
        aF[a] = a0[F[a]];
        for (size_t b = 0; b < F.size(); ++b) AFF(a, b) = A(F[a], F[b]);
      }
      const Eigen::VectorXd TF = AFF.ldlt().solve(aF);
      for (size_t a = 0; a < F.size(); ++a) T[F[a]] = TF[a];
    }
    const Eigen::VectorXd w = A * T - a0;
    bool ok = true;
    for (int i = 0; i < k && ok; ++i) ok = (mask & (1u << i)) ? T[i] >= -tol : w[i] >= -tol;
    if (ok) return T;
  }
  return {};
}

TEST(CableLcp, MatchesTheEnumerationOfSplits) {
  // Random positive definite A = G M^-1 G^T-like matrices (k = 1..10 cables)
  // and free accelerations a0 of both signs, from every first guess. The
  // solution is unique (A is a P-matrix), so pivoting and enumeration must
  // give the same tensions; 1e-9 N: both are one well-conditioned solve
  // (condition number < 1e3 here) of the same split.
  constexpr double kSameT_N = 1e-9;
  std::mt19937 rng(11);
  std::normal_distribution<double> z(0.0, 1.0);
  int maxIterations = 0, withBoth = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int k = 1 + trial % 10;
    Eigen::MatrixXd L(k, k + 2);
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k + 2; ++j) L(i, j) = z(rng);
    const Eigen::MatrixXd A = L * L.transpose() + 0.05 * Eigen::MatrixXd::Identity(k, k);
    Eigen::VectorXd a0(k);
    for (int i = 0; i < k; ++i) a0[i] = z(rng);
    const Eigen::VectorXd expected = enumerateSplits(A, a0, 1e-12);
    ASSERT_EQ(expected.size(), k) << "trial " << trial << ": the enumeration found no split";
    std::vector<bool> guess(k);
    for (int i = 0; i < k; ++i) guess[i] = (trial >> (i % 4)) & 1;
    const auto r = detail::solveCableLcp(A, a0, 1e-12, 1e-12, {}, guess);
    ASSERT_TRUE(r.solved) << "trial " << trial << " (k = " << k << ") did not terminate";
    EXPECT_LE((r.T - expected).cwiseAbs().maxCoeff(), kSameT_N)
        << "trial " << trial << ": expected T = " << expected.transpose() << ", found " << r.T.transpose();
    maxIterations = std::max(maxIterations, r.iterations);
    const auto taut = std::count(r.taut.begin(), r.taut.end(), true);
    if (taut > 0 && taut < k) ++withBoth;
  }
  std::printf("[ metrics  ] 400 LCPs: at most %d pivoting iterations, %d with taut and slack cables\n",
              maxIterations, withBoth);
  EXPECT_GT(withBoth, 150) << "premise: most cases must split into taut and slack cables";
}

TEST(CableLcp, ACableForcedSlackCarriesNoTension) {
  // Two cables that both pull (a0 > 0): forcing the first slack leaves the
  // second to take the acceleration alone, T_2 = a0_2 / A_22.
  Eigen::MatrixXd A(2, 2);
  A << 2.0, 0.5, 0.5, 1.0;
  const Eigen::Vector2d a0(1.0, 1.0);
  const auto r = detail::solveCableLcp(A, a0, 1e-12, 1e-12, {true, false});
  ASSERT_TRUE(r.solved);
  EXPECT_EQ(r.T[0], 0.0);
  EXPECT_NEAR(r.T[1], 1.0, 1e-15);
  EXPECT_FALSE(r.taut[0]);
}

TEST(SimbodyPlant, FortyCablesStayTautAndMatchTheReducedModel) {
  // A 40-gon (circumradius 0.5 m) tracing the slow taut circle: with 40
  // rigid unilateral cables the start and every event resolve through the
  // LCP (2^40 splits would never finish), every tension stays above zero
  // and the motion is the reduced model's. Tolerances as in
  // AgreesWithTheReducedModelWhileEveryCableIsTaut, over 1 s.
  constexpr int n = 40;
  RobotParams p;
  p.anchors_m = regularPolygonAnchors(n, 2 * 0.5 * std::sin(M_PI / n));
  p.pulleys.assign(n, Pulley{0.05, 0.0008, 0.01});
  const Robot robot(p);
  const auto ctrl = testing::tautCircleController(robot);
  SimulationOptions opt = testing::tautCircleOptions();
  opt.duration_s = 1.0;
  opt.sample_hz = 100;
  const auto start = std::chrono::steady_clock::now();
  const auto simbody = SimbodyPlant(ctrl).simulate(opt);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto reduced = ReducedPlant(ctrl).simulate(opt);
  ASSERT_TRUE(simbody.completed) << simbody.failure;
  ASSERT_TRUE(reduced.completed) << reduced.failure;
  EXPECT_TRUE(simbody.events.empty()) << simbody.events.size() << " events; the premise is that no cable slackens";
  ASSERT_EQ(simbody.samples.size(), reduced.samples.size());
  double worst = 0, minT = 1e9;
  for (size_t k = 0; k < simbody.samples.size(); ++k) {
    worst = std::max(worst, (simbody.samples[k].X - reduced.samples[k].X).norm());
    minT = std::min(minT, simbody.samples[k].tension_N.minCoeff());
  }
  std::printf("[ metrics  ] 40 cables: |dX| <= %.3g m, min tension %.3f N, Simbody run %.2f s wall\n", worst, minT,
              wall);
  EXPECT_GT(minT, 0.0) << "every tension must stay positive";
  EXPECT_LT(worst, 1e-7) << "expected the plants within 1e-7 m, found " << worst << " m";
}

// ------------------------------------------- pulleys left tangentially (exit)

/// The paper's triangle with tangent exits (drums of 0.05 m on the anchors,
/// every cable leaving clockwise: the robot keeps its 120 degree symmetry).
Robot tangentTriangle(Vec2 gravity = Vec2::Zero()) {
  RobotParams p = paperTriangle(gravity).params();
  for (Pulley& pulley : p.pulleys) pulley.exit = Exit::Tangent;
  return Robot(p);
}

TEST(SimbodyPlant, TangentExitsHoldAWeightWithTheStaticTensionsOfEquation5) {
  // S from the tangent directions: the cable set's path lengths (and so its
  // constraint forces) must pull along the robot's u_i, or the mass moves
  // and the multipliers differ. Tolerances of expectStaticHold.
  const Robot robot = tangentTriangle(Vec2(0, -9.81));
  const VecQ origin = robot.pose(Vec2::Zero());
  ASSERT_GT((robot.structureMatrix(origin) - paperTriangle().structureMatrix(origin)).norm(), 0.05)
      << "premise: the tangent directions differ from the centre ones";
  const auto result = expectStaticHold(robot, staticTensions(robot, Vec2(0, -9.81)));
  EXPECT_TRUE(result.events.empty());
}

TEST(SimbodyPlant, TangentExitsAgreeWithTheReducedModelWhileEveryCableIsTaut) {
  // AgreesWithTheReducedModelWhileEveryCableIsTaut with tangent exits, and
  // its tolerances (the same integration error budget): the Simbody cables'
  // path lengths l + r phi and the robot's L_i must be the same function of
  // X, with the same zero (beta = 0 at X = 0), for the plants to agree.
  const auto runs = testing::runTautCircle(tangentTriangle());
  expectTautCircleAgreement(runs, "tangent exits");
  // And the exits matter: the centre-exit robot's run differs by far more.
  const auto centre = testing::runTautCircle(paperTriangle());
  double apart = 0;
  for (size_t k = 0; k < std::min(centre.reduced.samples.size(), runs.reduced.samples.size()); ++k)
    apart = std::max(apart, (centre.reduced.samples[k].tension_N - runs.reduced.samples[k].tension_N).cwiseAbs().maxCoeff());
  EXPECT_GT(apart, 100 * kTautTensionTol_N) << "the tangent exits changed the tensions by only " << apart << " N";
}

TEST(SimbodyPlant, ATangentExitPlatformAgreesWithTheReducedModelWhileEveryCableIsTaut) {
  // A 0.3 m x 0.2 m platform in a 2 m x 1.5 m frame (four parallel cables,
  // drums of 0.05 m, wraps alternating, so mirror-symmetric), on the slow
  // taut circle of tests/taut_circle.hpp holding theta_R = 0 (the parallel
  // pattern has little moment to turn with: theta only wanders, by ~1.6
  // mrad, under the circle's forces), run on
  // both plants: the tolerances of AgreesWithTheReducedModelWhileEveryCableIsTaut
  // on X and the tensions, and on theta the same 1e-7 (rad; the platform's
  // reach is 0.18 m, so 1e-7 rad moves an attachment by 2e-8 m).
  RobotParams p;
  p.anchors_m = {{-1.0, -0.75}, {1.0, -0.75}, {1.0, 0.75}, {-1.0, 0.75}};
  p.platform = PlatformParams{0.05, {{-0.15, -0.1}, {0.15, -0.1}, {0.15, 0.1}, {-0.15, 0.1}}};
  p.pulleys.assign(4, Pulley{0.05, 0.0008, 0.01});
  for (std::size_t i = 0; i < 4; ++i) {
    p.pulleys[i].exit = Exit::Tangent;
    p.pulleys[i].wrap = i % 2 ? Wrap::Ccw : Wrap::Cw;
  }
  p.mass_kg = 2.0;
  const auto robot = std::make_shared<const Robot>(p);
  CircleParams cp;
  cp.radius_m = 0.1;
  cp.period_s = 2.0;
  cp.profile = CircleProfile::Smooth;
  const OrientationParams o;  // constant, theta_R = 0
  ControllerParams gains;
  gains.kp_axes = {2000, 2000, 60};
  gains.kd_axes = {60, 60, 2};
  const auto ctrl = std::make_shared<CartesianController>(robot, withOrientation(makeCircle(cp), o),
                                                          makeExactAllocator(TensionLimits{5.0, 1e9}), gains);
  const auto opt = testing::tautCircleOptions();
  const auto simbody = SimbodyPlant(ctrl).simulate(opt);
  const auto reduced = ReducedPlant(ctrl).simulate(opt);
  ASSERT_TRUE(simbody.completed) << simbody.failure;
  ASSERT_TRUE(reduced.completed) << reduced.failure;
  EXPECT_TRUE(simbody.events.empty()) << simbody.events.size() << " events; the premise is that no cable slackens";
  ASSERT_EQ(simbody.samples.size(), reduced.samples.size());
  double dX = 0, dTheta = 0, dT = 0, minT = 1e9, turned = 0;
  for (size_t k = 0; k < simbody.samples.size(); ++k) {
    const auto &a = simbody.samples[k], &b = reduced.samples[k];
    dX = std::max(dX, (a.X - b.X).norm());
    dTheta = std::max(dTheta, std::abs(a.theta_rad - b.theta_rad));
    dT = std::max(dT, (a.tension_N - b.tension_N).cwiseAbs().maxCoeff());
    minT = std::min(minT, a.tension_N.minCoeff());
    turned = std::max(turned, std::abs(a.theta_rad));
  }
  std::printf("tangent-exit platform, simbody vs reduced: |dX| <= %.3g m, |dtheta| <= %.3g rad, |dT| <= %.3g N, "
              "min tension %.3f N\n", dX, dTheta, dT, minT);
  EXPECT_GT(minT, 0.0) << "every tension must stay positive";
  EXPECT_GT(turned, 1e-4) << "premise: the platform turns (by ~1.6 mrad), found " << turned << " rad";
  EXPECT_LT(dX, kTautPosTol_m) << "expected the plants within 1e-7 m, found " << dX << " m";
  EXPECT_LT(dTheta, 1e-7) << "expected the plants within 1e-7 rad, found " << dTheta << " rad";
  EXPECT_LT(dT, kTautTensionTol_N) << "expected the tensions within 1e-4 N, found " << dT << " N";
}

}  // namespace
}  // namespace cddr
