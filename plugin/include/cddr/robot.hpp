// A cable robot: its kinematics and the terms of its dynamics model, for the
// planar CDDR of the paper (Williams, Part II, Sec. 2-3, eq. 1-11) and the
// rigid platform beyond it, in one set of functions over a generalized pose.
//
// Generalized coordinates (the same functions for every robot):
//   q   the pose, poseSize() coordinates: q = X = {x y} for the paper's point
//       mass, q = {x y theta} for a rigid platform (m, m, rad)
//   v   the velocity, d = dofs() coordinates, linear first: v = Xd, or
//       v = {Xd thetad}; for these planar robots v = dq/dt and d = poseSize()
//   d-vectors (VecD): v, accelerations, gains, errors and wrenches
//       W = {F[; M]} (N[, N m]) all have d entries in the order of v
//   S   the d x n structure matrix, S T = the wrench of the cable tensions
//   Every Jacobian below maps v: dL/dt = (dL/dq) v and dbeta/dt = (dbeta/dq) v.
// pose(X, theta) and dofVector(linear, angular) pack the planar fields of the
// data structs (PlantSample, ControlOutput, Reference) into q and d-vectors.
//
// Notation (one page, used everywhere in cddr):
//   X      = {x y}^T           end-effector position in frame {0}, m
//   A_i                        anchor of cable i on the base, m
//   L_i    = |X - A_i|         cable length, eq. (7); L0_i = |A_i| at X = 0
//   u_i    = (X - A_i) / L_i   unit vector from anchor i to the end effector
//   S      = [-u_1 ... -u_n]   2 x n structure (statics Jacobian) matrix, eq. (6):
//                              F = S T, eq. (5); cable i pulls X towards A_i
//   r_i, J_i, c_i              pulley radius (m), inertia (kg m^2), viscous
//                              damping (N m s); R, J, C are their diagonals
//   beta_i                     pulley angle, rad; zero at X = 0 and positive
//                              when it shortens the cable: r_i beta_i = L0_i - L_i
//                              (eq. 7 with one radius per cable)
//   T_i >= 0                   cable tension, N
//   tau_i                      motor torque, N m; J betadd + C betad = tau + tau_f - R T
//                              (eq. 2, with the pulley friction tau_f below)
//   tau_c_i, w_s_i             Coulomb friction level (N m) and its regularisation
//                              speed (rad/s) of pulley i
//   tau_f_i = -tau_c_i tanh(betad_i / w_s_i)   smooth Coulomb friction torque, N m
//
// Pulley friction (not in the paper, which has viscous c_i only): the bearing
// and motor's dry friction is a torque of magnitude tau_c opposing the pulley
// rate, regularised by tanh so that both plants stay smooth ODEs:
//   tau_f = -tau_c tanh(betad / w_s).
// For |betad| >> w_s it is the Coulomb torque -tau_c sign(betad); below w_s
// it is a steep viscous law of slope tau_c / w_s. A held pulley therefore
// needs a net torque |tau| > tau_c to move; below that it only creeps, at the
// rate where friction balances the torque, betad ~ w_s atanh(|tau| / tau_c)
// (plus the viscous c betad, which only lowers it). With tau_c = 0 (the
// default) the model is the paper's: the friction terms are skipped, not
// added as zeros. Coupled through taut cables the threshold is that of the
// whole system: at the centroid of the equilateral triangle, moving pulley 1
// turns pulleys 2 and 3 by half as much the other way, so its extra torque
// must exceed 2 tau_c.
//
// Eq. (11) multiplies the mass equation by r and is therefore in torque units
// (N m). With one radius per cable the natural common form is eq. (11)
// divided by r, in newtons, which is what this class returns:
//   M(X) Xdd + N(X, Xd) = S R^-1 tau                                  (11')
//   M(X)     = m I + S R^-1 J dbeta/dX                                (11a')
//   N(X, Xd) = S R^-1 (J d/dt(dbeta/dX) + C dbeta/dX) Xd              (11b')
//              - S R^-1 tau_f(dbeta/dX Xd)          (friction; zero if tau_c = 0)
// For equal radii, eq. (11a) is r M and eq. (11b) is r N.
//
// Rigid platform (beyond the paper; RobotParams::platform): the end effector
// is a planar rigid body of mass m and inertia I_G about its centre of mass
// X, at orientation theta; cable i is attached at b_i in the platform frame.
// The pose is q = {x y theta}^T (d = 3; the point mass is the case d = 2,
// q = X, b_i = 0, without the theta column):
//   P_i    = X + R(theta) b_i      attachment point of cable i, m
//   w_i    = dP_i/dtheta = E R b_i (E: rotation by +90 degrees), m/rad
//   L_i    = |P_i - A_i|,  u_i = (P_i - A_i) / L_i
//   dL/dq  = rows [u_i^T, u_i . w_i]                     (n x d, m/m and m/rad)
//   S      = -(dL/dq)^T: 3 x n, columns [-u_i; (R b_i) x (-u_i)], the force
//            and the moment (N m per N) of a unit tension; S T = {F; M}
//            (virtual work: T . dL = -(S T) . dq)
//   dbeta/dq = -R^-1 dL/dq                               (eq. 9 generalised)
//   M(q)   = diag(m, m, I_G) + S R^-1 J dbeta/dq         (eq. 11a' generalised)
//   N(q,v) = S R^-1 (J d/dt(dbeta/dq) v + C dbeta/dq v - tau_f)   (eq. 11b')
// with d/dt u_i = (I - u_i u_i^T) dP_i/dt / L_i, dP_i/dt = Xd + thetad w_i,
// dw_i/dt = -thetad R b_i. beta = 0 at q = 0: L0_i = |b_i - A_i|. The known
// wrench is {m g + F_ext; 0} (the weight acts at the centre of mass).
//
// Pulley exits (beyond the paper; Pulley::exit, cddr/pulley_exit.hpp): the
// paper's cable leaves its pulley at the fixed point A_i (Exit::Center, the
// default, and everything above). With Exit::Tangent the pulley is a drum of
// radius r_i centred on A_i and the cable leaves it tangentially, at the
// point E_i(P_i) on its `wrap` side. Cable i's length is then the path
// length of exitGeometry,
//   L_i(P_i) = l_i + r_i phi_i,   l_i = |P_i - E_i| (the free span),
// phi_i the angle wrapped from the drum's fixed point (measured from the
// direction towards the origin of frame {0}), and u_i = (P_i - E_i) / l_i.
// Since dL_i/dP_i = u_i^T (pulley_exit.hpp), every formula above keeps its
// form with these u_i: S = -(dL/dq)^T, dL/dq rows [u_i^T, u_i . w_i],
// dbeta/dq = -R^-1 dL/dq, M(q) and N(q, v); in d/dt u_i = (I - u_i u_i^T)
// dP_i/dt / l_i the divisor is the FREE length l_i. beta = 0 at q = 0
// still: L0_i = L_i(P_i(0)), and r_i beta_i = L0_i - L_i. The attachment
// must stay outside its drum (|P_i - A_i| > r_i); the functions below throw
// std::invalid_argument (from exitGeometry) where it does not. A cable with
// a centre exit gives the formulas above exactly, also in a robot whose
// other cables leave tangentially.
//
// Spatial robots fit these functions as they are:
//   * a spatial point mass: q = v = X = {x y z} (d = 3); S is 3 x n with
//     columns -u_i, and M, N, W keep their point-mass form in 3-D;
//   * a spatial platform: q = {x y z qw qx qy qz} (poseSize() = 7, the
//     orientation a unit quaternion), v = {Xd; omega} (d = 6, omega in frame
//     {0}, linear first as here). Then v is not dq/dt: dq/dt = G(q) v, with
//     the quaternion rate 1/2 {0; omega} (x) quat, which a plant integrates
//     and renormalises, and estimatePose updates q by composing a rotation
//     rather than by adding a step. S = -(dL/dq)^T is 6 x n with columns
//     [-u_i; (R b_i) x (-u_i)], dL/dq maps v (rows [u_i^T, ((R b_i) x u_i)^T]),
//     M(q) = blockdiag(m I_3, R I_G R^T) + S R^-1 J dbeta/dq is 6 x 6, N(q, v)
//     gains the gyroscopic omega x (R I_G R^T) omega, and the known wrench
//     {m g + F_ext; (R c) x m g} for a centre of mass c off the origin.
// Only pose() and dofVector() are planar: the spatial data structs add
// overloads of them that take 3-vectors and a quaternion.
//
// Sizes: q, d-vectors and d x d matrices have a fixed maximum (kMaxPoseSize
// = 7, kMaxDofs = 6) and a run-time size, so they live on the stack whatever
// the robot and an inner-loop evaluation allocates only its n-sized vectors;
// one object code serves every robot, and a d = 6 robot needs no other type.
// Fixed sizes per robot (templates on d) would duplicate the API, and
// Eigen's dynamic sizes would allocate every d-vector on the heap. The
// point mass's own terms are computed in fixed 2-sized arithmetic inside.
#pragma once

