// Robot estimation: the pose from the cable lengths (forward kinematics)
// and the velocity from the pulley rates, for the point mass and the
// platform (robot.hpp).
#include "cddr/robot.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cddr {

VecD Robot::velocityFromRates(const VecQ& q, const VecN& betad) const {
  requirePose(q, "velocityFromRates");
  if (!hasPlatform()) {
    const MatN2 D = pointDBetadX(q.head<2>());
    return Vec2((D.transpose() * D).ldlt().solve(D.transpose() * betad));
  }
  const MatND D = dBetadq(q);
  return (D.transpose() * D).ldlt().solve(D.transpose() * betad);
}

PoseEstimate Robot::estimatePose(const VecN& L, const VecQ& seed) const {
  PoseEstimate est;
  const int n = numCables();
  if (!hasPlatform()) {
    const Vec2 X = pointForwardKinematics(L);
    est.q = X;
    double sum = 0;  // sum (L_i(X) - L_i)^2, without an n-vector: the controller's every sample
    for (int i = 0; i < n; ++i) {
      const double e = cableLength(i, X) - L[i];
      sum += e * e;
    }
    est.residual_m = std::sqrt(sum / n);
    return est;
  }
  requirePose(seed, "estimatePose");
  if (m_momentless) {
    // theta does not move any cable: it is the seed's; X is the point mass's.
    VecQ q = seed;
    q.head<2>() = pointForwardKinematics(L);
    est.q = q;
    est.residual_m = std::sqrt((cableLengths(q) - L).squaredNorm() / n);
    return est;
  }
  return gaussNewton(L, seed);
}

Vec2 Robot::pointForwardKinematics(const VecN& L) const {
  const auto& A = m_params.anchors_m;
  const int n = numCables();
  Eigen::VectorXd b(n - 1);
  for (int i = 1; i < n; ++i)
    b[i - 1] = L[0] * L[0] - L[i] * L[i] + A[i].squaredNorm() - A[0].squaredNorm();
  Vec2 X = m_fkLinear * b;
  if (m_tangent) {
    // The linear system is of the centre distances d_i = |X - A_i|; a
    // tangent exit's is d_i = sqrt(l_i^2 + r_i^2) with l_i = L_i - r_i phi_i.
    // phi_i moves by about r_i / d_i of a step in X, so three corrections of
    // the distances by the angles at the last solution leave Gauss-Newton
    // (below, on the path lengths) a start within (r / d)^3 of the answer.
    for (int pass = 0; pass < 3 && outsideDrums(pose(X)); ++pass) {
      VecN d(n);
      for (int i = 0; i < n; ++i) {
        const double l = std::max(L[i] - m_r[i] * exitAt(i, X).phi_rad, 0.0);
        d[i] = m_exits[i].exit == Exit::Tangent ? std::hypot(l, m_r[i]) : L[i];
      }
      for (int i = 1; i < n; ++i)
        b[i - 1] = d[0] * d[0] - d[i] * d[i] + A[i].squaredNorm() - A[0].squaredNorm();
      X = m_fkLinear * b;
    }
  }
  // Gauss-Newton on sum (|X - A_i| - L_i)^2 (tangent exits: (L_i(X) - L_i)^2,
  // with their u_i). The linear solution is exact for centre exits and
  // consistent lengths (one iteration confirms it); for the small
  // inconsistencies of slack cables or encoder quantisation Gauss-Newton
  // contracts by about |residual| / L per iteration, so a few iterations
  // reach round-off.
  for (int iter = 0; iter < 8; ++iter) {
    const MatN2 U = pointUnitVectors(X);
    const VecN residual = pointLengths(X) - L;
    const Vec2 step = (U.transpose() * U).ldlt().solve(U.transpose() * residual);
    X -= step;
    if (step.norm() < 1e-14) break;
  }
  return X;
}

PoseEstimate Robot::gaussNewton(const VecN& L, const VecQ& seed) const {
  // Gauss-Newton on sum (L_i(q) - L_i)^2, halving a step that does not lower
  // the sum (the residual of inconsistent lengths, as slack cables and
  // quantised encoders give, is a local minimum, not a zero). The theta
  // column is scaled by the platform's reach so that sizes compare in metres.
  PoseEstimate est;
  const int n = numCables();
  VecQ q = seed;
  if (!outsideDrums(q)) {  // a tangent exit's attachment inside its drum: no L(q)
    est.q = q;
    est.status = PoseStatus::NotConverged;
    est.residual_m = std::numeric_limits<double>::infinity();
    est.rcond = 0;
    return est;
  }
  const double reach = m_reach;
  const double lengthScale = m_L0.maxCoeff();
  constexpr int kMaxIterations = 50;
  constexpr double kStepTol = 1e-13;  // relative to the frame size: round-off of L
  constexpr double kFloorTol = 1e-8;  // where round-off may stop the descent (the cost ~ |r|^2)
  VecN r = cableLengths(q) - L;
  double cost = r.squaredNorm();
  bool converged = false;
  for (est.iterations = 1; est.iterations <= kMaxIterations; ++est.iterations) {
    const VecD step = lengthJacobian(q).colPivHouseholderQr().solve(r);
    if (!step.allFinite()) break;
    if (std::hypot(step.head<2>().norm(), reach * step[2]) <= kStepTol * lengthScale) {
      q -= step;
      r = cableLengths(q) - L;
      cost = r.squaredNorm();
      converged = true;
      break;
    }
    double alpha = 1.0;
    VecQ next;
    VecN rNext;
    double costNext = 0;
    for (int halvings = 0; halvings < 30; ++halvings, alpha *= 0.5) {
      next = q - alpha * step;
      if (!outsideDrums(next)) {  // the step enters a drum: shorter
        costNext = std::numeric_limits<double>::infinity();
        continue;
      }
      rNext = cableLengths(next) - L;
      costNext = rNext.squaredNorm();
      if (costNext <= cost) break;
    }
    if (!(costNext <= cost)) {
      // No descent along the step: at the least-squares minimum of
      // inconsistent lengths (slack cables, quantised encoders) round-off
      // stops the descent with a step still above kStepTol; that is
      // convergence when the step is below kFloorTol, and failure otherwise.
      converged = std::hypot(step.head<2>().norm(), reach * step[2]) <= kFloorTol * lengthScale;
      break;
    }
    // Below the floor and no longer lowering the sum (by 1e-6 of it): the
    // least-squares minimum to round-off (slow linear convergence near a
    // minimum of inconsistent lengths would otherwise run to the limit).
    const bool stalled = alpha * std::hypot(step.head<2>().norm(), reach * step[2]) <= kFloorTol * lengthScale &&
                         cost - costNext <= 1e-6 * cost;
    q = next;
    r = rNext;
    cost = costNext;
    if (stalled) {
      converged = true;
      break;
    }
  }
  est.q = q;
  est.residual_m = std::sqrt(cost / n);
  MatND D = lengthJacobian(q);
  D.col(2) /= reach;  // metres per reach-length of arc
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(D);
  const auto& sv = svd.singularValues();
  est.rcond = sv[0] > 0 ? sv[sv.size() - 1] / sv[0] : 0.0;
  constexpr double kSingularRcond = 1e-6;  // well below any usable pose's (~0.1 to 1)
  if (!converged) est.status = PoseStatus::NotConverged;
  else if (est.rcond < kSingularRcond) est.status = PoseStatus::Singular;
  return est;
}

}  // namespace cddr
