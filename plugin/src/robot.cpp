#include "cddr/robot.hpp"

#include "format.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace cddr {
namespace {

[[noreturn]] void reject(const std::string& what) {
  throw std::invalid_argument("robot: " + what);
}

std::string str(double v) { return detail::formatValue(v); }

}  // namespace

Robot::Robot(RobotParams params) : m_params(std::move(params)) {
  const auto& A = m_params.anchors_m;
  const int n = static_cast<int>(A.size());
  if (n < 3) reject("needs at least 3 cables, got " + std::to_string(n));
  if (static_cast<int>(m_params.pulleys.size()) != n)
    reject(std::to_string(m_params.pulleys.size()) + " pulleys for " + std::to_string(n) + " cables");
  if (!(m_params.mass_kg > 0) || !std::isfinite(m_params.mass_kg))
    reject("mass = " + str(m_params.mass_kg) + " kg must be > 0");
  if (!m_params.gravity_mps2.allFinite()) reject("gravity must be finite");
  if (!m_params.external_force_N.allFinite()) reject("external force must be finite");
  for (int i = 0; i < n; ++i) {
    if (!A[i].allFinite()) reject("anchor " + std::to_string(i + 1) + " is not finite");
    const Pulley& p = m_params.pulleys[i];
    if (!(p.radius_m > 0) || !std::isfinite(p.radius_m))
      reject("pulley " + std::to_string(i + 1) + " radius = " + str(p.radius_m) + " m must be > 0");
    if (!(p.inertia_kgm2 > 0) || !std::isfinite(p.inertia_kgm2))
      reject("pulley " + std::to_string(i + 1) + " inertia = " + str(p.inertia_kgm2) +
             " kg m^2 must be > 0");
    if (!(p.damping_Nms >= 0) || !std::isfinite(p.damping_Nms))
      reject("pulley " + std::to_string(i + 1) + " damping = " + str(p.damping_Nms) +
             " N m s must be >= 0");
    if (!(p.coulomb_Nm >= 0) || !std::isfinite(p.coulomb_Nm))
      reject("pulley " + std::to_string(i + 1) + " coulomb_Nm = " + str(p.coulomb_Nm) +
             " N m (Coulomb friction level) must be >= 0");
    if (!(p.coulomb_speed_radps > 0) || !std::isfinite(p.coulomb_speed_radps))
      reject("pulley " + std::to_string(i + 1) + " coulomb_speed_radps = " + str(p.coulomb_speed_radps) +
             " rad/s (friction regularisation speed) must be > 0");
  }
  if (const PolygonCheck polygon = checkConvexPolygon(A); !polygon.ok())
    reject("anchors must form a convex polygon in counter-clockwise order" +
           (polygon.vertex >= 0 ? " (vertex " + std::to_string(polygon.vertex + 1) + " breaks it)" : std::string()));
  if (!isInside(Vec2::Zero()))
    reject("the origin of frame {0} (where beta = 0) must lie inside the anchor polygon");

  m_r.resize(n); m_J.resize(n); m_c.resize(n); m_L0.resize(n); m_tauc.resize(n); m_ws.resize(n);
  for (int i = 0; i < n; ++i) {
    m_tauc[i] = m_params.pulleys[i].coulomb_Nm;
    m_ws[i] = m_params.pulleys[i].coulomb_speed_radps;
    if (m_tauc[i] > 0) m_hasFriction = true;
    m_r[i] = m_params.pulleys[i].radius_m;
    m_J[i] = m_params.pulleys[i].inertia_kgm2;
    m_c[i] = m_params.pulleys[i].damping_Nms;
    m_L0[i] = A[i].norm();
  }
  // Linear forward kinematics: subtracting L_1^2 = |X - A_1|^2 from
  // L_i^2 = |X - A_i|^2 gives 2 (A_i - A_1)^T X = L_1^2 - L_i^2 + |A_i|^2 - |A_1|^2.
  Eigen::MatrixXd B(n - 1, 2);
  for (int i = 1; i < n; ++i) B.row(i - 1) = 2.0 * (A[i] - A[0]).transpose();
  m_fkLinear = B.completeOrthogonalDecomposition().pseudoInverse();
}

bool Robot::equalRadii() const {
  return (m_r.array() == m_r[0]).all();
}

VecN Robot::cableLengths(const Vec2& X) const {
  const int n = numCables();
  VecN L(n);
  for (int i = 0; i < n; ++i) L[i] = (X - m_params.anchors_m[i]).norm();
  return L;
}

