// Robot: construction and validation of its parameters, and what belongs
// to the robot as a whole (sizes, packing, inertia, the anchor polygon).
// Kinematics, dynamics and estimation have their own files.
#include "cddr/robot.hpp"

#include "format.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace cddr {
namespace {

[[noreturn]] void reject(const std::string& what) {
  throw std::invalid_argument("robot: " + what);
}

std::string str(double v) { return detail::formatValue(v); }

}  // namespace

const char* toString(PoseStatus status) {
  switch (status) {
    case PoseStatus::Ok: return "ok";
    case PoseStatus::NotConverged: return "not converged";
    case PoseStatus::Singular: return "singular";
  }
  return "?";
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
  // The point mass's linear forward kinematics: subtracting L_1^2 = |X - A_1|^2 from
  // L_i^2 = |X - A_i|^2 gives 2 (A_i - A_1)^T X = L_1^2 - L_i^2 + |A_i|^2 - |A_1|^2.
  Eigen::MatrixXd B(n - 1, 2);
  for (int i = 1; i < n; ++i) B.row(i - 1) = 2.0 * (A[i] - A[0]).transpose();
  m_fkLinear = B.completeOrthogonalDecomposition().pseudoInverse();
}

bool Robot::equalRadii() const {
  return (m_r.array() == m_r[0]).all();
}

bool Robot::isInside(const Vec2& X, double margin_m) const {
  return insideDistance(m_params.anchors_m, X) > margin_m;
}

void Robot::requirePose(const VecQ& q, const char* function) const {
  if (q.size() != poseSize())
    throw std::invalid_argument(std::string("robot: ") + function + " was given a pose of " +
                                std::to_string(q.size()) + " coordinates; this robot's poses have " +
                                std::to_string(poseSize()));
}

void Robot::requireDofs(const VecD& x, const char* what, const char* function) const {
  if (x.size() != dofs())
    throw std::invalid_argument(std::string("robot: ") + function + " was given a " + what + " of " +
                                std::to_string(x.size()) + " coordinates; this robot has " +
                                std::to_string(dofs()) + " degrees of freedom");
}

VecQ Robot::pose(const Vec2& X, double theta) const {
  VecQ q(poseSize());
  q.head<2>() = X;
  if (hasPlatform()) q[2] = theta;
  return q;
}

VecD Robot::dofVector(const Vec2& linear, double angular) const {
  VecD x(dofs());
  x.head<2>() = linear;
  if (hasPlatform()) x[2] = angular;
  return x;
}

VecD Robot::rigidInertia() const {
  VecD m = VecD::Constant(dofs(), m_params.mass_kg);
  if (hasPlatform()) m[2] = m_params.platform->inertia_kgm2;
  return m;
}

}  // namespace cddr
