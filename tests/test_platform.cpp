// The rigid platform (pose x, y, theta; robot.hpp's platform notation):
// kinematics against finite differences and an independent geometric
// construction, the dynamics terms against Newton-Euler and the kinetic
// energy, forward kinematics and its failure reports, the orientation
// reference.
#include "cddr/robot.hpp"
#include "cddr/trajectory.hpp"

#include "jacobian_checks.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace cddr {
namespace {

/// A 0.3 m x 0.2 m platform in a 2 m x 1.5 m rectangular frame; crossed
/// (each cable to the far corner of the platform) or parallel (to the near one).
RobotParams rectangularParams(bool crossed, int cables = 4) {
  RobotParams p;
  const double W = 1.0, H = 0.75, w = 0.15, h = 0.1;
  if (cables == 4) {
    p.anchors_m = {{-W, -H}, {W, -H}, {W, H}, {-W, H}};
    const std::vector<Vec2> near = {{-w, -h}, {w, -h}, {w, h}, {-w, h}};
    const std::vector<Vec2> far = {{w, h}, {-w, h}, {-w, -h}, {w, -h}};
    p.platform = PlatformParams{0.05, crossed ? far : near};
  } else {
    // 8 cables: two anchors at each corner of the frame, each cable to the
    // middle of the platform's edge on its side.
    p.anchors_m = {{-W, -H + 0.01}, {-W + 0.01, -H}, {W - 0.01, -H}, {W, -H + 0.01},
                   {W, H - 0.01},   {W - 0.01, H},   {-W + 0.01, H}, {-W, H - 0.01}};
    p.platform = PlatformParams{0.05, {{-w, 0}, {0, -h}, {0, -h}, {w, 0}, {w, 0}, {0, h}, {0, h}, {-w, 0}}};
  }
  p.pulleys.assign(p.anchors_m.size(), Pulley{0.05, 0.0008, 0.01});
  p.mass_kg = 2.0;
  return p;
}
Robot rectangularPlatform(bool crossed, int cables = 4) { return Robot(rectangularParams(crossed, cables)); }

VecQ randomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> x(-0.4, 0.4), y(-0.3, 0.3), th(-0.4, 0.4);
  VecQ q(3);
  q << x(rng), y(rng), th(rng);
  return q;
}

Vec2 rotated(double theta, const Vec2& b) { return Eigen::Rotation2Dd(theta) * b; }
double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// A random pose (randomPose) and velocity (the same ranges, m/s and rad/s).
cddr_test::PoseAndVelocity randomState(std::mt19937& rng) {
  const VecQ q = randomPose(rng);
  return {q, VecD(randomPose(rng))};
}

/// dL/dq, dbeta/dq and their rates along v of `robot` against finite
/// differences (jacobian_checks.hpp) at 30 random states drawn from `seed`.
void expectJacobiansMatchFiniteDifferences(const Robot& robot, unsigned seed) {
  std::mt19937 rng(seed);
  cddr_test::expectJacobiansMatchFiniteDifferences(robot, rng, 30, randomState);
}

TEST(PlatformKinematics, LengthsAreTheDistancesFromTheAnchorsToTheRotatedAttachments) {
  // Two constructions of the same distance: round-off of ~1 m.
  constexpr double kTol_m = 1e-14;
  const Robot robot = rectangularPlatform(true);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    const VecQ q = randomPose(rng);
    const VecN L = robot.cableLengths(q);
    for (int i = 0; i < 4; ++i) {
      const Vec2 P = q.head<2>() + rotated(q[2], robot.params().platform->attachments_m[i]);
      EXPECT_NEAR(L[i], (P - robot.params().anchors_m[i]).norm(), kTol_m) << "cable " << i + 1;
    }
  }
  // beta = 0 at q = 0 (eq. 7 generalised): L0_i = |b_i - A_i|.
  EXPECT_LT(robot.pulleyAngles(VecQ(VecQ::Zero(3))).norm(), 1e-15);
}

TEST(PlatformKinematics, JacobianAndItsRateMatchFiniteDifferences) {
  for (bool crossed : {false, true}) expectJacobiansMatchFiniteDifferences(rectangularPlatform(crossed), crossed ? 5 : 4);
  // The 8-cable platform, whose cables come in pairs from neighbouring anchors.
  expectJacobiansMatchFiniteDifferences(rectangularPlatform(true, 8), 6);
}

