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

/// E b: b rotated by +90 degrees (d/dtheta of R(theta) b is E R(theta) b).
Vec2 perp(const Vec2& b) { return Vec2(-b.y(), b.x()); }

Vec2 rotate(double theta, const Vec2& b) {
  const double c = std::cos(theta), s = std::sin(theta);
  return Vec2(c * b.x() - s * b.y(), s * b.x() + c * b.y());
}

}  // namespace

const char* toString(PoseStatus status) {
  switch (status) {
    case PoseStatus::Ok: return "ok";
    case PoseStatus::NotConverged: return "not converged";
    case PoseStatus::Singular: return "singular";
  }
  return "?";
}

void Robot::requirePointMass(const char* what) const {
  // A momentless platform's cables see only X: the point-mass functions hold.
  if (m_params.platform && !m_momentless)
    throw std::logic_error(std::string("robot: ") + what +
                           "(Vec2) is the point mass's; this robot has a platform (use the pose function)");
}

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

  if (m_params.platform) {
    const PlatformParams& pf = *m_params.platform;
    if (!(pf.inertia_kgm2 > 0) || !std::isfinite(pf.inertia_kgm2))
      reject("platform inertia = " + str(pf.inertia_kgm2) + " kg m^2 must be > 0");
    if (static_cast<int>(pf.attachments_m.size()) != n)
      reject("platform has " + std::to_string(pf.attachments_m.size()) + " attachments for " + std::to_string(n) +
             " cables");
    m_reach = 0;
    for (int i = 0; i < n; ++i) {
      if (!pf.attachments_m[i].allFinite()) reject("platform attachment " + std::to_string(i + 1) + " is not finite");
      m_reach = std::max(m_reach, pf.attachments_m[i].norm());
      if (!isInside(pf.attachments_m[i]))
        reject("platform attachment " + std::to_string(i + 1) + " at q = 0 (" + str(pf.attachments_m[i].x()) + ", " +
               str(pf.attachments_m[i].y()) + ") m is not inside the anchor polygon");
    }
    m_momentless = m_reach == 0;
  }

  // Where each cable leaves its pulley: the drum is centred on the anchor
  // (pulley_exit.hpp); the wrapped angle is measured from the direction
  // towards the origin (the reference zero), inside the polygon for a drum
  // at one of its vertices.
  m_exits.resize(n);
  for (int i = 0; i < n; ++i) {
    const Pulley& p = m_params.pulleys[i];
    if (p.exit != Exit::Center && p.exit != Exit::Tangent)
      reject("pulley " + std::to_string(i + 1) + " exit is neither Center nor Tangent");
    if (p.wrap != Wrap::Cw && p.wrap != Wrap::Ccw) reject("pulley " + std::to_string(i + 1) + " wrap is neither Cw nor Ccw");
    CableExit& e = m_exits[i];
    e.exit = p.exit;
    e.centre_m = A[i];
    e.radius_m = p.radius_m;
    e.wrap = p.wrap;
    if (p.exit != Exit::Tangent) continue;
    m_tangent = true;
    // beta = 0 at q = 0 needs L_i there: the attachment must be off the drum.
    const Vec2 P0 = m_params.platform ? m_params.platform->attachments_m[i] : Vec2::Zero();
    const double d = (P0 - A[i]).norm();
    if (!(d > p.radius_m))
      reject("pulley " + std::to_string(i + 1) + ": its drum (radius " + str(p.radius_m) + " m, centred on anchor " +
             std::to_string(i + 1) + " (" + str(A[i].x()) + ", " + str(A[i].y()) + ") m) contains the cable's " +
             "attachment at q = 0 (" + str(P0.x()) + ", " + str(P0.y()) + ") m, " + str(d) +
             " m from its centre: a tangent exit needs the attachment outside the drum");
  }

  m_r.resize(n); m_J.resize(n); m_c.resize(n); m_L0.resize(n); m_tauc.resize(n); m_ws.resize(n);
  for (int i = 0; i < n; ++i) {
    m_tauc[i] = m_params.pulleys[i].coulomb_Nm;
    m_ws[i] = m_params.pulleys[i].coulomb_speed_radps;
    if (m_tauc[i] > 0) m_hasFriction = true;
    m_r[i] = m_params.pulleys[i].radius_m;
    m_J[i] = m_params.pulleys[i].inertia_kgm2;
    m_c[i] = m_params.pulleys[i].damping_Nms;
    // beta = 0 at q = 0 (eq. 7): L0_i = |P_i(0) - A_i|, P_i(0) = b_i; with a
    // tangent exit the path length L_i(P_i(0)) of exitGeometry.
    const Vec2 P0 = m_params.platform ? m_params.platform->attachments_m[i] : Vec2::Zero();
    if (m_tangent) m_L0[i] = exitAt(i, P0).L_m;
    else m_L0[i] = m_params.platform ? (m_params.platform->attachments_m[i] - A[i]).norm() : A[i].norm();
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
  requirePointMass("cableLengths");
  const int n = numCables();
  VecN L(n);
  if (m_tangent) {
    for (int i = 0; i < n; ++i) L[i] = exitAt(i, X).L_m;  // l_i + r_i phi_i
    return L;
  }
  for (int i = 0; i < n; ++i) L[i] = (X - m_params.anchors_m[i]).norm();
  return L;
}

