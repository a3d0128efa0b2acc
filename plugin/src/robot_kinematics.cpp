// Robot kinematics: cable lengths, the length Jacobian and its rate, the
// structure matrix and the pulley angles (eq. 6-9), for the point mass and
// the platform (robot.hpp).
#include "cddr/robot.hpp"

#include <cmath>
#include <stdexcept>

namespace cddr {
namespace {

/// E b: b rotated by +90 degrees (d/dtheta of R(theta) b is E R(theta) b).
Vec2 perp(const Vec2& b) { return Vec2(-b.y(), b.x()); }

/// R(theta) b.
Vec2 rotate(double theta, const Vec2& b) {
  const double c = std::cos(theta), s = std::sin(theta);
  return Vec2(c * b.x() - s * b.y(), s * b.x() + c * b.y());
}

}  // namespace

// ------------------------------------------------------------- one cable

double Robot::cableLength(int i, const Vec2& P) const {
  return m_tangent ? exitAt(i, P).L_m : (P - m_params.anchors_m[i]).norm();  // l_i + r_i phi_i, or |P - A_i|
}

Vec2 Robot::unitVector(int i, const Vec2& P) const {
  if (m_tangent) return exitAt(i, P).u;  // from the tangent point E_i
  const Vec2 d = P - m_params.anchors_m[i];
  return d / d.norm();
}

void Robot::unitVectorAndRate(int i, const Vec2& P, const Vec2& Pd, Vec2& u, Vec2& ud) const {
  if (m_tangent) {
    // d/dt u_i = (I - u_i u_i^T) dP_i/dt / l_i, l_i the free length
    const ExitGeometry g = exitAt(i, P);
    u = g.u;
    ud = exitDirectionRate(g, Pd);
    return;
  }
  const Vec2 d = P - m_params.anchors_m[i];
  const double L = d.norm();
  u = d / L;
  ud = (Pd - u * u.dot(Pd)) / L;
}

// ------------------------------------------------------------ the point mass

VecN Robot::pointLengths(const Vec2& X) const {
  const int n = numCables();
  VecN L(n);
  for (int i = 0; i < n; ++i) L[i] = cableLength(i, X);
  return L;
}

MatN2 Robot::pointUnitVectors(const Vec2& X) const {
  const int n = numCables();
  MatN2 U(n, 2);
  for (int i = 0; i < n; ++i) U.row(i) = unitVector(i, X).transpose();
  return U;
}

MatN2 Robot::pointDBetadX(const Vec2& X) const {
  // eq. (9): dbeta_i/dX = -(1/r_i) u_i^T
  return -(m_r.cwiseInverse().asDiagonal() * pointUnitVectors(X));
}

MatN2 Robot::pointDBetadXDot(const Vec2& X, const Vec2& Xd) const {
  // d/dt dbeta_i/dX = -(1/r_i) (d/dt u_i)^T, d/dt u_i = (I - u_i u_i^T) Xd / L_i
  // (tangent exit: divided by the free length l_i, pulley_exit.hpp).
  const int n = numCables();
  MatN2 D(n, 2);
  Vec2 u, ud;
  for (int i = 0; i < n; ++i) {
    unitVectorAndRate(i, X, Xd, u, ud);
    D.row(i) = -(ud / m_r[i]).transpose();
  }
  return D;
}

// --------------------------------------------------------------------- poses

Vec2 Robot::attachmentPoint(const VecQ& q, int i) const {
  requirePose(q, "attachmentPoint");
  const Vec2 X = q.head<2>();
  return hasPlatform() ? Vec2(X + rotate(q[2], m_params.platform->attachments_m[i])) : X;
}

VecN Robot::cableLengths(const VecQ& q) const {
  requirePose(q, "cableLengths");
  if (!hasPlatform()) return pointLengths(q.head<2>());
  const int n = numCables();
  VecN L(n);
  for (int i = 0; i < n; ++i) L[i] = cableLength(i, attachmentPoint(q, i));
  return L;
}

VecN Robot::freeLengths(const VecQ& q) const {
  if (!m_tangent) return cableLengths(q);
  requirePose(q, "freeLengths");
  const int n = numCables();
  VecN l(n);
  for (int i = 0; i < n; ++i) l[i] = exitAt(i, attachmentPoint(q, i)).l_m;
  return l;
}

bool Robot::outsideDrums(const VecQ& q) const {
  if (!m_tangent) return true;
  for (int i = 0; i < numCables(); ++i) {
    if (m_exits[i].exit != Exit::Tangent) continue;
    if (!((attachmentPoint(q, i) - m_exits[i].centre_m).norm() > m_exits[i].radius_m)) return false;
  }
  return true;
}

MatND Robot::lengthJacobian(const VecQ& q) const {
  requirePose(q, "lengthJacobian");
  if (!hasPlatform()) return pointUnitVectors(q.head<2>());
  const int n = numCables();
  MatND D(n, 3);
  for (int i = 0; i < n; ++i) {
    const Vec2 Rb = rotate(q[2], m_params.platform->attachments_m[i]);
    const Vec2 u = unitVector(i, Vec2(q.head<2>() + Rb));
    D.row(i) << u.x(), u.y(), u.dot(perp(Rb));  // [u_i^T, u_i . w_i]
  }
  return D;
}

MatND Robot::lengthJacobianDot(const VecQ& q, const VecD& v) const {
  requirePose(q, "lengthJacobianDot");
  requireDofs(v, "velocity", "lengthJacobianDot");
  const int n = numCables();
  Vec2 u, ud;
  if (!hasPlatform()) {
    MatND D(n, 2);  // rows (d/dt u_i)^T
    for (int i = 0; i < n; ++i) {
      unitVectorAndRate(i, q.head<2>(), v.head<2>(), u, ud);
      D.row(i) = ud.transpose();
    }
    return D;
  }
  MatND D(n, 3);
  for (int i = 0; i < n; ++i) {
    const Vec2 Rb = rotate(q[2], m_params.platform->attachments_m[i]);
    const Vec2 w = perp(Rb);  // dP_i/dtheta
    const Vec2 Pd = v.head<2>() + v[2] * w;
    unitVectorAndRate(i, Vec2(q.head<2>() + Rb), Pd, u, ud);
    // d/dt (u . w) = ud . w + u . dw/dt, dw/dt = -thetad R b
    D.row(i) << ud.x(), ud.y(), ud.dot(w) - v[2] * u.dot(Rb);
  }
  return D;
}

MatDN Robot::structureMatrix(const VecQ& q) const {
  requirePose(q, "structureMatrix");
  if (hasPlatform()) return -lengthJacobian(q).transpose();
  const int n = numCables();
  MatDN S(2, n);  // eq. (6): S = [-u_1 ... -u_n]
  for (int i = 0; i < n; ++i) S.col(i) = -unitVector(i, q.head<2>());
  return S;
}

VecN Robot::pulleyAngles(const VecQ& q) const {
  return (m_L0 - cableLengths(q)).cwiseQuotient(m_r);
}

MatND Robot::dBetadq(const VecQ& q) const {
  // eq. (9): dbeta/dq = -R^-1 dL/dq
  return -(m_r.cwiseInverse().asDiagonal() * lengthJacobian(q));
}

MatND Robot::dBetadqDot(const VecQ& q, const VecD& v) const {
  requirePose(q, "dBetadqDot");
  requireDofs(v, "velocity", "dBetadqDot");
  if (!hasPlatform()) return pointDBetadXDot(q.head<2>(), v.head<2>());
  return -(m_r.cwiseInverse().asDiagonal() * lengthJacobianDot(q, v));
}

VecN Robot::lengthsFromAngles(const VecN& beta) const { return m_L0 - m_r.cwiseProduct(beta); }

}  // namespace cddr
