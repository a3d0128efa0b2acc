// The planar CDDR of the paper (Williams, Part II, Sec. 2-3): kinematics and
// the terms of the Cartesian dynamics model, eq. (1)-(11).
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
// default) the model is the paper's and both plants are unchanged bit for bit.
// Coupled through taut cables the threshold is that of the whole system: at
// the centroid of the equilateral triangle, moving pulley 1 turns pulleys 2
// and 3 by half as much the other way, so its extra torque must exceed 2 tau_c.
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
// q = X, and every pose function below then returns exactly the point-mass
// function's value):
//   P_i    = X + R(theta) b_i      attachment point of cable i, m
//   w_i    = dP_i/dtheta = E R b_i (E: rotation by +90 degrees), m/rad
//   L_i    = |P_i - A_i|,  u_i = (P_i - A_i) / L_i
//   dL/dq  = rows [u_i^T, u_i . w_i]                     (n x d, m/m and m/rad)
//   S      = -(dL/dq)^T: 3 x n, columns [-u_i; (R b_i) x (-u_i)], the force
//            and the moment (N m per N) of a unit tension; S T = {F; M}
//            (virtual work: T . dL = -(S T) . dq)
//   dbeta/dq = -R^-1 dL/dq                               (eq. 9 generalised)
//   M(q)   = diag(m, m, I_G) + S R^-1 J dbeta/dq         (eq. 11a' generalised)
//   N(q,qd)= S R^-1 (J d/dt(dbeta/dq) qd + C dbeta/dq qd - tau_f)   (eq. 11b')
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
// dbeta/dq = -R^-1 dL/dq, M(q) and N(q, qd); in d/dt u_i = (I - u_i u_i^T)
// dP_i/dt / l_i the divisor is the FREE length l_i. beta = 0 at q = 0
// still: L0_i = L_i(P_i(0)), and r_i beta_i = L0_i - L_i. The attachment
// must stay outside its drum (|P_i - A_i| > r_i); the functions below throw
// std::invalid_argument (from exitGeometry) where it does not. With centre
// exits every function returns bit for bit what it returned before exits
// existed.
#pragma once

#include "cddr/geometry.hpp"
#include "cddr/pulley_exit.hpp"

#include <Eigen/Core>

#include <cmath>
#include <optional>
#include <type_traits>
#include <vector>

namespace cddr {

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

/// The outcome of forward kinematics for a platform (estimatePose).
enum class PoseStatus {
  Ok,            ///< converged to a pose whose cable Jacobian has full rank
  NotConverged,  ///< Gauss-Newton did not converge from the seed
  Singular       ///< the cable Jacobian is (nearly) rank-deficient at the
                 ///< solution: the pose is not locally unique
};
const char* toString(PoseStatus status);

struct PoseEstimate {
  VecQ q;                        ///< the pose, size dofs() (m, m[, rad])
  PoseStatus status = PoseStatus::Ok;
  int iterations = 0;
  double residual_m = 0;         ///< rms of L(q) - L over the cables, m
  double rcond = 1;              ///< sigma_min / sigma_max of dL/dq (theta column in m)
};

/// The smooth Coulomb friction torque of one pulley,
/// tau_f = -tau_c tanh(betad / w_s), N m (tau_c N m, w_s rad/s, betad rad/s).
inline double coulombFrictionTorque(double coulomb_Nm, double speed_radps, double betad_radps) {
  return -coulomb_Nm * std::tanh(betad_radps / speed_radps);
}

namespace detail {
/// An Eigen expression of a fixed 2-vector (X + e, Vec2::Zero(), ...): the
/// point-mass overloads below take these, so that they are not ambiguous
/// with the pose overloads (a VecQ converts from either).
template <class D>
using IfVec2Expr = std::enable_if_t<D::RowsAtCompileTime == 2 && D::ColsAtCompileTime == 1, int>;
}  // namespace detail

/// Kinematics and dynamics terms of one robot. Immutable after construction;
/// every method is a pure function of its arguments.
class Robot {
 public:
  /// Throws std::invalid_argument naming the parameter and value when
  /// n < 3, sizes disagree, or a value is non-physical or not finite.
  explicit Robot(RobotParams params);