TEST(PlatformKinematics, StructureMatrixHoldsEachCablesForceAndMomentAboutTheCentreOfMass) {
  // S's column i is the wrench of a unit tension along -u_i at P_i: force
  // -u_i and moment (P_i - X) x (-u_i), built here from the geometry alone.
  constexpr double kTol = 1e-14;
  const Robot robot = rectangularPlatform(true);
  std::mt19937 rng(6);
  for (int trial = 0; trial < 30; ++trial) {
    const VecQ q = randomPose(rng);
    const MatDN S = robot.structureMatrix(q);
    ASSERT_EQ(S.rows(), 3);
    for (int i = 0; i < 4; ++i) {
      const Vec2 arm = rotated(q[2], robot.params().platform->attachments_m[i]);
      const Vec2 P = q.head<2>() + arm;
      const Vec2 towardsAnchor = (robot.params().anchors_m[i] - P).normalized();
      EXPECT_LT((S.col(i).head<2>() - towardsAnchor).norm(), kTol) << "cable " << i + 1;
      EXPECT_NEAR(S(2, i), cross(arm, towardsAnchor), kTol) << "cable " << i + 1;
    }
  }
}

TEST(PlatformDynamics, MassMatrixGivesTheKineticEnergyOfPlatformAndPulleys) {
  // 1/2 qd^T M qd = 1/2 m |Xd|^2 + 1/2 I_G thetad^2 + 1/2 sum J_i betad_i^2,
  // with betad = dbeta/dq qd: two sums of the same terms (round-off).
  constexpr double kRelTol = 1e-13;
  const Robot robot = rectangularPlatform(false);
  const double m = robot.params().mass_kg, I = robot.params().platform->inertia_kgm2;
  std::mt19937 rng(7);
  for (int trial = 0; trial < 30; ++trial) {
    const VecQ q = randomPose(rng);
    const VecD qd = randomPose(rng);
    const VecN betad = robot.dBetadq(q) * qd;
    const double expected = 0.5 * m * qd.head<2>().squaredNorm() + 0.5 * I * qd[2] * qd[2] +
                            0.5 * robot.inertias().dot(betad.cwiseProduct(betad));
    const double found = 0.5 * qd.dot(robot.massMatrix(q) * qd);
    EXPECT_NEAR(found, expected, kRelTol * expected);
  }
}

TEST(PlatformDynamics, AccelerationSatisfiesNewtonEulerWithTheCableTensionsOfEquation4) {
  // From qdd, the pulleys' eq. (4) gives the tensions T; the platform's
  // Newton-Euler equations, written here from the geometry, must then hold:
  //   m Xdd = sum T_i (-u_i) + m g + F_ext,   I_G thetadd = sum (R b_i) x (-u_i) T_i.
  // Residuals relative to the forces involved: round-off of 3x3 solves.
  constexpr double kRelTol = 1e-11;
  RobotParams p = rectangularParams(true);
  p.gravity_mps2 = Vec2(0, -9.81);
  p.external_force_N = Vec2(1.5, -0.5);
  p.pulleys[2].coulomb_Nm = 0.02;
  const Robot robot(p);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> torque(0.5, 3.0);
  for (int trial = 0; trial < 30; ++trial) {
    const VecQ q = randomPose(rng);
    const VecD qd = randomPose(rng);
    VecN tau(4);
    for (int i = 0; i < 4; ++i) tau[i] = torque(rng);
    const VecD qdd = robot.accelerationFromTorques(q, qd, tau);
    const MatND dBeta = robot.dBetadq(q);
    const VecN betad = dBeta * qd;
    const VecN betadd = robot.dBetadqDot(q, qd) * qd + dBeta * qdd;
    const VecN T = robot.tensionsFromTorques(tau, betad, betadd);
    Vec2 force = p.mass_kg * p.gravity_mps2 + p.external_force_N;
    double moment = 0, scale = force.norm();
    for (int i = 0; i < 4; ++i) {
      const Vec2 arm = rotated(q[2], p.platform->attachments_m[i]);
      const Vec2 pull = (p.anchors_m[i] - (q.head<2>() + arm)).normalized() * T[i];
      force += pull;
      moment += cross(arm, pull);
      scale += std::abs(T[i]);
    }
    EXPECT_LT((p.mass_kg * qdd.head<2>() - force).norm(), kRelTol * scale) << "trial " << trial;
    EXPECT_NEAR(p.platform->inertia_kgm2 * qdd[2], moment, kRelTol * scale) << "trial " << trial;
  }
}

