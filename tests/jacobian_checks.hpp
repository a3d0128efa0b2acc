// The Jacobians of Robot's pose API against finite differences, the same
// check for every robot kind (test_robot.cpp: the point mass, test_platform.cpp:
// the platform; both with centre and tangent exits).
#pragma once

#include "cddr/robot.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <random>

namespace cddr_test {

/// A pose q and a velocity v of a planar robot (v = dq/dt).
struct PoseAndVelocity {
  cddr::VecQ q;
  cddr::VecD v;
};

/// At `trials` states drawn by `draw`:
///   dL/dq against central differences of L(q) along each coordinate;
///   d/dt (dL/dq) along v against central differences of dL/dq along q + t v;
///   dbeta/dq and d/dt (dbeta/dq) against the same differences of beta(q)
///   and of dbeta/dq.
/// Step h = 1e-6 (m and rad; s along v). For lengths ~0.3-1.5 m, |v| up to
/// ~5 (m/s, rad/s) and attachments at least ~0.2 m from their anchors, the
/// truncation error is ~h^2 |v|^3 |d3L/dq3| <= 1e-9 and the round-off
/// ~eps |L| / h ~ 2e-10, so kTol = 1e-8 (m/m, m/rad and their rates) leaves
/// room for both; the pulley angles are the lengths over r_i, so their
/// tolerance is kTol / min r_i.
inline void expectJacobiansMatchFiniteDifferences(const cddr::Robot& robot, std::mt19937& rng, int trials,
                                                  const std::function<PoseAndVelocity(std::mt19937&)>& draw) {
  using cddr::MatND;
  using cddr::VecD;
  using cddr::VecN;
  using cddr::VecQ;
  constexpr double h = 1e-6, kTol = 1e-8;
  const double kBetaTol = kTol / robot.radii().minCoeff();
  const int d = robot.dofs();
  for (int trial = 0; trial < trials; ++trial) {
    const auto [q, v] = draw(rng);
    ASSERT_EQ(q.size(), robot.poseSize());
    ASSERT_EQ(v.size(), d);
    const MatND D = robot.lengthJacobian(q), B = robot.dBetadq(q);
    ASSERT_EQ(D.rows(), robot.numCables());
    ASSERT_EQ(D.cols(), d);
    for (int j = 0; j < d; ++j) {
      VecQ e = VecQ::Zero(robot.poseSize());
      e[j] = h;
      const VecQ plus = q + e, minus = q - e;
      const VecN fd = (robot.cableLengths(plus) - robot.cableLengths(minus)) / (2 * h);
      ASSERT_LT((D.col(j) - fd).norm(), kTol) << "dL/dq column " << j << " at q = " << q.transpose()
                                              << "\nanalytic " << D.col(j).transpose() << "\nfinite difference "
                                              << fd.transpose() << "\ntolerance " << kTol;
      const VecN fdBeta = (robot.pulleyAngles(plus) - robot.pulleyAngles(minus)) / (2 * h);
      ASSERT_LT((B.col(j) - fdBeta).norm(), kBetaTol)
          << "dbeta/dq column " << j << " at q = " << q.transpose() << "\nanalytic " << B.col(j).transpose()
          << "\nfinite difference " << fdBeta.transpose() << "\ntolerance " << kBetaTol;
    }
    const VecQ ahead = q + h * v, behind = q - h * v;
    const MatND Dd = robot.lengthJacobianDot(q, v);
    const MatND fdDot = (robot.lengthJacobian(ahead) - robot.lengthJacobian(behind)) / (2 * h);
    ASSERT_LT((Dd - fdDot).norm(), kTol) << "d/dt dL/dq at q = " << q.transpose() << ", v = " << v.transpose()
                                         << "\nanalytic\n" << Dd << "\nfinite difference\n" << fdDot
                                         << "\ntolerance " << kTol;
    const MatND Bd = robot.dBetadqDot(q, v);
    const MatND fdBetaDot = (robot.dBetadq(ahead) - robot.dBetadq(behind)) / (2 * h);
    ASSERT_LT((Bd - fdBetaDot).norm(), kBetaTol) << "d/dt dbeta/dq at q = " << q.transpose() << ", v = "
                                                 << v.transpose() << "\nanalytic\n" << Bd << "\nfinite difference\n"
                                                 << fdBetaDot << "\ntolerance " << kBetaTol;
  }
}

}  // namespace cddr_test