  int numCables() const { return static_cast<int>(m_params.anchors_m.size()); }
  /// d: 2 for the point mass (x, y), 3 for a platform (x, y, theta).
  int dofs() const { return m_params.platform ? 3 : 2; }
  bool hasPlatform() const { return m_params.platform.has_value(); }
  /// True for a platform whose attachments all sit at its centre of mass:
  /// the cables exert no moment (the moment row of S is zero) and theta is
  /// neither controlled nor observable; it translates as a point mass.
  bool momentless() const { return m_momentless; }
  /// q = (x, y) or (x, y, theta) for this robot, m and rad.
  VecQ pose(const Vec2& X, double theta_rad = 0.0) const;
  /// Inertia of the pose coordinates, diag(m, m[, I_G]): kg, kg[, kg m^2].
  VecQ rigidInertia() const;
  const RobotParams& params() const { return m_params; }
  const VecN& radii() const { return m_r; }     ///< r_i, m
  const VecN& inertias() const { return m_J; }  ///< J_i, kg m^2
  const VecN& dampings() const { return m_c; }  ///< c_i, N m s
  const VecN& coulombTorques() const { return m_tauc; }  ///< tau_c_i, N m
  const VecN& coulombSpeeds() const { return m_ws; }     ///< w_s_i, rad/s
  /// True when some pulley has tau_c > 0 (otherwise friction is skipped).
  bool hasFriction() const { return m_hasFriction; }
  /// tau_f_i = -tau_c_i tanh(betad_i / w_s_i), N m (zeros when !hasFriction()).
  VecN frictionTorques(const VecN& betad_radps) const;
  /// Power dissipated by friction, -tau_f . betad = sum tau_c tanh(betad / w_s) betad >= 0, W.
  double frictionPower(const VecN& betad_radps) const;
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

  // ---- The point mass (eq. 6-11); a platform's robot throws
  // std::logic_error from these (use the pose functions below).
  VecN cableLengths(const Vec2& X) const;              ///< L_i, m
  MatN2 unitVectors(const Vec2& X) const;              ///< rows u_i^T
  Mat2N structureMatrix(const Vec2& X) const;          ///< S, eq. (6)
  VecN pulleyAngles(const Vec2& X) const;              ///< beta, eq. (7), rad
  MatN2 dBetadX(const Vec2& X) const;                  ///< eq. (9), rad/m
  MatN2 dBetadXDot(const Vec2& X, const Vec2& Xd) const;  ///< d/dt of eq. (9), rad/(m s)

  Mat2 massMatrix(const Vec2& X) const;                ///< M, eq. (11a'), kg
  Vec2 nonlinearForce(const Vec2& X, const Vec2& Xd) const;  ///< N, eq. (11b'), N

  /// m g + F_ext, N: the known forces on the point mass other than the
  /// cables' (weight and environment force; zero in the paper, Sec. 5), so
  /// that m Xdd = S T + m g + F_ext (eq. 1 and 5).
  Vec2 knownForce() const;
  /// eq. (11') solved for the acceleration, m/s^2:
  ///   Xdd = M(X)^-1 (F - N(X, Xd) + m g + F_ext),
  /// where F = S R^-1 tau, N, is the motor torques as a Cartesian force
  /// (eq. 12 divided by r; F = S T when tau = R T).
  Vec2 acceleration(const Vec2& X, const Vec2& Xd, const Vec2& F_N) const;
  /// The same for motor torques tau, N m: F = S(X) R^-1 tau.
  Vec2 accelerationFromTorques(const Vec2& X, const Vec2& Xd, const VecN& tau_Nm) const;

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

  /// Forward kinematics from cable lengths (Williams and Gallina, 2001):
  /// least squares over all n cables, min sum (|X - A_i| - L_i)^2, started
  /// from the closed-form linear solution and refined by Gauss-Newton. With
  /// tangent exits the linear system (of centre distances |X - A_i|) only
  /// starts it: the distances sqrt(l_i^2 + r_i^2) it is given are corrected
  /// by the wrapped angles at its solution a few times, then Gauss-Newton on
  /// min sum (L_i(X) - L_i)^2.
  Vec2 forwardKinematics(const VecN& lengths_m) const;
  /// Cable lengths from encoder angles: L_i = L0_i - r_i beta_i.
  VecN lengthsFromAngles(const VecN& beta_rad) const;
  /// Xd from betad by least squares: betad = dbeta/dX Xd (eq. 8).
  Vec2 velocityFromRates(const Vec2& X, const VecN& betad_radps) const;

  /// True when X lies strictly inside the anchors' convex polygon with
  /// at least `margin_m` to every edge.
  bool isInside(const Vec2& X, double margin_m = 0.0) const;