#include "cddr/geometry.hpp"
#include "cddr/pulley_exit.hpp"

#include <Eigen/Core>

#include <cmath>
#include <optional>
#include <vector>

namespace cddr {

/// The most pose coordinates a robot has: position and unit quaternion.
constexpr int kMaxPoseSize = 7;
/// The most velocity coordinates (degrees of freedom) a robot has: 3 + 3.
constexpr int kMaxDofs = 6;

/// q: the pose coordinates, poseSize() of them (m[, rad]).
using VecQ = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxPoseSize, 1>;
/// A d-vector (d = dofs()): velocity v, acceleration, wrench W, gains.
using VecD = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxDofs, 1>;
/// d x d: the mass matrix M(q).
using MatD = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDofs, kMaxDofs>;
/// d x n: the structure matrix S.
using MatDN = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxDofs, Eigen::Dynamic>;
/// n x d: Jacobians with respect to v (dL/dq, dbeta/dq).
using MatND = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, Eigen::Dynamic, kMaxDofs>;

struct Pulley {
  double radius_m = 0.05;          ///< r_i > 0
  double inertia_kgm2 = 0.0008;    ///< J_i > 0
  double damping_Nms = 0.01;       ///< c_i >= 0
  /// tau_c_i >= 0, N m: Coulomb friction torque level, tau_f = -tau_c tanh(betad / w_s).
  double coulomb_Nm = 0.0;
  /// w_s_i > 0, rad/s: regularisation speed of the friction (below it the
  /// friction acts as a viscous law of slope tau_c / w_s).
  double coulomb_speed_radps = 1e-3;
  /// Where the cable leaves the pulley: at its centre A_i (the paper) or
  /// tangentially off the drum of radius radius_m centred on A_i.
  Exit exit = Exit::Center;
  /// Tangent exit: the side of the drum the cable leaves on (the picture in
  /// cddr/pulley_exit.hpp); not used by the centre exit.
  Wrap wrap = Wrap::Cw;
};

/// A rigid platform carrying the cable attachments (beyond the paper).
struct PlatformParams {
  double inertia_kgm2 = 0.0;        ///< I_G > 0, about the centre of mass, kg m^2
  std::vector<Vec2> attachments_m;  ///< b_i in the platform frame (origin at the
                                    ///< centre of mass), one per cable, m
};

struct RobotParams {
  std::vector<Vec2> anchors_m;     ///< A_i, n >= 3, counter-clockwise
  std::vector<Pulley> pulleys;     ///< one per cable (size n)
  double mass_kg = 1.0;            ///< m > 0
  Vec2 gravity_mps2 = Vec2::Zero();  ///< in the plane; the paper uses zero
  /// Constant force the environment exerts on the end effector, N (a
  /// gravity-like disturbance the plants add to m Xdd = S T + m g + F_ext).
  /// The companion paper's F_R is the force the end effector exerts on the
  /// environment, so F_ext = -F_R. Zero in Part II (Sec. 5: F_R = 0).
  Vec2 external_force_N = Vec2::Zero();
  /// A rigid platform (pose x, y, theta) in place of the point mass; none:
  /// the paper's point mass.
  std::optional<PlatformParams> platform;
};

/// The outcome of forward kinematics (estimatePose).
enum class PoseStatus {
  Ok,            ///< converged to a pose whose cable Jacobian has full rank
  NotConverged,  ///< Gauss-Newton did not converge from the seed
  Singular       ///< the cable Jacobian is (nearly) rank-deficient at the
                 ///< solution: the pose is not locally unique
};
const char* toString(PoseStatus status);

struct PoseEstimate {
  VecQ q;                        ///< the pose, size poseSize() (m, m[, rad])
  PoseStatus status = PoseStatus::Ok;
  int iterations = 0;            ///< a platform's Gauss-Newton iterations (0 for the point mass)
  double residual_m = 0;         ///< rms of L(q) - L over the cables, m
  double rcond = 1;              ///< a platform's sigma_min / sigma_max of dL/dq (theta column in m); 1 for the point mass
};

/// The smooth Coulomb friction torque of one pulley,
/// tau_f = -tau_c tanh(betad / w_s), N m (tau_c N m, w_s rad/s, betad rad/s).
inline double coulombFrictionTorque(double coulomb_Nm, double speed_radps, double betad_radps) {
  return -coulomb_Nm * std::tanh(betad_radps / speed_radps);
}

/// Kinematics and dynamics terms of one robot. Immutable after construction;
/// every method is a pure function of its arguments. Functions that take a
/// pose q (or a d-vector: v, W) throw std::invalid_argument when its size
/// is not poseSize() (dofs()).
class Robot {
 public:
  /// Throws std::invalid_argument naming the parameter and value when
  /// n < 3, sizes disagree, or a value is non-physical or not finite.
  explicit Robot(RobotParams params);

