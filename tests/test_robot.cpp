// Kinematics and dynamics terms of cddr::Robot's point mass against the
// paper's equations and against finite differences, through the pose API
// (q = X, v = Xd).
#include "robot_test_support.hpp"

namespace cddr {
namespace {

using namespace cddr::robot_test;

TEST(RegularPolygon, TriangleAndSquareMatchThePaperLayout) {
  // Round-off of sin/cos at these angles is a few ulp of 1.
  constexpr double kTol = 1e-12;
  const double L = 1.0;
  const auto tri = regularPolygonAnchors(3, L);
  const Vec2 expectedTri[3] = {{-L / 2, -L / (2 * std::sqrt(3.0))},
                               {L / 2, -L / (2 * std::sqrt(3.0))},
                               {0, L / std::sqrt(3.0)}};
  for (int i = 0; i < 3; ++i)
    EXPECT_LT((tri[i] - expectedTri[i]).norm(), kTol) << "vertex " << i << ": found " << tri[i].transpose()
                                                      << ", expected " << expectedTri[i].transpose();
  const auto sq = regularPolygonAnchors(4, 0.658);
  const Vec2 expectedSq[4] = {{-0.329, -0.329}, {0.329, -0.329}, {0.329, 0.329}, {-0.329, 0.329}};
  for (int i = 0; i < 4; ++i)
    EXPECT_LT((sq[i] - expectedSq[i]).norm(), kTol) << "vertex " << i << ": found " << sq[i].transpose();
}

TEST(Kinematics, InverseThenForwardKinematicsRoundTrip) {
  // Gauss-Newton converges quadratically from the exact linear solution;
  // what is left is round-off of lengths ~0.5 m.
  constexpr double kTol_m = 1e-12;
  std::mt19937 rng(1);
  for (int n : {3, 4, 5, 8}) {
    const Robot robot = paperRobot(n);
    for (int trial = 0; trial < 200; ++trial) {
      const Vec2 X = randomPoint(rng);
      const Vec2 back = forwardKinematics(robot, robot.lengthsFromAngles(robot.pulleyAngles(robot.pose(X))));
      ASSERT_LT((back - X).norm(), kTol_m) << "n = " << n << ", X = " << X.transpose() << ", found "
                                           << back.transpose();
    }
  }
}

TEST(Kinematics, ForwardKinematicsIsLeastSquaresForInconsistentLengths) {
  // With perturbed lengths the estimate must make the gradient of
  // sum (|X - A_i| - L_i)^2 vanish (first-order optimality).
  constexpr double kGradTol = 1e-12;  // m, round-off level
  std::mt19937 rng(2);
  std::normal_distribution<double> noise(0.0, 1e-3);
  const Robot robot = paperRobot(4);
  for (int trial = 0; trial < 100; ++trial) {
    const Vec2 X = randomPoint(rng);
    VecN L = robot.cableLengths(robot.pose(X));
    for (int i = 0; i < L.size(); ++i) L[i] += noise(rng);
    const VecQ est = robot.pose(forwardKinematics(robot, L));
    const VecD grad = robot.lengthJacobian(est).transpose() * (robot.cableLengths(est) - L);
    ASSERT_LT(grad.norm(), kGradTol) << "gradient " << grad.transpose();
    // The estimate reports the rms of those length errors: two sums of the
    // same squares, round-off of ~1e-3 m.
    const double rms = std::sqrt((robot.cableLengths(est) - L).squaredNorm() / L.size());
    EXPECT_NEAR(robot.estimatePose(L, est).residual_m, rms, 1e-15);
  }
}

TEST(Kinematics, PulleyAnglesFollowEquation7) {
  const Robot robot = paperRobot(3);
  // beta = 0 at the origin, by definition.
  EXPECT_LT(robot.pulleyAngles(robot.pose(Vec2::Zero())).norm(), 1e-15);
  // Moving towards anchor 1 shortens cable 1: beta_1 > 0 (positive beta shortens).
  const Vec2 towards = 0.1 * robot.params().anchors_m[0].normalized();
  const VecN beta = robot.pulleyAngles(robot.pose(towards));
  EXPECT_NEAR(beta[0], 0.1 / 0.05, 1e-12) << "cable 1 shortens by 0.1 m on a 0.05 m pulley";
}


TEST(Kinematics, JacobianAndItsRateMatchFiniteDifferences) {
  // dL/dq (rows u_i^T), dbeta/dq (eq. 9) and their rates, by the check of
  // jacobian_checks.hpp.
  std::mt19937 rng(3);
  for (int n : {3, 4}) {
    const Robot robot = paperRobot(n);
    cddr_test::expectJacobiansMatchFiniteDifferences(robot, rng, 50,
                                                     [&](std::mt19937& g) { return randomState(robot, g); });
  }
}

TEST(Kinematics, StructureMatrixIsMinusTheUnitVectors) {
  // eq. (6): column i of S is -u_i = (A_i - X) / |A_i - X|, and S = -(dL/dq)^T;
  // the same arithmetic to round-off, 1e-15 on unit vectors.
  constexpr double kTol = 1e-15;
  const Robot robot = paperRobot(4);
  std::mt19937 rng(30);
  for (int trial = 0; trial < 20; ++trial) {
    const Vec2 X = randomPoint(rng);
    const MatDN S = robot.structureMatrix(robot.pose(X));
    ASSERT_EQ(S.rows(), 2);
    EXPECT_LT((S + robot.lengthJacobian(robot.pose(X)).transpose()).norm(), kTol);
    for (int i = 0; i < 4; ++i)
      EXPECT_LT((S.col(i) - (robot.params().anchors_m[i] - X).normalized()).norm(), kTol) << "cable " << i + 1;
  }
}

TEST(Robot, PosesAndDofVectorsHaveThePointMassSizesAndWrongSizesAreRefused) {
  const Robot robot = paperRobot(3);
  EXPECT_EQ(robot.dofs(), 2);
  EXPECT_EQ(robot.poseSize(), 2);
  EXPECT_EQ(robot.pose(Vec2(0.1, -0.2), 0.7), VecQ(Vec2(0.1, -0.2))) << "the point mass has no theta";
  EXPECT_EQ(robot.dofVector(Vec2(3, 4), 5), VecD(Vec2(3, 4)));
  EXPECT_EQ(robot.rigidInertia(), VecD(Vec2(1.0, 1.0)));
  VecQ three(3);
  three << 0.1, 0.0, 0.2;
  try {
    robot.cableLengths(three);
    FAIL() << "a pose of 3 coordinates accepted by a point mass";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cableLengths was given a pose of 3 coordinates; this robot's poses have 2"),
              std::string::npos)
        << e.what();
  }
  try {
    robot.acceleration(robot.pose(Vec2::Zero()), VecD(three), robot.dofVector(Vec2::Zero()));
    FAIL() << "a velocity of 3 coordinates accepted by a point mass";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("acceleration was given a velocity of 3 coordinates; this robot has 2 "
                                         "degrees of freedom"),
              std::string::npos)
        << e.what();
  }
}