MatN2 Robot::unitVectors(const Vec2& X) const {
  requirePointMass("unitVectors");
  const int n = numCables();
  MatN2 U(n, 2);
  for (int i = 0; i < n; ++i) {
    if (m_tangent) {
      U.row(i) = exitAt(i, X).u.transpose();  // from the tangent point E_i
      continue;
    }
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
  requirePointMass("dBetadXDot");
  // d/dt u_i = (I - u_i u_i^T) Xd / L_i, so d/dt dbeta_i/dX = -(1/r_i) (d/dt u_i)^T.
  // (Tangent exit: divided by the free length l_i, pulley_exit.hpp.)
  const int n = numCables();
  MatN2 D(n, 2);
  for (int i = 0; i < n; ++i) {
    if (m_tangent) {
      D.row(i) = -(exitDirectionRate(exitAt(i, X), Xd) / m_r[i]).transpose();
      continue;
    }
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
  return acceleration(X, Xd, Vec2(SRinv * tau));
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
  requirePointMass("forwardKinematics");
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

// ------------------------------------------------------------------ poses

VecQ Robot::pose(const Vec2& X, double theta) const {
  VecQ q(dofs());
  q.head<2>() = X;
  if (hasPlatform()) q[2] = theta;
  return q;
}

VecQ Robot::rigidInertia() const {
  VecQ m = VecQ::Constant(dofs(), m_params.mass_kg);
  if (hasPlatform()) m[2] = m_params.platform->inertia_kgm2;
  return m;
}

Vec2 Robot::attachmentPoint(const VecQ& q, int i) const {
  const Vec2 X = q.head<2>();
  return hasPlatform() ? Vec2(X + rotate(q[2], m_params.platform->attachments_m[i])) : X;
}

VecN Robot::cableLengths(const VecQ& q) const {
  if (!hasPlatform()) return cableLengths(Vec2(q.head<2>()));
  const int n = numCables();
  VecN L(n);
  for (int i = 0; i < n; ++i) {
    const Vec2 P = attachmentPoint(q, i);
    L[i] = m_tangent ? exitAt(i, P).L_m : (P - m_params.anchors_m[i]).norm();
  }
  return L;
}

VecN Robot::freeLengths(const VecQ& q) const {
  if (!m_tangent) return cableLengths(q);
  const int n = numCables();
  VecN l(n);
  for (int i = 0; i < n; ++i) l[i] = exitAt(i, attachmentPoint(q, i)).l_m;
  return l;
}

bool Robot::outsideDrums(const VecQ& q) const {
  if (!m_tangent) return true;
  for (int i = 0; i < numCables(); ++i) {
    if (m_exits[i].exit != Exit::Tangent) continue;
    const Vec2 P = q.size() == 2 ? Vec2(q.head<2>()) : attachmentPoint(q, i);
    if (!((P - m_exits[i].centre_m).norm() > m_exits[i].radius_m)) return false;
  }
  return true;
}

MatNQ Robot::lengthJacobian(const VecQ& q) const {
  if (!hasPlatform()) return unitVectors(Vec2(q.head<2>()));
  const int n = numCables();
  MatNQ D(n, 3);
  for (int i = 0; i < n; ++i) {
    const Vec2 Rb = rotate(q[2], m_params.platform->attachments_m[i]);
    Vec2 u;
    if (m_tangent) {
      u = exitAt(i, Vec2(q.head<2>() + Rb)).u;  // from the tangent point E_i
    } else {
      const Vec2 d = q.head<2>() + Rb - m_params.anchors_m[i];
      u = d / d.norm();
    }
    D.row(i) << u.x(), u.y(), u.dot(perp(Rb));  // [u_i^T, u_i . w_i]
  }
  return D;
}

MatNQ Robot::lengthJacobianDot(const VecQ& q, const VecQ& qd) const {
  if (!hasPlatform()) {
    // d/dt u_i (the point-mass rows of dBetadXDot times -r_i)
    return -(m_r.asDiagonal() * dBetadXDot(Vec2(q.head<2>()), Vec2(qd.head<2>())));
  }
  const int n = numCables();
  MatNQ D(n, 3);
  for (int i = 0; i < n; ++i) {
    const Vec2 Rb = rotate(q[2], m_params.platform->attachments_m[i]);
    const Vec2 w = perp(Rb);  // dP_i/dtheta
    const Vec2 Pd = qd.head<2>() + qd[2] * w;
    Vec2 u, ud;
    if (m_tangent) {
      // d/dt u_i = (I - u_i u_i^T) dP_i/dt / l_i, l_i the free length
      const ExitGeometry g = exitAt(i, Vec2(q.head<2>() + Rb));
      u = g.u;
      ud = exitDirectionRate(g, Pd);
    } else {
      const Vec2 d = q.head<2>() + Rb - m_params.anchors_m[i];
      const double L = d.norm();
      u = d / L;
      ud = (Pd - u * u.dot(Pd)) / L;
    }
    // d/dt (u . w) = ud . w + u . dw/dt, dw/dt = -thetad R b
    D.row(i) << ud.x(), ud.y(), ud.dot(w) - qd[2] * u.dot(Rb);
  }
  return D;
}

MatQN Robot::structureMatrix(const VecQ& q) const {
  if (!hasPlatform()) return structureMatrix(Vec2(q.head<2>()));
  return -lengthJacobian(q).transpose();
}

VecN Robot::pulleyAngles(const VecQ& q) const {
  if (!hasPlatform()) return pulleyAngles(Vec2(q.head<2>()));
  return (m_L0 - cableLengths(q)).cwiseQuotient(m_r);
}

MatNQ Robot::dBetadq(const VecQ& q) const {
  if (!hasPlatform()) return dBetadX(Vec2(q.head<2>()));
  return -(m_r.cwiseInverse().asDiagonal() * lengthJacobian(q));
}

MatNQ Robot::dBetadqDot(const VecQ& q, const VecQ& qd) const {
  if (!hasPlatform()) return dBetadXDot(Vec2(q.head<2>()), Vec2(qd.head<2>()));
  return -(m_r.cwiseInverse().asDiagonal() * lengthJacobianDot(q, qd));
}

MatQ Robot::massMatrix(const VecQ& q) const {
  if (!hasPlatform()) return massMatrix(Vec2(q.head<2>()));
  const MatNQ dBeta = dBetadq(q);
  // S R^-1 J dbeta/dq = (dbeta/dq)^T J dbeta/dq (S = -(dL/dq)^T = (R dbeta/dq)^T)
  MatQ M = dBeta.transpose() * m_J.asDiagonal() * dBeta;
  M.diagonal() += rigidInertia();
  return M;
}

VecQ Robot::nonlinearForce(const VecQ& q, const VecQ& qd) const {
  if (!hasPlatform()) return nonlinearForce(Vec2(q.head<2>()), Vec2(qd.head<2>()));
  const MatNQ dBeta = dBetadq(q);
  const VecN betadd_velocity = dBetadqDot(q, qd) * qd;
  const VecN betad = dBeta * qd;
  VecN pulley = m_J.cwiseProduct(betadd_velocity) + m_c.cwiseProduct(betad);
  if (m_hasFriction) pulley -= frictionTorques(betad);
  // S R^-1 = (dbeta/dq)^T
  return dBeta.transpose() * pulley;
}

VecQ Robot::knownWrench() const {
  VecQ W = VecQ::Zero(dofs());
  W.head<2>() = knownForce();
  return W;
}

VecQ Robot::acceleration(const VecQ& q, const VecQ& qd, const VecQ& W) const {
  if (!hasPlatform()) return acceleration(Vec2(q.head<2>()), Vec2(qd.head<2>()), Vec2(W.head<2>()));
  return massMatrix(q).ldlt().solve(W - nonlinearForce(q, qd) + knownWrench());
}

VecQ Robot::accelerationFromTorques(const VecQ& q, const VecQ& qd, const VecN& tau) const {
  if (!hasPlatform()) return accelerationFromTorques(Vec2(q.head<2>()), Vec2(qd.head<2>()), tau);
  // S R^-1 tau = (dbeta/dq)^T tau
  return acceleration(q, qd, dBetadq(q).transpose() * tau);
}

VecQ Robot::velocityFromRates(const VecQ& q, const VecN& betad) const {
  if (!hasPlatform()) return velocityFromRates(Vec2(q.head<2>()), betad);
  const MatNQ D = dBetadq(q);
  return (D.transpose() * D).ldlt().solve(D.transpose() * betad);
}

PoseEstimate Robot::estimatePose(const VecN& L, const VecQ& seed) const {
  PoseEstimate est;
  if (!hasPlatform()) {
    est.q = forwardKinematics(L);
    est.residual_m = std::sqrt((cableLengths(Vec2(est.q)) - L).squaredNorm() / numCables());
    return est;
  }
  const int n = numCables();
  VecQ q = seed;
  if (m_momentless) {
    // theta does not move any cable: it is the seed's; X is the point mass's.
    VecQ X = VecQ(forwardKinematics(L));
    q.head<2>() = X;
    est.q = q;
    est.residual_m = std::sqrt((cableLengths(q) - L).squaredNorm() / n);
    return est;
  }
  return gaussNewton(L, seed);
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
    const VecQ step = lengthJacobian(q).colPivHouseholderQr().solve(r);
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
  MatNQ D = lengthJacobian(q);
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