  // ---- The robot (robot.cpp)
  int numCables() const { return static_cast<int>(m_params.anchors_m.size()); }
  /// d, the size of v and of every d-vector: 2 for the point mass (x, y), 3
  /// for a platform (x, y, theta).
  int dofs() const { return m_params.platform ? 3 : 2; }
  /// The size of q: dofs() for every planar robot.
  int poseSize() const { return dofs(); }
  bool hasPlatform() const { return m_params.platform.has_value(); }
  /// True for a platform whose attachments all sit at its centre of mass:
  /// the cables exert no moment (the moment row of S is zero) and theta is
  /// neither controlled nor observable; it translates as a point mass.
  bool momentless() const { return m_momentless; }
  /// q = (x, y) or (x, y, theta) for this robot, m and rad (theta is not
  /// used by the point mass).
  VecQ pose(const Vec2& X, double theta_rad = 0.0) const;
  /// The d-vector {linear; angular}: (x, y) or (x, y, angular) in the units
  /// of what it holds (v, an acceleration, a wrench {F; M}, an error).
  VecD dofVector(const Vec2& linear, double angular = 0.0) const;
  /// Inertia of the velocity coordinates, diag(m, m[, I_G]): kg, kg[, kg m^2].
  VecD rigidInertia() const;
  const RobotParams& params() const { return m_params; }
  const VecN& radii() const { return m_r; }     ///< r_i, m
  const VecN& inertias() const { return m_J; }  ///< J_i, kg m^2
  const VecN& dampings() const { return m_c; }  ///< c_i, N m s
  const VecN& coulombTorques() const { return m_tauc; }  ///< tau_c_i, N m
  const VecN& coulombSpeeds() const { return m_ws; }     ///< w_s_i, rad/s
  /// True when some pulley has tau_c > 0 (otherwise friction is skipped).
  bool hasFriction() const { return m_hasFriction; }
  /// L0_i, m: the lengths at q = 0, |A_i| (point mass) or |b_i - A_i| (platform);
  /// with a tangent exit the path length L_i(P_i(0)) = l_i + r_i phi_i there.
  const VecN& initialLengths() const { return m_L0; }
  /// True when some pulley has a tangent exit.
  bool hasTangentExits() const { return m_tangent; }
  /// Where cable i leaves its pulley: the exit, the drum centre A_i, the
  /// radius r_i, the wrap and the reference of phi (zero: towards the origin
  /// of frame {0}), as exitGeometry takes it.
  const CableExit& cableExit(int i) const { return m_exits[static_cast<std::size_t>(i)]; }
  /// True when every pulley has the same radius (needed by the torque reading).
  bool equalRadii() const;
  /// True when X lies strictly inside the anchors' convex polygon with
  /// at least `margin_m` to every edge.
  bool isInside(const Vec2& X, double margin_m = 0.0) const;