TEST(PlatformForwardKinematics, RecoversThePoseFromItsLengthsFromANearbySeed) {
  // Gauss-Newton on consistent lengths converges quadratically: round-off.
  constexpr double kTol = 1e-11;
  for (int cables : {4, 8}) {
    const Robot robot = rectangularPlatform(true, cables);
    std::mt19937 rng(9);
    std::normal_distribution<double> off(0.0, 0.03);
    for (int trial = 0; trial < 50; ++trial) {
      const VecQ q = randomPose(rng);
      VecQ seed = q;
      for (int k = 0; k < 3; ++k) seed[k] += off(rng);
      const PoseEstimate est = robot.estimatePose(robot.lengthsFromAngles(robot.pulleyAngles(q)), seed);
      ASSERT_EQ(est.status, PoseStatus::Ok) << toString(est.status) << ", " << cables << " cables";
      ASSERT_LT((est.q - q).norm(), kTol) << cables << " cables, expected " << q.transpose() << ", found "
                                          << est.q.transpose() << " after " << est.iterations << " iterations";
      EXPECT_LT(est.residual_m, kTol);
    }
  }
}

TEST(PlatformForwardKinematics, ReportsASingularPoseInsteadOfReturningOne) {
  // Every cable line through the centre of mass: no cable has a moment arm,
  // so theta is not determined by the lengths (dL/dtheta = 0).
  RobotParams p = rectangularParams(false);
  for (int i = 0; i < 4; ++i) p.platform->attachments_m[i] = 0.1 * p.anchors_m[i].normalized();
  const Robot robot(p);
  const VecQ q = VecQ::Zero(3);
  const PoseEstimate est = robot.estimatePose(robot.cableLengths(q), VecQ(Eigen::Vector3d(0.01, -0.01, 0.05)));
  EXPECT_EQ(est.status, PoseStatus::Singular) << "rcond " << est.rcond << ", q " << est.q.transpose();
  // Non-finite lengths never converge.
  VecN bad = robot.cableLengths(q);
  bad[1] = std::nan("");
  EXPECT_EQ(robot.estimatePose(bad, q).status, PoseStatus::NotConverged);
}

TEST(PlatformForwardKinematics, AMomentlessPlatformKeepsTheSeedsThetaAndFindsX) {
  RobotParams p = rectangularParams(false);
  for (auto& b : p.platform->attachments_m) b = Vec2::Zero();
  const Robot robot(p);
  ASSERT_TRUE(robot.momentless());
  VecQ q(3);
  q << 0.2, -0.1, 0.3;
  VecQ seed(3);
  seed << 0, 0, 0.7;
  const PoseEstimate est = robot.estimatePose(robot.cableLengths(q), seed);
  EXPECT_EQ(est.status, PoseStatus::Ok);
  EXPECT_LT((est.q.head<2>() - q.head<2>()).norm(), 1e-12);
  EXPECT_EQ(est.q[2], 0.7);
}

TEST(PlatformRobot, RejectsBadPlatformParameters) {
  RobotParams p = rectangularParams(false);
  p.platform->inertia_kgm2 = 0;
  EXPECT_THROW(Robot{p}, std::invalid_argument);
  RobotParams fewer = rectangularParams(false);
  PlatformParams three = *fewer.platform;
  three.attachments_m = {three.attachments_m[0], three.attachments_m[1], three.attachments_m[2]};
  fewer.platform = three;
  try {
    Robot{fewer};
    FAIL() << "3 attachments for 4 cables accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 attachments for 4 cables"), std::string::npos) << e.what();
  }
}