TEST(Dynamics, MassMatrixAndNonlinearTermsReproduceTheComponentModels) {
  // Independent check of eq. (11): build the motion X(t) = X + Xd t + Xdd t^2/2,
  // take betad and betadd by finite differences of eq. (7) alone, choose
  // tensions with S T = m Xdd (eq. 1 and 5), motor torques from the pulley
  // equation (2), tau = J betadd + C betad + R T; then eq. (11') must hold:
  // M Xdd + N = S R^-1 tau. FD step 3e-5 s: truncation (h^2/12) beta'''' with
  // beta'''' up to ~2e5 rad/s^4 gives ~2e-5 rad/s^2 on betadd, round-off
  // eps |beta| / h^2 ~ 3e-6 rad/s^2; through J / r = 0.016 kg m that is
  // below 1e-6 N, checked at 1e-5 N (forces are up to ~100 N).
  constexpr double h = 3e-5;
  constexpr double kTol_N = 1e-5;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> v(-3, 3), a(-40, 40);
  for (int n : {3, 4}) {
    const Robot robot = paperRobot(n);
    for (int trial = 0; trial < 50; ++trial) {
      const Vec2 X = randomPoint(rng), Xd(v(rng), v(rng)), Xdd(a(rng), a(rng));
      auto path = [&](double t) { return robot.pose(X + Xd * t + 0.5 * Xdd * t * t); };
      const VecN bp = robot.pulleyAngles(path(h)), b0 = robot.pulleyAngles(path(0)), bm = robot.pulleyAngles(path(-h));
      const VecN betad = (bp - bm) / (2 * h);
      const VecN betadd = (bp - 2 * b0 + bm) / (h * h);
      const VecQ q = robot.pose(X);
      const MatDN S = robot.structureMatrix(q);
      const VecN T = S.transpose() * (S * S.transpose()).ldlt().solve(robot.params().mass_kg * Xdd);
      const VecN tau = robot.inertias().cwiseProduct(betadd) + robot.dampings().cwiseProduct(betad) +
                       robot.radii().cwiseProduct(T);
      const VecD lhs = robot.massMatrix(q) * Xdd + robot.nonlinearForce(q, robot.dofVector(Xd));
      const VecD rhs = S * tau.cwiseQuotient(robot.radii());
      ASSERT_LT((lhs - rhs).norm(), kTol_N) << "n = " << n << "\nM Xdd + N = " << lhs.transpose()
                                            << "\nS R^-1 tau = " << rhs.transpose();
    }
  }
}

