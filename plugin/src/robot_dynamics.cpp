// Robot dynamics: the pulley equations (eq. 2-4, with friction) and the
// terms of eq. (11') and its solution for the acceleration, for the point
// mass and the platform (robot.hpp).
#include "cddr/robot.hpp"

#include <Eigen/Dense>

namespace cddr {
namespace {

/// What every term of the point mass's eq. (11') is built from at X, given
/// the rows u_i^T of U and the radii r (m).
struct PointMassTerms {
  PointMassTerms(const MatN2& U, const VecN& r)
      : SRinv(Mat2N(-U.transpose()) * r.cwiseInverse().asDiagonal()), dBeta(-(r.cwiseInverse().asDiagonal() * U)) {}
  Mat2N SRinv;  ///< S R^-1, eq. (6) over the radii, 1/m
  MatN2 dBeta;  ///< dbeta/dX, eq. (9), rad/m
};

/// M(X) = m I + S R^-1 J dbeta/dX, eq. (11a'), kg.
Mat2 pointMassMatrix(const Robot& robot, const PointMassTerms& t) {
  return robot.params().mass_kg * Mat2::Identity() + t.SRinv * robot.inertias().asDiagonal() * t.dBeta;
}

/// N(X, Xd), eq. (11b'), N, with dBetaDot = d/dt(dbeta/dX) along Xd.
Vec2 pointNonlinearForce(const Robot& robot, const PointMassTerms& t, const MatN2& dBetaDot, const Vec2& Xd) {
  const VecN betadd_velocity = dBetaDot * Xd;  // (d/dt dbeta/dX) Xd
  const VecN betad = t.dBeta * Xd;
  const VecN& J = robot.inertias();
  const VecN& C = robot.dampings();
  if (!robot.hasFriction()) return t.SRinv * (J.cwiseProduct(betadd_velocity) + C.cwiseProduct(betad));
  // The friction torque enters the pulley equation like the motor torque:
  // J betadd + C betad - tau_f = tau - R T.
  return t.SRinv * (J.cwiseProduct(betadd_velocity) + C.cwiseProduct(betad) - robot.frictionTorques(betad));
}

/// M(q) = diag(m, m, I_G) + (dbeta/dq)^T J dbeta/dq (S R^-1 = (dbeta/dq)^T).
MatD platformMassMatrix(const Robot& robot, const MatND& dBeta) {
  MatD M = dBeta.transpose() * robot.inertias().asDiagonal() * dBeta;
  M.diagonal() += robot.rigidInertia();
  return M;
}

/// N(q, v) = (dbeta/dq)^T (J d/dt(dbeta/dq) v + C dbeta/dq v - tau_f).
VecD platformNonlinearForce(const Robot& robot, const MatND& dBeta, const MatND& dBetaDot, const VecD& v) {
  const VecN betadd_velocity = dBetaDot * v;
  const VecN betad = dBeta * v;
  VecN pulley = robot.inertias().cwiseProduct(betadd_velocity) + robot.dampings().cwiseProduct(betad);
  if (robot.hasFriction()) pulley -= robot.frictionTorques(betad);
  return dBeta.transpose() * pulley;
}

/// eq. (11') solved for the point mass's Xdd, m/s^2, with F = S R^-1 tau (N):
/// M(X)^-1 (F - N(X, Xd) + m g + F_ext), by LU of the 2 x 2 M.
Vec2 pointAcceleration(const Robot& robot, const PointMassTerms& t, const MatN2& dBetaDot, const Vec2& Xd,
                       const Vec2& F) {
  const RobotParams& p = robot.params();
  const Vec2 known = p.mass_kg * p.gravity_mps2 + p.external_force_N;
  return pointMassMatrix(robot, t).partialPivLu().solve(F - pointNonlinearForce(robot, t, dBetaDot, Xd) + known);
}

/// eq. (11') solved for a platform's qdd: M(q)^-1 (W - N(q, v) + known
/// wrench), by LDL^T of the symmetric M.
VecD platformAcceleration(const Robot& robot, const MatND& dBeta, const MatND& dBetaDot, const VecD& v,
                          const VecD& W) {
  return platformMassMatrix(robot, dBeta).ldlt().solve(W - platformNonlinearForce(robot, dBeta, dBetaDot, v) +
                                                       robot.knownWrench());
}

}  // namespace

// ------------------------------------------------------------ eq. (11')

MatD Robot::massMatrix(const VecQ& q) const {
  requirePose(q, "massMatrix");
  if (!hasPlatform()) return pointMassMatrix(*this, PointMassTerms(pointUnitVectors(q.head<2>()), m_r));
  return platformMassMatrix(*this, dBetadq(q));
}

VecD Robot::nonlinearForce(const VecQ& q, const VecD& v) const {
  requirePose(q, "nonlinearForce");
  requireDofs(v, "velocity", "nonlinearForce");
  if (!hasPlatform()) {
    const Vec2 X = q.head<2>(), Xd = v.head<2>();
    return pointNonlinearForce(*this, PointMassTerms(pointUnitVectors(X), m_r), pointDBetadXDot(X, Xd), Xd);
  }
  return platformNonlinearForce(*this, dBetadq(q), dBetadqDot(q, v), v);
}

VecD Robot::knownWrench() const {
  VecD W = VecD::Zero(dofs());
  W.head<2>() = m_params.mass_kg * m_params.gravity_mps2 + m_params.external_force_N;
  return W;
}

VecD Robot::acceleration(const VecQ& q, const VecD& v, const VecD& W) const {
  requirePose(q, "acceleration");
  requireDofs(v, "velocity", "acceleration");
  requireDofs(W, "wrench", "acceleration");
  if (!hasPlatform()) {
    const Vec2 X = q.head<2>(), Xd = v.head<2>();
    return pointAcceleration(*this, PointMassTerms(pointUnitVectors(X), m_r), pointDBetadXDot(X, Xd), Xd,
                             W.head<2>());
  }
  return platformAcceleration(*this, dBetadq(q), dBetadqDot(q, v), v, W);
}

VecD Robot::accelerationFromTorques(const VecQ& q, const VecD& v, const VecN& tau) const {
  requirePose(q, "accelerationFromTorques");
  requireDofs(v, "velocity", "accelerationFromTorques");
  if (!hasPlatform()) {
    const Vec2 X = q.head<2>(), Xd = v.head<2>();
    const PointMassTerms t(pointUnitVectors(X), m_r);
    const Vec2 F = t.SRinv * tau;  // S R^-1 tau
    return pointAcceleration(*this, t, pointDBetadXDot(X, Xd), Xd, F);
  }
  const MatND dBeta = dBetadq(q);
  const VecD W = dBeta.transpose() * tau;  // S R^-1 tau = (dbeta/dq)^T tau
  return platformAcceleration(*this, dBeta, dBetadqDot(q, v), v, W);
}

// ------------------------------------------------------- the pulleys, eq. (2)-(4)

VecN Robot::pulleyTorques(const VecN& betad, const VecN& betadd) const {
  if (!m_hasFriction) return m_J.cwiseProduct(betadd) + m_c.cwiseProduct(betad);
  return m_J.cwiseProduct(betadd) + (m_c.cwiseProduct(betad) - frictionTorques(betad));
}

VecN Robot::tensionsFromTorques(const VecN& tau, const VecN& betad, const VecN& betadd) const {
  // Term by term as eq. (4) is written. R^-1 (tau - pulleyTorques) is the
  // same to round-off, but the reduced plant's logged tensions are these.
  if (!m_hasFriction) return (tau - m_J.cwiseProduct(betadd) - m_c.cwiseProduct(betad)).cwiseQuotient(m_r);
  return (tau + frictionTorques(betad) - m_J.cwiseProduct(betadd) - m_c.cwiseProduct(betad)).cwiseQuotient(m_r);
}

VecN Robot::torquesFromTensions(const VecN& T, const VecN& betad, const VecN& betadd) const {
  return m_r.cwiseProduct(T) + pulleyTorques(betad, betadd);
}

VecN Robot::frictionTorques(const VecN& betad) const {
  const int n = numCables();
  VecN tf = VecN::Zero(n);
  if (!m_hasFriction) return tf;
  for (int i = 0; i < n; ++i) tf[i] = coulombFrictionTorque(m_tauc[i], m_ws[i], betad[i]);
  return tf;
}

double Robot::frictionPower(const VecN& betad) const {
  if (!m_hasFriction) return 0.0;
  return -frictionTorques(betad).dot(betad);
}

}  // namespace cddr