TEST(PlatformRobot, PosesAndDofVectorsHaveThreeCoordinatesAndWrongSizesAreRefused) {
  const Robot robot = rectangularPlatform(false);
  EXPECT_EQ(robot.dofs(), 3);
  EXPECT_EQ(robot.poseSize(), 3);
  VecQ q(3);
  q << 0.1, -0.2, 0.7;
  EXPECT_EQ(robot.pose(Vec2(0.1, -0.2), 0.7), q);
  EXPECT_EQ(robot.dofVector(Vec2(0.1, -0.2), 0.7), VecD(q));
  VecD inertia(3);
  inertia << 2.0, 2.0, 0.05;
  EXPECT_EQ(robot.rigidInertia(), inertia) << "diag(m, m, I_G)";
  const VecQ X = Vec2::Zero();
  try {
    robot.cableLengths(X);
    FAIL() << "a pose of 2 coordinates accepted by a platform";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cableLengths was given a pose of 2 coordinates; this robot's poses have 3"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(robot.estimatePose(robot.initialLengths(), X), std::invalid_argument) << "a 2-coordinate seed";
  EXPECT_THROW(robot.nonlinearForce(q, VecD(Vec2::Zero())), std::invalid_argument) << "a 2-coordinate velocity";
}

TEST(OrientationReference, FollowPathTurnsWithTheArcLengthAndItsDerivativesAgree) {
  // A circle of radius 0.2 m, bang-bang: theta_R goes from 10 to 10 + 90
  // degrees, in step with the arc length (the circle's phi, here).
  CircleParams c;
  c.radius_m = 0.2;
  c.period_s = 2.0;
  OrientationParams o;
  o.theta0_rad = 10 * M_PI / 180;
  o.amplitude_rad = M_PI / 2;
  o.profile = OrientationProfile::FollowPath;
  const auto path = std::shared_ptr<const Trajectory>(makeCircle(c));
  const auto oriented = withOrientation(path, o);
  // theta_R - theta0 = amplitude (phi - phi0) / (2 pi) for a circle. Simpson
  // on 0.5 ms intervals and the Hermite interpolation: ~1e-9 rad or better.
  constexpr double kTheta = 1e-8;
  for (double t = 0; t <= 2.0; t += 0.0137) {
    const Reference r = oriented->at(t);
    const Vec2 d = r.X - c.center_m;
    double phi = std::atan2(d.y(), d.x());
    if (phi < -1e-9) phi += 2 * M_PI;
    if (t > 1.99) phi = 2 * M_PI;
    EXPECT_NEAR(r.theta, o.theta0_rad + o.amplitude_rad * phi / (2 * M_PI), kTheta) << "t = " << t;
    // thetad against a central difference of theta (h = 1e-5 s: truncation
    // ~h^2 thetaddd ~ 1e-8, interpolation noise / h ~ 1e-7).
    if (t > 0.01 && t < 1.99 && std::abs(t - 1.0) > 0.01) {
      const double h = 1e-5;
      EXPECT_NEAR(r.thetad, (oriented->at(t + h).theta - oriented->at(t - h).theta) / (2 * h), 1e-6) << "t = " << t;
      EXPECT_NEAR(r.thetadd, (oriented->at(t + h).thetad - oriented->at(t - h).thetad) / (2 * h), 1e-5)
          << "t = " << t;
    }
    EXPECT_EQ(r.X, path->at(t).X);
  }
  EXPECT_NEAR(oriented->at(5.0).theta, o.theta0_rad + o.amplitude_rad, 1e-15);
  // Constant: theta0 throughout.
  o.profile = OrientationProfile::Constant;
  EXPECT_EQ(withOrientation(path, o)->at(0.7).theta, o.theta0_rad);
  EXPECT_EQ(withOrientation(path, o)->at(0.7).thetad, 0.0);
}

// ------------------------------------------- pulleys left tangentially (exit)

/// The rectangular platform with tangent exits: drums of 0.05 m on the
/// frame's corners, the wraps alternating Cw, Ccw around the frame.
Robot tangentPlatform(bool crossed, int cables = 4) {
  RobotParams p = rectangularParams(crossed, cables);
  for (std::size_t i = 0; i < p.pulleys.size(); ++i) {
    p.pulleys[i].exit = Exit::Tangent;
    p.pulleys[i].wrap = i % 2 ? Wrap::Ccw : Wrap::Cw;
  }
  return Robot(p);
}

/// Cable i's exit geometry at the pose q, from the robot's own exit and the
/// rotated attachment (the composition the robot must do).
ExitGeometry exitOf(const Robot& robot, const VecQ& q, int i) {
  const Vec2 P = q.head<2>() + rotated(q[2], robot.params().platform->attachments_m[i]);
  return exitGeometry(robot.cableExit(i), P);
}

TEST(PlatformTangentExit, LengthsAndDirectionsLeaveTheDrumOnTheAnchorAtTheRotatedAttachments) {
  // The exit of cable i is the drum of pulley i's radius centred on anchor
  // i, with its wrap and the reference towards the origin; L_i and the
  // structure matrix (force -u_i, moment (R b_i) x (-u_i)) come from the
  // tangent point for P_i = X + R(theta) b_i. The same arithmetic: 1e-14.
  constexpr double kTol = 1e-14;
  const Robot robot = tangentPlatform(true);
  for (int i = 0; i < 4; ++i) {
    const CableExit& e = robot.cableExit(i);
    EXPECT_EQ(e.exit, Exit::Tangent);
    EXPECT_EQ(e.centre_m, robot.params().anchors_m[i]);
    EXPECT_EQ(e.radius_m, robot.radii()[i]);
    EXPECT_EQ(e.wrap, i % 2 ? Wrap::Ccw : Wrap::Cw);
  }
  std::mt19937 rng(31);
  for (int trial = 0; trial < 50; ++trial) {
    const VecQ q = randomPose(rng);
    const VecN L = robot.cableLengths(q), l = robot.freeLengths(q);
    const MatDN S = robot.structureMatrix(q);
    for (int i = 0; i < 4; ++i) {
      const ExitGeometry g = exitOf(robot, q, i);
      EXPECT_NEAR(L[i], g.L_m, kTol) << "cable " << i + 1;
      EXPECT_NEAR(l[i], g.l_m, kTol) << "cable " << i + 1;
      EXPECT_LT(l[i], L[i]) << "the free span is shorter than the path (a wrapped arc r phi > 0)";
      const Vec2 arm = rotated(q[2], robot.params().platform->attachments_m[i]);
      EXPECT_LT((S.col(i).head<2>() + g.u).norm(), kTol) << "cable " << i + 1;
      EXPECT_NEAR(S(2, i), cross(arm, -g.u), kTol) << "cable " << i + 1;
    }
  }
  // beta = 0 at q = 0: L0_i is the path length there.
  EXPECT_LT(robot.pulleyAngles(VecQ(VecQ::Zero(3))).norm(), 1e-15);
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(robot.initialLengths()[i], exitOf(robot, VecQ(VecQ::Zero(3)), i).L_m) << "cable " << i + 1;
}

TEST(PlatformTangentExit, JacobianAndItsRateMatchFiniteDifferences) {
  // As for centre exits (same step and tolerance: the derivatives have the
  // same sizes), on the path lengths L_i(q) = l_i + r phi_i; the rate divides
  // by the free length l_i.
  for (bool crossed : {false, true}) expectJacobiansMatchFiniteDifferences(tangentPlatform(crossed), crossed ? 33 : 32);
}

TEST(PlatformTangentExit, ForwardKinematicsRecoversThePoseFromANearbySeed) {
  // As RecoversThePoseFromItsLengthsFromANearbySeed (round-off, 1e-11), with
  // the pose velocity back from the pulley rates.
  constexpr double kTol = 1e-11;
  for (int cables : {4, 8}) {
    const Robot robot = tangentPlatform(true, cables);
    std::mt19937 rng(35);
    std::normal_distribution<double> off(0.0, 0.03);
    for (int trial = 0; trial < 50; ++trial) {
      const VecQ q = randomPose(rng);
      const VecD qd = randomPose(rng);
      VecQ seed = q;
      for (int k = 0; k < 3; ++k) seed[k] += off(rng);
      const PoseEstimate est = robot.estimatePose(robot.lengthsFromAngles(robot.pulleyAngles(q)), seed);
      ASSERT_EQ(est.status, PoseStatus::Ok) << toString(est.status) << ", " << cables << " cables";
      ASSERT_LT((est.q - q).norm(), kTol) << cables << " cables, expected " << q.transpose() << ", found "
                                          << est.q.transpose() << " after " << est.iterations << " iterations";
      const VecD back = robot.velocityFromRates(q, robot.dBetadq(q) * qd);

      ASSERT_LT((back - qd).norm(), kTol) << back.transpose() << " vs " << qd.transpose();
    }
  }
  // A seed with an attachment inside its drum is not a start: no throw.
  const Robot robot = tangentPlatform(false);
  VecQ inDrum(3);
  inDrum << -1.0 + 0.15 + 0.01, -0.75 + 0.1 + 0.01, 0;  // attachment 1 0.014 m from the corner
  EXPECT_EQ(robot.estimatePose(robot.initialLengths(), inDrum).status, PoseStatus::NotConverged);
}

TEST(PlatformTangentExit, AnAttachmentInsideItsDrumAtQZeroIsRefused) {
  RobotParams p = rectangularParams(false);
  for (auto& pulley : p.pulleys) pulley.exit = Exit::Tangent;
  p.platform->attachments_m[2] = Vec2(0.97, 0.72);  // 0.042 m from anchor 3's centre
  try {
    Robot{p};
    FAIL() << "attachment 3 inside its drum accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pulley 3: its drum"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cddr