TEST(Dynamics, EqualRadiiMassMatrixIsEquation11aOverR) {
  // eq. (11a): M_eq = r m + S J dbeta/dX; ours is divided by r.
  const Robot robot = paperRobot(3);
  const VecQ q = robot.pose(Vec2(0.1, -0.05));
  const double r = 0.05;
  const MatD Meq = r * robot.params().mass_kg * Mat2::Identity() +
                   robot.structureMatrix(q) * robot.inertias().asDiagonal() * robot.dBetadq(q);
  EXPECT_LT((Meq - r * robot.massMatrix(q)).norm(), 1e-14);
  // At the centre of the regular triangle, S S^T = (3/2) I, so
  // M = m + (J / r^2)(3/2) = 1 + 0.32 * 1.5 = 1.48 kg on the diagonal.
  const MatD M0 = robot.massMatrix(robot.pose(Vec2::Zero()));
  ASSERT_EQ(M0.rows(), 2);
  ASSERT_EQ(M0.cols(), 2);
  EXPECT_NEAR(M0(0, 0), 1.48, 1e-12);
  EXPECT_NEAR(M0(1, 1), 1.48, 1e-12);
  EXPECT_NEAR(M0(0, 1), 0.0, 1e-12);
}

/// The paper's robot with what eq. (11') can carry beyond the paper: gravity,
/// an environment force and Coulomb friction at every pulley.
Robot loadedRobot(int n) {
  RobotParams p = paperRobot(n).params();
  p.gravity_mps2 = Vec2(0.5, -9.81);
  p.external_force_N = Vec2(3.0, -4.0);
  for (Pulley& pulley : p.pulleys) pulley.coulomb_Nm = 0.02, pulley.coulomb_speed_radps = 0.5;
  return Robot(p);
}

TEST(Dynamics, KnownWrenchIsWeightPlusEnvironmentForce) {
  // m g + F_ext; m = 1 kg: (0.5 + 3, -9.81 - 4) N to round-off.
  const Robot robot = loadedRobot(3);
  ASSERT_EQ(robot.knownWrench().size(), 2);
  EXPECT_LT((robot.knownWrench() - Vec2(3.5, -13.81)).norm(), 1e-14) << robot.knownWrench().transpose();
  EXPECT_EQ(paperRobot(3).knownWrench(), VecD(Vec2::Zero())) << "the paper has neither";
}


TEST(Dynamics, TensionsFromTorquesAndTorquesFromTensionsRoundTrip) {
  // eq. (4), T = R^-1 (tau + tau_f - J betadd - C betad), and its inverse
  // tau = R T + J betadd + C betad - tau_f, with and without friction, for
  // tensions of either sign. The two differ only by the order of rounding:
  // kTol_N = 1e-12 N, a few ulp of the pulley torques (~0.1-10 N m) over r.
  constexpr double kTol_N = 1e-12;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> tension(-5, 60), rate(-40, 40), accel(-800, 800);
  for (const Robot& robot : {paperRobot(4), loadedRobot(4)}) {
    const int n = robot.numCables();
    for (int trial = 0; trial < 100; ++trial) {
      VecN T(n), betad(n), betadd(n);
      for (int i = 0; i < n; ++i) T[i] = tension(rng), betad[i] = rate(rng), betadd[i] = accel(rng);
      const VecN tau = robot.torquesFromTensions(T, betad, betadd);
      const VecN back = robot.tensionsFromTorques(tau, betad, betadd);
      ASSERT_LT((back - T).cwiseAbs().maxCoeff(), kTol_N)
          << "friction " << robot.hasFriction() << "\nT = " << T.transpose() << "\nback = " << back.transpose();
      // The torque that moves the unloaded pulleys leaves no tension.
      const VecN zero = robot.tensionsFromTorques(robot.pulleyTorques(betad, betadd), betad, betadd);
      ASSERT_LT(zero.cwiseAbs().maxCoeff(), kTol_N) << zero.transpose();
    }
  }
}

