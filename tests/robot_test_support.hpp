// Shared by the test_robot sources: the paper's robots (Sec. 5), random
// points inside them and forward kinematics that expects success.
#pragma once

#include "cddr/robot.hpp"

#include "jacobian_checks.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace cddr::robot_test {

inline Robot paperRobot(int n) {
  RobotParams p;
  p.anchors_m = regularPolygonAnchors(n, n == 3 ? 1.0 : 0.6580);  // paper Sec. 5
  p.pulleys.assign(n, Pulley{0.05, 0.0008, 0.01});
  p.mass_kg = 1.0;
  return Robot(p);
}

// A random point well inside the base polygon (inside the circle of radius
// 0.25 m, the paper's circle is 0.2165 m).
inline Vec2 randomPoint(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.17, 0.17);
  return Vec2(u(rng), u(rng));
}

/// The estimate of forward kinematics (Robot::estimatePose) from lengths L,
/// which for the point mass needs no seed and always converges.
inline Vec2 forwardKinematics(const Robot& robot, const VecN& L) {
  const PoseEstimate est = robot.estimatePose(L, robot.pose(Vec2::Zero()));
  EXPECT_EQ(est.status, PoseStatus::Ok) << toString(est.status);
  EXPECT_EQ(est.q.size(), 2);
  return est.q.head<2>();
}

/// A random state of the point mass: X by randomPoint, Xd up to 3 m/s per axis.
inline cddr_test::PoseAndVelocity randomState(const Robot& robot, std::mt19937& rng) {
  std::uniform_real_distribution<double> v(-3, 3);
  const Vec2 X = randomPoint(rng);
  return {robot.pose(X), robot.dofVector(Vec2(v(rng), v(rng)))};
}

/// Pulley rates (rad/s) and accelerations (rad/s^2) along the motion
/// q(t) = q + v t + a t^2 / 2 by central differences (step h, s) of
/// eq. (7) alone, independent of eq. (8)-(9).
struct PulleyMotion {
  VecN betad, betadd;
};
inline PulleyMotion finiteDifferencePulleyMotion(const Robot& robot, const VecQ& q, const VecD& v, const VecD& a,
                                          double h) {
  auto beta = [&](double t) { return robot.pulleyAngles(q + v * t + 0.5 * a * t * t); };
  const VecN plus = beta(h), zero = beta(0), minus = beta(-h);
  return {(plus - minus) / (2 * h), (plus - 2 * zero + minus) / (h * h)};
}

}  // namespace cddr::robot_test