  // ---- Kinematics (robot_kinematics.cpp): eq. (6)-(9) and their platform form.
  Vec2 attachmentPoint(const VecQ& q, int i) const;  ///< P_i (X for the point mass), m
  VecN cableLengths(const VecQ& q) const;            ///< L_i, m
  /// l_i, m: the free span from where the cable leaves its pulley to P_i
  /// (L_i for a centre exit; L_i - r_i phi_i for a tangent exit).
  VecN freeLengths(const VecQ& q) const;
  /// dL/dq, n x d: rows u_i^T (point mass) or [u_i^T, u_i . w_i].
  MatND lengthJacobian(const VecQ& q) const;
  /// d/dt (dL/dq) along the velocity v, n x d, 1/s (per unit of v).
  MatND lengthJacobianDot(const VecQ& q, const VecD& v) const;
  MatDN structureMatrix(const VecQ& q) const;  ///< S = -(dL/dq)^T, eq. (6), d x n
  VecN pulleyAngles(const VecQ& q) const;      ///< beta, eq. (7), rad
  MatND dBetadq(const VecQ& q) const;          ///< -R^-1 dL/dq, eq. (9), rad/m[, rad/rad]
  MatND dBetadqDot(const VecQ& q, const VecD& v) const;  ///< d/dt of eq. (9) along v
  /// Cable lengths from encoder angles: L_i = L0_i - r_i beta_i.
  VecN lengthsFromAngles(const VecN& beta_rad) const;