/// A random state q = X (m), v = Xd (up to 3 m/s per axis) and motor torques
/// tau in [0, 3] N m (the paper's runs stay below 3.4 N m) for `robot`.
struct DrivenState {
  VecQ q;
  VecD v;
  VecN tau;
};
DrivenState randomDrivenState(const Robot& robot, std::mt19937& rng) {
  std::uniform_real_distribution<double> v(-3, 3), torque(0.0, 3.0);
  const int n = robot.numCables();
  DrivenState s{robot.pose(randomPoint(rng)), VecD(), VecN(n)};
  s.v = robot.dofVector(Vec2(v(rng), v(rng)));
  for (int i = 0; i < n; ++i) s.tau[i] = torque(rng);
  return s;
}

TEST(Dynamics, AccelerationOfEquation11MovesTheComponentModelsConsistently) {
  // Forward, with gravity, an environment force and friction: for motor
  // torques tau, Xdd from eq. (11') solved; along that motion the pulleys
  // turn as eq. (7) says (finite differences), eq. (4) gives the tensions
  // they leave, and the point mass (eq. 1 and 5) must then have
  // m Xdd = S T + m g + F_ext. FD step and error budget of
  // MassMatrixAndNonlinearTermsReproduceTheComponentModels: betadd to
  // ~5e-5 rad/s^2 at these accelerations (up to ~100 m/s^2), through J / r =
  // 0.016 kg m below 1e-6 N per cable, checked at kTol_N = 1e-5 N.
  constexpr double h = 3e-5;
  constexpr double kTol_N = 1e-5;
  std::mt19937 rng(6);
  for (int n : {3, 4}) {
    const Robot robot = loadedRobot(n);
    for (int trial = 0; trial < 50; ++trial) {
      const auto [q, v, tau] = randomDrivenState(robot, rng);
      const VecD Xdd = robot.accelerationFromTorques(q, v, tau);
      const PulleyMotion fd = finiteDifferencePulleyMotion(robot, q, v, Xdd, h);
      const VecN T = robot.tensionsFromTorques(tau, fd.betad, fd.betadd);
      const VecD residual = robot.structureMatrix(q) * T + robot.knownWrench() - robot.params().mass_kg * Xdd;
      ASSERT_LT(residual.norm(), kTol_N) << "n = " << n << ", Xdd = " << Xdd.transpose() << " m/s^2, T = "
                                         << T.transpose() << " N: S T + m g + F_ext - m Xdd = " << residual.transpose();
      // The torque form is the force form with F = S R^-1 tau (to round-off).
      const VecD viaForce = robot.acceleration(q, v, robot.structureMatrix(q) * tau.cwiseQuotient(robot.radii()));
      ASSERT_LT((viaForce - Xdd).norm(), 1e-12 * Xdd.norm()) << viaForce.transpose() << " vs " << Xdd.transpose();
    }
  }
}

TEST(Dynamics, AccelerationBalancesThePower) {
  // Energy, exactly (no finite differences): with Xdd from eq. (11') and
  // betad, betadd from eq. (8), the rate of kinetic energy of mass and
  // pulleys, m Xd.Xdd + betad.J betadd, equals the power of the motors, the
  // damping, the friction and the known forces,
  //   tau.betad - betad.C betad + tau_f.betad + (m g + F_ext).Xd,
  // since the cables' power on the mass (Xd.S T) and on the pulleys
  // (-betad.R T) cancel. Round-off only: kRelTol = 1e-11 of the largest term.
  constexpr double kRelTol = 1e-11;
  std::mt19937 rng(7);
  for (int n : {3, 4, 5}) {
    const Robot robot = loadedRobot(n);
    for (int trial = 0; trial < 50; ++trial) {
      const auto [q, Xd, tau] = randomDrivenState(robot, rng);
      const VecD Xdd = robot.accelerationFromTorques(q, Xd, tau);
      const VecN betad = robot.dBetadq(q) * Xd;
      const VecN betadd = robot.dBetadqDot(q, Xd) * Xd + robot.dBetadq(q) * Xdd;
      const double kinetic = robot.params().mass_kg * Xd.dot(Xdd) + betad.dot(robot.inertias().cwiseProduct(betadd));
      const double motors = tau.dot(betad), damping = -betad.dot(robot.dampings().cwiseProduct(betad));
      const double friction = robot.frictionTorques(betad).dot(betad), known = robot.knownWrench().dot(Xd);
      const double scale = std::max({std::abs(kinetic), std::abs(motors), std::abs(damping), std::abs(known)});
      ASSERT_LT(std::abs(kinetic - (motors + damping + friction + known)), kRelTol * scale)
          << "n = " << n << ": dKE/dt = " << kinetic << " W, motors " << motors << ", damping " << damping
          << ", friction " << friction << ", known forces " << known << " W";
    }
  }
}