MatN2 Robot::unitVectors(const Vec2& X) const {
  const int n = numCables();
  MatN2 U(n, 2);
  for (int i = 0; i < n; ++i) {
    const Vec2 d = X - m_params.anchors_m[i];
    U.row(i) = (d / d.norm()).transpose();
  }
  return U;
}

Mat2N Robot::structureMatrix(const Vec2& X) const { return -unitVectors(X).transpose(); }

VecN Robot::pulleyAngles(const Vec2& X) const {
  return (m_L0 - cableLengths(X)).cwiseQuotient(m_r);
}

MatN2 Robot::dBetadX(const Vec2& X) const {
  // eq. (9): dbeta_i/dX = -(1/r_i) u_i^T
  return -(m_r.cwiseInverse().asDiagonal() * unitVectors(X));
}

MatN2 Robot::dBetadXDot(const Vec2& X, const Vec2& Xd) const {
  // d/dt u_i = (I - u_i u_i^T) Xd / L_i, so d/dt dbeta_i/dX = -(1/r_i) (d/dt u_i)^T.
  const int n = numCables();
  MatN2 D(n, 2);
  for (int i = 0; i < n; ++i) {
    const Vec2 d = X - m_params.anchors_m[i];
    const double L = d.norm();
    const Vec2 u = d / L;
    const Vec2 udot = (Xd - u * u.dot(Xd)) / L;
    D.row(i) = -(udot / m_r[i]).transpose();
  }
  return D;
}

Mat2 Robot::massMatrix(const Vec2& X) const {
  const Mat2N SRinv = structureMatrix(X) * m_r.cwiseInverse().asDiagonal();
  return m_params.mass_kg * Mat2::Identity() + SRinv * m_J.asDiagonal() * dBetadX(X);
}

Vec2 Robot::nonlinearForce(const Vec2& X, const Vec2& Xd) const {
  const Mat2N SRinv = structureMatrix(X) * m_r.cwiseInverse().asDiagonal();
  const VecN betadd_velocity = dBetadXDot(X, Xd) * Xd;  // (d/dt dbeta/dX) Xd
  const VecN betad = dBetadX(X) * Xd;
  if (!m_hasFriction) return SRinv * (m_J.cwiseProduct(betadd_velocity) + m_c.cwiseProduct(betad));
  // The friction torque enters the pulley equation like the motor torque:
  // J betadd + C betad - tau_f = tau - R T.
  return SRinv * (m_J.cwiseProduct(betadd_velocity) + m_c.cwiseProduct(betad) - frictionTorques(betad));
}

Vec2 Robot::knownForce() const { return m_params.mass_kg * m_params.gravity_mps2 + m_params.external_force_N; }

Vec2 Robot::acceleration(const Vec2& X, const Vec2& Xd, const Vec2& F) const {
  return massMatrix(X).partialPivLu().solve(F - nonlinearForce(X, Xd) + knownForce());
}

Vec2 Robot::accelerationFromTorques(const Vec2& X, const Vec2& Xd, const VecN& tau) const {
  const Mat2N SRinv = structureMatrix(X) * m_r.cwiseInverse().asDiagonal();
  return acceleration(X, Xd, SRinv * tau);
}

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

Vec2 Robot::forwardKinematics(const VecN& L) const {
  const auto& A = m_params.anchors_m;
  const int n = numCables();
  Eigen::VectorXd b(n - 1);
  for (int i = 1; i < n; ++i)
    b[i - 1] = L[0] * L[0] - L[i] * L[i] + A[i].squaredNorm() - A[0].squaredNorm();
  Vec2 X = m_fkLinear * b;
  // Gauss-Newton on sum (|X - A_i| - L_i)^2. The linear solution is exact for
  // consistent lengths (one iteration confirms it); for the small
  // inconsistencies of slack cables or encoder quantisation Gauss-Newton
  // contracts by about |residual| / L per iteration, so a few iterations
  // reach round-off.
  for (int iter = 0; iter < 8; ++iter) {
    const MatN2 U = unitVectors(X);
    const VecN residual = cableLengths(X) - L;
    const Vec2 step = (U.transpose() * U).ldlt().solve(U.transpose() * residual);
    X -= step;
    if (step.norm() < 1e-14) break;
  }
  return X;
}

VecN Robot::lengthsFromAngles(const VecN& beta) const { return m_L0 - m_r.cwiseProduct(beta); }

Vec2 Robot::velocityFromRates(const Vec2& X, const VecN& betad) const {
  const MatN2 D = dBetadX(X);
  return (D.transpose() * D).ldlt().solve(D.transpose() * betad);
}

bool Robot::isInside(const Vec2& X, double margin_m) const {
  return insideDistance(m_params.anchors_m, X) > margin_m;
}

}  // namespace cddr
