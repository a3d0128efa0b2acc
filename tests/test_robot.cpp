// Kinematics and dynamics terms of cddr::Robot against the paper's
// equations and against finite differences.
#include "cddr/robot.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace cddr {
namespace {

Robot paperRobot(int n) {
  RobotParams p;
  p.anchors_m = regularPolygonAnchors(n, n == 3 ? 1.0 : 0.6580);  // paper Sec. 5
  p.pulleys.assign(n, Pulley{0.05, 0.0008, 0.01});
  p.mass_kg = 1.0;
  return Robot(p);
}

// A random point well inside the base polygon (inside the circle of radius
// 0.25 m, the paper's circle is 0.2165 m).
Vec2 randomPoint(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.17, 0.17);
  return Vec2(u(rng), u(rng));
}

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
      const Vec2 back = robot.forwardKinematics(robot.lengthsFromAngles(robot.pulleyAngles(X)));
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
    VecN L = robot.cableLengths(X);
    for (int i = 0; i < L.size(); ++i) L[i] += noise(rng);
    const Vec2 est = robot.forwardKinematics(L);
    const Vec2 grad = robot.unitVectors(est).transpose() * (robot.cableLengths(est) - L);
    ASSERT_LT(grad.norm(), kGradTol) << "gradient " << grad.transpose();
  }
}

TEST(Kinematics, PulleyAnglesFollowEquation7) {
  const Robot robot = paperRobot(3);
  // beta = 0 at the origin, by definition.
  EXPECT_LT(robot.pulleyAngles(Vec2::Zero()).norm(), 1e-15);
  // Moving towards anchor 1 shortens cable 1: beta_1 > 0 (positive beta shortens).
  const Vec2 towards = 0.1 * robot.params().anchors_m[0].normalized();
  const VecN beta = robot.pulleyAngles(towards);
  EXPECT_NEAR(beta[0], 0.1 / 0.05, 1e-12) << "cable 1 shortens by 0.1 m on a 0.05 m pulley";
}

TEST(Kinematics, JacobianAndItsRateMatchFiniteDifferences) {
  // Central differences with h = 1e-6: truncation O(h^2 beta''') ~ 1e-10
  // and round-off O(eps beta / h) ~ 1e-9 relative to entries of order 20 rad/m.
  constexpr double h = 1e-6;
  constexpr double kTol = 1e-7;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> v(-3, 3);
  for (int n : {3, 4}) {
    const Robot robot = paperRobot(n);
    for (int trial = 0; trial < 50; ++trial) {
      const Vec2 X = randomPoint(rng), Xd(v(rng), v(rng));
      const MatN2 D = robot.dBetadX(X);
      for (int j = 0; j < 2; ++j) {
        const Vec2 e = Vec2::Unit(j) * h;
        const VecN fd = (robot.pulleyAngles(X + e) - robot.pulleyAngles(X - e)) / (2 * h);
        ASSERT_LT((D.col(j) - fd).norm(), kTol) << "dbeta/dX column " << j << "\nanalytic " << D.col(j).transpose()
                                                << "\nfinite difference " << fd.transpose();
      }
      const MatN2 Ddot = robot.dBetadXDot(X, Xd);
      const MatN2 fdDot = (robot.dBetadX(X + h * Xd) - robot.dBetadX(X - h * Xd)) / (2 * h);
      ASSERT_LT((Ddot - fdDot).norm(), kTol * 10) << "d/dt dbeta/dX\nanalytic\n" << Ddot << "\nfd\n" << fdDot;
    }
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
      auto path = [&](double t) { return Vec2(X + Xd * t + 0.5 * Xdd * t * t); };
      const VecN bp = robot.pulleyAngles(path(h)), b0 = robot.pulleyAngles(path(0)), bm = robot.pulleyAngles(path(-h));
      const VecN betad = (bp - bm) / (2 * h);
      const VecN betadd = (bp - 2 * b0 + bm) / (h * h);
      const Mat2N S = robot.structureMatrix(X);
      const VecN T = S.transpose() * (S * S.transpose()).ldlt().solve(robot.params().mass_kg * Xdd);
      const VecN tau = robot.inertias().cwiseProduct(betadd) + robot.dampings().cwiseProduct(betad) +
                       robot.radii().cwiseProduct(T);
      const Vec2 lhs = robot.massMatrix(X) * Xdd + robot.nonlinearForce(X, Xd);
      const Vec2 rhs = S * tau.cwiseQuotient(robot.radii());
      ASSERT_LT((lhs - rhs).norm(), kTol_N) << "n = " << n << "\nM Xdd + N = " << lhs.transpose()
                                            << "\nS R^-1 tau = " << rhs.transpose();
    }
  }
}

TEST(Dynamics, EqualRadiiMassMatrixIsEquation11aOverR) {
  // eq. (11a): M_eq = r m + S J dbeta/dX; ours is divided by r.
  const Robot robot = paperRobot(3);
  const Vec2 X(0.1, -0.05);
  const double r = 0.05;
  const Mat2 Meq = r * robot.params().mass_kg * Mat2::Identity() +
                   robot.structureMatrix(X) * robot.inertias().asDiagonal() * robot.dBetadX(X);
  EXPECT_LT((Meq - r * robot.massMatrix(X)).norm(), 1e-14);
  // At the centre of the regular triangle, S S^T = (3/2) I, so
  // M = m + (J / r^2)(3/2) = 1 + 0.32 * 1.5 = 1.48 kg on the diagonal.
  const Mat2 M0 = robot.massMatrix(Vec2::Zero());
  EXPECT_NEAR(M0(0, 0), 1.48, 1e-12);
  EXPECT_NEAR(M0(1, 1), 1.48, 1e-12);
  EXPECT_NEAR(M0(0, 1), 0.0, 1e-12);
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