  // ---- The same for a pose q of size dofs() (the platform notation above).
  // For the point mass each equals the Vec2 function above.
  Vec2 attachmentPoint(const VecQ& q, int i) const;     ///< P_i, m
  VecN cableLengths(const VecQ& q) const;               ///< L_i, m
  /// l_i, m: the free span from where the cable leaves its pulley to P_i
  /// (L_i for a centre exit; L_i - r_i phi_i for a tangent exit).
  VecN freeLengths(const VecQ& q) const;
  MatNQ lengthJacobian(const VecQ& q) const;            ///< dL/dq
  MatNQ lengthJacobianDot(const VecQ& q, const VecQ& qd) const;  ///< d/dt dL/dq
  MatQN structureMatrix(const VecQ& q) const;           ///< S = -(dL/dq)^T
  VecN pulleyAngles(const VecQ& q) const;               ///< beta, rad
  MatNQ dBetadq(const VecQ& q) const;                   ///< -R^-1 dL/dq
  MatNQ dBetadqDot(const VecQ& q, const VecQ& qd) const;
  MatQ massMatrix(const VecQ& q) const;                 ///< M(q)
  VecQ nonlinearForce(const VecQ& q, const VecQ& qd) const;  ///< N(q, qd)
  /// {m g + F_ext[; 0]}: the known wrench on the end effector, N[, N m].
  VecQ knownWrench() const;
  /// qdd = M(q)^-1 (W - N(q, qd) + known wrench), W = S R^-1 tau.
  VecQ acceleration(const VecQ& q, const VecQ& qd, const VecQ& W) const;
  VecQ accelerationFromTorques(const VecQ& q, const VecQ& qd, const VecN& tau_Nm) const;
  /// qd from betad by least squares on betad = dbeta/dq qd.
  VecQ velocityFromRates(const VecQ& q, const VecN& betad_radps) const;
  /// Forward kinematics from cable lengths: for the point mass
  /// forwardKinematics() (the seed is not used); for a platform Gauss-Newton
  /// on min sum (L_i(q) - L_i)^2 from `seed`, with the status saying when it
  /// did not converge or the solution is not locally unique. A momentless
  /// platform's theta is not observable: it is returned as the seed's.
  PoseEstimate estimatePose(const VecN& lengths_m, const VecQ& seed) const;

  // The point-mass functions for expressions of 2-vectors (see IfVec2Expr).
  template <class D, detail::IfVec2Expr<D> = 0>
  VecN cableLengths(const Eigen::MatrixBase<D>& X) const { return cableLengths(Vec2(X)); }
  template <class D, detail::IfVec2Expr<D> = 0>
  Mat2N structureMatrix(const Eigen::MatrixBase<D>& X) const { return structureMatrix(Vec2(X)); }
  template <class D, detail::IfVec2Expr<D> = 0>
  VecN pulleyAngles(const Eigen::MatrixBase<D>& X) const { return pulleyAngles(Vec2(X)); }
  template <class D, detail::IfVec2Expr<D> = 0>
  Mat2 massMatrix(const Eigen::MatrixBase<D>& X) const { return massMatrix(Vec2(X)); }
  template <class D, class E, detail::IfVec2Expr<D> = 0, detail::IfVec2Expr<E> = 0>
  Vec2 nonlinearForce(const Eigen::MatrixBase<D>& X, const Eigen::MatrixBase<E>& Xd) const {
    return nonlinearForce(Vec2(X), Vec2(Xd));
  }
  template <class D, class E, class F, detail::IfVec2Expr<D> = 0, detail::IfVec2Expr<E> = 0,
            detail::IfVec2Expr<F> = 0>
  Vec2 acceleration(const Eigen::MatrixBase<D>& X, const Eigen::MatrixBase<E>& Xd,
                    const Eigen::MatrixBase<F>& F_N) const {
    return acceleration(Vec2(X), Vec2(Xd), Vec2(F_N));
  }
  template <class D, class E, detail::IfVec2Expr<D> = 0, detail::IfVec2Expr<E> = 0>
  Vec2 accelerationFromTorques(const Eigen::MatrixBase<D>& X, const Eigen::MatrixBase<E>& Xd,
                               const VecN& tau_Nm) const {
    return accelerationFromTorques(Vec2(X), Vec2(Xd), tau_Nm);
  }
  template <class D, detail::IfVec2Expr<D> = 0>
  Vec2 velocityFromRates(const Eigen::MatrixBase<D>& X, const VecN& betad_radps) const {
    return velocityFromRates(Vec2(X), betad_radps);
  }

 private:
  void requirePointMass(const char* what) const;
  /// Cable i's exit geometry for its attachment point P (m).
  ExitGeometry exitAt(int i, const Vec2& P_m) const { return exitGeometry(m_exits[static_cast<std::size_t>(i)], P_m); }
  /// Tangent exits: true when every attachment point of q lies outside its
  /// drum (where L(q) is defined); always true for centre exits.
  bool outsideDrums(const VecQ& q) const;
  /// A platform's Gauss-Newton on sum (L_i(q) - L_i)^2 from `seed` (estimatePose).
  PoseEstimate gaussNewton(const VecN& lengths_m, const VecQ& seed) const;

  RobotParams m_params;
  VecN m_r, m_J, m_c, m_L0, m_tauc, m_ws;
  std::vector<CableExit> m_exits;  ///< one per cable (the drum centre is A_i)
  bool m_tangent = false;          ///< some cable has a tangent exit
  bool m_hasFriction = false;
  bool m_momentless = false;
  double m_reach = 0;  ///< a platform's largest |b_i|, m (0: momentless)
  Eigen::MatrixXd m_fkLinear;  ///< pseudo-inverse of the linear FK system
};

}  // namespace cddr
