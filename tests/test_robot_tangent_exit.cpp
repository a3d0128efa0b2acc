// The robot's kinematics and dynamics terms with cables that leave their
// pulleys tangentially (Exit::Tangent), against the geometric construction,
// finite differences and the component models.
#include "robot_test_support.hpp"

namespace {
using namespace cddr::robot_test;
}  // namespace

// ------------------------------------------- pulleys left tangentially (exit)

namespace cddr {
namespace {

/// The paper's robot with tangent exits: drums of the paper's radius 0.05 m
/// centred on the anchors, every cable leaving on the `wrap` side, or the
/// wraps alternating Cw, Ccw, ... (`alternate`).
Robot tangentRobot(int n, Wrap wrap, bool alternate = false) {
  RobotParams p = paperRobot(n).params();
  for (int i = 0; i < n; ++i) {
    p.pulleys[i].exit = Exit::Tangent;
    p.pulleys[i].wrap = alternate ? (i % 2 ? Wrap::Ccw : Wrap::Cw) : wrap;
  }
  return Robot(p);
}

std::vector<Robot> tangentRobots() {
  return {tangentRobot(3, Wrap::Cw), tangentRobot(3, Wrap::Ccw), tangentRobot(4, Wrap::Cw, true)};
}

double crossZ(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Cable i leaving the drum (centre C, radius r) for P, built from plane
/// geometry alone: the two tangent points of P are at the angles
/// angle(P - C) +- acos(r / |P - C|) on the drum; the wrap picks the one
/// where the cable runs counter-clockwise round the drum (Ccw,
/// (E - C) x (P - E) > 0) or clockwise. phi is the angle, turned in the
/// wrap sense, from the drum's fixed point Q (towards the origin, turned by
/// a quarter turn in the wrap sense) to E, in [0, 2 pi).
struct Construction {
  Vec2 E;
  double phi_rad;
};
Construction construct(const Vec2& C, double r, Wrap wrap, const Vec2& P) {
  const Vec2 D = P - C;
  const double toP = std::atan2(D.y(), D.x()), alpha = std::acos(r / D.norm());
  const double sense = wrap == Wrap::Ccw ? 1.0 : -1.0;
  Construction c{};
  for (double angle : {toP + alpha, toP - alpha}) {
    const Vec2 E = C + r * Vec2(std::cos(angle), std::sin(angle));
    if (sense * crossZ(E - C, P - E) > 0) c.E = E;
  }
  const double towardsOrigin = std::atan2(-C.y(), -C.x());
  const double q = towardsOrigin + sense * M_PI / 2;
  const double e = std::atan2(c.E.y() - C.y(), c.E.x() - C.x());
  c.phi_rad = std::fmod(sense * (e - q) + 8 * M_PI, 2 * M_PI);
  return c;
}

TEST(TangentExit, LengthsDirectionsAndAnglesAreTheGeometricConstruction) {
  // L_i = |P - E_i| + r phi_i, u_i = (P - E_i) / |P - E_i| from the
  // construction, and beta_i = (L0_i - L_i) / r with L0_i the same at X = 0.
  // phi is defined up to whole turns (the robot's lies in (0, 5 pi / 2)):
  // it is compared modulo 2 pi, and the change of phi from X = 0, below a
  // quarter turn here, is taken in (-pi, pi]. Two constructions of lengths
  // ~0.6 m and angles ~3 rad: round-off, 1e-13.
  constexpr double kTol = 1e-13;
  std::mt19937 rng(21);
  for (const Robot& robot : tangentRobots()) {
    const int n = robot.numCables();
    const auto& A = robot.params().anchors_m;
    for (int trial = 0; trial < 50; ++trial) {
      const Vec2 X = randomPoint(rng);
      const VecN L = robot.cableLengths(robot.pose(X)), beta = robot.pulleyAngles(robot.pose(X));
      const MatND U = robot.lengthJacobian(robot.pose(X));
      for (int i = 0; i < n; ++i) {
        const double r = robot.radii()[i];
        const Wrap wrap = robot.params().pulleys[i].wrap;
        const Construction c = construct(A[i], r, wrap, X), c0 = construct(A[i], r, wrap, Vec2::Zero());
        const double l = (X - c.E).norm();
        const double phi = (L[i] - l) / r;
        EXPECT_NEAR(std::remainder(phi - c.phi_rad, 2 * M_PI), 0.0, kTol)
            << "cable " << i + 1 << " at X = " << X.transpose() << ": (L - l) / r = " << phi
            << " rad, the construction's phi = " << c.phi_rad << " rad";
        EXPECT_LT((U.row(i).transpose() - (X - c.E) / l).norm(), kTol) << "cable " << i + 1;
        const double turned = std::remainder(c.phi_rad - c0.phi_rad, 2 * M_PI);
        const double expectedBeta = ((c0.E.norm() - l) - r * turned) / r;  // |0 - E0| is l at X = 0
        EXPECT_NEAR(beta[i], expectedBeta, kTol / r) << "cable " << i + 1 << " at X = " << X.transpose();
      }
    }
    EXPECT_LT(robot.pulleyAngles(robot.pose(Vec2::Zero())).norm(), 1e-15) << "beta = 0 at X = 0";
    EXPECT_TRUE(robot.hasTangentExits());
  }
}

TEST(TangentExit, TheCentreExitCablesOfAMixedRobotAreThePapers) {
  // Cables 2 and 3 leave at the centre: their lengths and directions are
  // |X - A_i| and (X - A_i) / |X - A_i| to the bit; cable 1's differ.
  RobotParams p = paperRobot(3).params();
  p.pulleys[0].exit = Exit::Tangent;
  const Robot mixed(p), paper = paperRobot(3);
  const VecQ X = paper.pose(Vec2(0.1, -0.07));
  for (int i : {1, 2}) {
    EXPECT_EQ(mixed.cableLengths(X)[i], paper.cableLengths(X)[i]) << "cable " << i + 1;
    EXPECT_EQ(mixed.lengthJacobian(X).row(i), paper.lengthJacobian(X).row(i)) << "cable " << i + 1;
  }
  EXPECT_GT(std::abs(mixed.cableLengths(X)[0] - paper.cableLengths(X)[0]), 1e-3);
  EXPECT_FALSE(paper.hasTangentExits());
}

TEST(TangentExit, JacobianAndItsRateMatchFiniteDifferences) {
  // dL/dq = U with u_i from the tangent point, dbeta/dq = -R^-1 U, and their
  // rates with du/dt = (I - u u^T) Xd / l (l the FREE length), by the centre
  // exit's check and tolerances (the derivatives have the same sizes).
  std::mt19937 rng(22);
  for (const Robot& robot : tangentRobots())
    cddr_test::expectJacobiansMatchFiniteDifferences(robot, rng, 50,
                                                     [&](std::mt19937& g) { return randomState(robot, g); });
}

TEST(TangentExit, TheTermsOfEquation11ReproduceTheComponentModels) {
  // The check of MassMatrixAndNonlinearTermsReproduceTheComponentModels
  // (eq. 11' against eq. 1, 2, 5 and 7 by finite differences) with tangent
  // exits: M and N built from the tangent u_i must move the pulleys as the
  // path lengths L_i(X) do. Same step and tolerance (the same sizes).
  constexpr double h = 3e-5;
  constexpr double kTol_N = 1e-5;
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> v(-3, 3), a(-40, 40);
  for (const Robot& robot : tangentRobots()) {
    for (int trial = 0; trial < 50; ++trial) {
      const VecQ q = robot.pose(randomPoint(rng));
      const VecD Xd = robot.dofVector(Vec2(v(rng), v(rng))), Xdd = robot.dofVector(Vec2(a(rng), a(rng)));
      const PulleyMotion fd = finiteDifferencePulleyMotion(robot, q, Xd, Xdd, h);
      const MatDN S = robot.structureMatrix(q);
      const VecN T = S.transpose() * (S * S.transpose()).ldlt().solve(robot.params().mass_kg * Xdd);
      const VecN tau = robot.torquesFromTensions(T, fd.betad, fd.betadd);
      const VecD lhs = robot.massMatrix(q) * Xdd + robot.nonlinearForce(q, Xd);
      const VecD rhs = S * tau.cwiseQuotient(robot.radii());
      ASSERT_LT((lhs - rhs).norm(), kTol_N) << "M Xdd + N = " << lhs.transpose()
                                            << "\nS R^-1 tau = " << rhs.transpose();
    }
  }
}

TEST(TangentExit, ForwardKinematicsRoundTripsAndIsLeastSquares) {
  // The centre-exit linear solution only starts it: the round trip must
  // still reach round-off (1e-12 m, as the centre exit's), and noisy lengths
  // must give the least-squares point (gradient of sum (L_i(X) - L_i)^2 zero
  // to round-off, 1e-12 m, as ForwardKinematicsIsLeastSquaresForInconsistentLengths).
  constexpr double kTol_m = 1e-12, kGradTol = 1e-12;
  std::mt19937 rng(24);
  std::normal_distribution<double> noise(0.0, 1e-3);
  for (const Robot& robot : tangentRobots()) {
    for (int trial = 0; trial < 100; ++trial) {
      const Vec2 X = randomPoint(rng);
      const VecQ q = robot.pose(X);
      const Vec2 back = forwardKinematics(robot, robot.lengthsFromAngles(robot.pulleyAngles(q)));
      ASSERT_LT((back - X).norm(), kTol_m) << "X = " << X.transpose() << ", found " << back.transpose();
      VecN L = robot.cableLengths(q);
      for (int i = 0; i < L.size(); ++i) L[i] += noise(rng);
      const VecQ est = robot.pose(forwardKinematics(robot, L));
      const VecD grad = robot.lengthJacobian(est).transpose() * (robot.cableLengths(est) - L);
      ASSERT_LT(grad.norm(), kGradTol) << "gradient " << grad.transpose();
      // Xd from the pulley rates (eq. 8 by least squares) is exact for consistent rates.
      const VecD Xd = robot.dofVector(Vec2(0.3, -1.1));
      const VecD XdBack = robot.velocityFromRates(q, robot.dBetadq(q) * Xd);
      ASSERT_LT((XdBack - Xd).norm(), 1e-12) << XdBack.transpose();
    }
  }
}

TEST(TangentExit, AnAttachmentInsideItsDrumIsRefusedByName) {
  // A triangle with a vertex 0.057 m from the origin (where beta = 0): a
  // drum of radius 0.06 m there contains it; a centre exit does not care.
  RobotParams p;
  p.anchors_m = {{-0.04, -0.04}, {1, 0}, {0, 1}};
  p.pulleys.assign(3, Pulley{0.06, 0.0008, 0.01});
  EXPECT_NO_THROW(Robot{p});
  p.pulleys[0].exit = Exit::Tangent;
  try {
    Robot{p};
    FAIL() << "an origin inside drum 1 accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("pulley 1: its drum (radius 0.06 m"), std::string::npos) << what;
    EXPECT_NE(what.find("contains the cable's attachment at q = 0"), std::string::npos) << what;
  }
  // A point inside a drum has no length: the functions say so.
  p.pulleys[0].radius_m = 0.05;
  const Robot robot(p);
  EXPECT_THROW(robot.cableLengths(robot.pose(Vec2(-0.035, -0.035))), std::invalid_argument);

}

}  // namespace
}  // namespace cddr