  // ---- Dynamics (robot_dynamics.cpp): eq. (1)-(4) and (11').
  MatD massMatrix(const VecQ& q) const;                      ///< M, eq. (11a'), kg[, kg m^2]
  VecD nonlinearForce(const VecQ& q, const VecD& v) const;   ///< N, eq. (11b'), N[, N m]
  /// {m g + F_ext[; 0]}, N[, N m]: the known wrench on the end effector other
  /// than the cables' (weight and environment force; zero in the paper,
  /// Sec. 5), so that the rigid body has M_r qdd = S T + known wrench (eq. 1
  /// and 5).
  VecD knownWrench() const;
  /// eq. (11') solved for the acceleration, m/s^2[, rad/s^2]:
  ///   qdd = M(q)^-1 (W - N(q, v) + known wrench),
  /// where W = S R^-1 tau is the motor torques as a wrench (eq. 12 divided
  /// by r; W = S T when tau = R T), N[, N m].
  VecD acceleration(const VecQ& q, const VecD& v, const VecD& W) const;
  /// The same for motor torques tau, N m: W = S(q) R^-1 tau.
  VecD accelerationFromTorques(const VecQ& q, const VecD& v, const VecN& tau_Nm) const;
  /// The motor torque that moves the pulleys with no cable load, eq. (2)
  /// with T = 0: J betadd + C betad - tau_f(betad), N m, for pulley rates
  /// betad (rad/s) and accelerations betadd (rad/s^2).
  VecN pulleyTorques(const VecN& betad_radps, const VecN& betadd_radps2) const;
  /// eq. (4): the tensions that motor torques tau (N m) leave at pulley rates
  /// betad (rad/s) and accelerations betadd (rad/s^2),
  ///   T = R^-1 (tau + tau_f(betad) - J betadd - C betad), N.
  /// Negative where the cable would have to push (no pos() of eq. 3).
  VecN tensionsFromTorques(const VecN& tau_Nm, const VecN& betad_radps, const VecN& betadd_radps2) const;
  /// The inverse of eq. (4): tau = R T + J betadd + C betad - tau_f(betad),
  /// N m, for tensions T (N).
  VecN torquesFromTensions(const VecN& T_N, const VecN& betad_radps, const VecN& betadd_radps2) const;
  /// tau_f_i = -tau_c_i tanh(betad_i / w_s_i), N m (zeros when !hasFriction()).
  VecN frictionTorques(const VecN& betad_radps) const;
  /// Power dissipated by friction, -tau_f . betad = sum tau_c tanh(betad / w_s) betad >= 0, W.
  double frictionPower(const VecN& betad_radps) const;