TEST(Robot, RejectsNonPhysicalParametersNamingThem) {
  RobotParams p;
  p.anchors_m = regularPolygonAnchors(3, 1.0);
  p.pulleys.assign(3, Pulley{});
  p.mass_kg = -1;
  try {
    Robot r(p);
    FAIL() << "negative mass accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mass = -1"), std::string::npos) << e.what();
  }
  p.mass_kg = 1;
  p.pulleys[1].radius_m = 0;
  EXPECT_THROW(Robot{p}, std::invalid_argument);
  p.pulleys[1].radius_m = 0.05;
  std::swap(p.anchors_m[0], p.anchors_m[1]);  // clockwise
  EXPECT_THROW(Robot{p}, std::invalid_argument);
}

TEST(Robot, InsideTestUsesEdgeDistance) {
  const Robot robot = paperRobot(3);
  // Inradius of the unit triangle: 1 / (2 sqrt 3) = 0.2887 m.
  EXPECT_TRUE(robot.isInside(Vec2(0, 0), 0.288));
  EXPECT_FALSE(robot.isInside(Vec2(0, 0), 0.289));
  EXPECT_FALSE(robot.isInside(Vec2(0, -0.3)));
}

}  // namespace
}  // namespace cddr

namespace cddr {
namespace {

TEST(Geometry, ConvexPolygonCheckNamesWhatIsWrong) {
  using P = PolygonCheck::Problem;
  const std::vector<Vec2> square = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  EXPECT_TRUE(checkConvexPolygon(square).ok());
  // A pulley in the middle of a side: three consecutive collinear vertices
  // are a convex polygon (the loader documents it).

  EXPECT_TRUE(checkConvexPolygon({{-1, -1}, {0, -1}, {1, -1}, {1, 1}, {-1, 1}}).ok());
  EXPECT_EQ(checkConvexPolygon({{-1, -1}, {-1, 1}, {1, 1}, {1, -1}}).problem, P::Clockwise);
  const auto dent = checkConvexPolygon({{-1, -1}, {1, -1}, {0, -0.5}, {1, 1}, {-1, 1}});
  EXPECT_EQ(dent.problem, P::NotConvex);
  EXPECT_EQ(dent.vertex, 2) << "the boundary turns clockwise at the dent";
  const auto twice = checkConvexPolygon({{-1, -1}, {-1, -1}, {1, 1}, {-1, 1}});
  EXPECT_EQ(twice.problem, P::Coincident);
  EXPECT_EQ(twice.vertex, 1);
  EXPECT_EQ(twice.other, 0);
  EXPECT_EQ(checkConvexPolygon({{0, 0}, {1, 1}, {2, 2}}).problem, P::Collinear);
  // A pentagram: every turn counter-clockwise, twice around.
  std::vector<Vec2> star;
  for (int k = 0; k < 5; ++k) star.emplace_back(std::cos(4 * M_PI * k / 5), std::sin(4 * M_PI * k / 5));
  const auto s = checkConvexPolygon(star);
  EXPECT_EQ(s.problem, P::SelfIntersecting);
  EXPECT_EQ(s.windings, 2);
}

TEST(Geometry, ARobotWithAPulleyMidSideIsBuilt) {
  RobotParams p;
  p.anchors_m = {{-0.5, -0.5}, {0, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}};
  p.pulleys.assign(5, Pulley{});
  EXPECT_NO_THROW(Robot{p});
  p.anchors_m = {{-0.5, -0.5}, {0.5, -0.5}, {0, -0.25}, {0.5, 0.5}, {-0.5, 0.5}};
  EXPECT_THROW(Robot{p}, std::invalid_argument) << "a dent is not convex";
}

TEST(Geometry, RegularPolygonHasExactZerosAndItsInsideDistanceIsTheInradius) {
  const auto A = regularPolygonAnchors(3, 1.0);
  EXPECT_EQ(A[2].x(), 0.0) << "the top vertex sits exactly on the y axis";
  int edge = -1;
  // At the centroid every edge is at the inradius 1 / (2 sqrt 3); round-off only.
  EXPECT_NEAR(insideDistance(A, Vec2::Zero(), &edge), 1 / (2 * std::sqrt(3.0)), 1e-15);
  EXPECT_NEAR(insideDistance(A, Vec2(0, -0.4), &edge), -(0.4 - 1 / (2 * std::sqrt(3.0))), 1e-15);
  EXPECT_EQ(edge, 0) << "below the bottom edge (anchor 1 to anchor 2)";
}

}  // namespace
}  // namespace cddr