  // ---- Estimation (robot_estimation.cpp): the pose and velocity from the encoders.
  /// v from betad by least squares on betad = dbeta/dq v (eq. 8).
  VecD velocityFromRates(const VecQ& q, const VecN& betad_radps) const;
  /// Forward kinematics from cable lengths: the least-squares pose,
  /// min sum (L_i(q) - L_i)^2.
  /// Point mass (Williams and Gallina, 2001): started from the closed-form
  /// linear solution and refined by Gauss-Newton; the seed is not used and
  /// the status is Ok. With tangent exits the linear system (of centre
  /// distances |X - A_i|) only starts it: the distances sqrt(l_i^2 + r_i^2)
  /// it is given are corrected by the wrapped angles at its solution a few
  /// times, then Gauss-Newton on the path lengths.
  /// Platform: Gauss-Newton from `seed`, the status saying when it did not
  /// converge or the solution is not locally unique. A momentless platform's
  /// theta is not observable: it is returned as the seed's, X as the point
  /// mass's.
  PoseEstimate estimatePose(const VecN& lengths_m, const VecQ& seed) const;

 private:
  /// Cable i's exit geometry for its attachment point P (m).
  ExitGeometry exitAt(int i, const Vec2& P_m) const { return exitGeometry(m_exits[static_cast<std::size_t>(i)], P_m); }
  /// Throws std::invalid_argument unless q has poseSize() coordinates.
  void requirePose(const VecQ& q, const char* function) const;
  /// Throws std::invalid_argument unless the d-vector x (named `what`) has
  /// dofs() coordinates.
  void requireDofs(const VecD& x, const char* what, const char* function) const;
  /// Tangent exits: true when every attachment point of q lies outside its
  /// drum (where L(q) is defined); always true for centre exits.
  bool outsideDrums(const VecQ& q) const;

  /// L_i for cable i attached at P (m): |P - A_i|, or the path length of its
  /// exit when the robot has tangent exits.
  double cableLength(int i, const Vec2& P_m) const;
  /// u_i for cable i attached at P (m): from its anchor, or from its
  /// tangent point when the robot has tangent exits.
  Vec2 unitVector(int i, const Vec2& P_m) const;
  /// u_i and d/dt u_i = (I - u_i u_i^T) Pd / l_i for P moving at Pd (m/s).
  void unitVectorAndRate(int i, const Vec2& P_m, const Vec2& Pd_mps, Vec2& u, Vec2& ud) const;

  // The point mass's terms at X, in fixed 2-sized arithmetic
  // (robot_kinematics.cpp): L, the rows u_i^T, eq. (9) and its rate.
  VecN pointLengths(const Vec2& X) const;
  MatN2 pointUnitVectors(const Vec2& X) const;
  MatN2 pointDBetadX(const Vec2& X) const;
  MatN2 pointDBetadXDot(const Vec2& X, const Vec2& Xd) const;
  /// The point mass's forward kinematics (estimatePose).
  Vec2 pointForwardKinematics(const VecN& lengths_m) const;
  /// A platform's Gauss-Newton on sum (L_i(q) - L_i)^2 from `seed` (estimatePose).
  PoseEstimate gaussNewton(const VecN& lengths_m, const VecQ& seed) const;

  RobotParams m_params;
  VecN m_r, m_J, m_c, m_L0, m_tauc, m_ws;
  std::vector<CableExit> m_exits;  ///< one per cable (the drum centre is A_i)
  bool m_tangent = false;          ///< some cable has a tangent exit
  bool m_hasFriction = false;
  bool m_momentless = false;
  double m_reach = 0;  ///< a platform's largest |b_i|, m (0: momentless)
  Eigen::MatrixXd m_fkLinear;  ///< pseudo-inverse of the point mass's linear FK system
};

}  // namespace cddr
