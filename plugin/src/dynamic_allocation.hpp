// Dynamic allocation (Allocation::Dynamic): the tensions and motor torques
// that give the end effector (point mass or rigid platform) a commanded
// acceleration through the pulley dynamics, within the tension and torque
// limits. Internal to the plugin; used by allocateDynamic
// (controller_stages.cpp).
#pragma once

#include "cddr/controller.hpp"

#include "dense_qp.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace cddr::detail {

// The dynamic allocation at one instant (ControllerParams::Allocation::Dynamic),
// for a pose of Rows = 2 (the point mass, q = X) or Rows = 3 (a rigid
// platform, q = {x y theta}) coordinates. For an acceleration a (m/s^2[,
// rad/s^2]):
//   the cable wrench the rigid body needs (eq. 1 and 5; for a platform the
//   Newton-Euler form with M_r = diag(m, m, I_G)):
//     S T = M_r a - W_known,  W_known = {m g + F_ext[; 0]};
//   the pulley torque that accelerates, damps and overcomes the friction of
//   the pulleys, eq. (2) with eq. (8): b(a) = J betadd(a) + C betad - tau_f(betad)
//   (Robot::pulleyTorques), betadd(a) = dbeta/dq a + d/dt(dbeta/dq) qd
//   (betad: the measured rates);
//   motor torques tau = R T + b(a) (eq. 4 inverted, Robot::torquesFromTensions);
//   limits T_min <= T_i <= T_max and tau_min <= tau_i <= tau_max.
// Rows = 2 serves the point mass and a momentless platform (no moment arm,
// Robot::momentless()), whose cables see only X: the first two columns of
// the robot's Jacobians and d-vectors. Where the two row counts compute a
// term in a different order of operations, each keeps its own (the comments
// say which), so that the point mass's arithmetic is the 2-row one of eq. (11').
template <int Rows>
class DynamicAllocation {
 public:
  static_assert(Rows == 2 || Rows == 3, "a pose has 2 (point mass) or 3 (platform) coordinates");
  using VecW = Eigen::Matrix<double, Rows, 1>;                ///< a pose-sized vector
  using MatS = Eigen::Matrix<double, Rows, Eigen::Dynamic>;   ///< S, Rows x n
  using MatNR = Eigen::Matrix<double, Eigen::Dynamic, Rows>;  ///< dbeta/dq, n x Rows

  struct Solution {
    VecW qdd = VecW::Zero();  ///< the acceleration delivered, m/s^2[, rad/s^2]
    VecW W = VecW::Zero();    ///< S T, N[, N m]
    VecN T, tau;              ///< N, N m
    AllocationStatus status = AllocationStatus::SolverFailed;
    bool conflict = false;    ///< some cable had no tension within both limits
    bool ok() const { return status == AllocationStatus::Optimal && !conflict; }
  };

  /// S: the first Rows rows of S(q) (Robot::structureMatrix); q and v the
  /// estimated pose and velocity (the robot's sizes), betad the measured
  /// pulley rates (rad/s).
  DynamicAllocation(const Robot& robot, const ControllerParams& params, const TensionLimits& limits,
                    const MatS& S, const VecQ& q, const VecD& v, const VecN& betad)
      : m_robot(robot), m_params(params), m_limits(limits), m_S(S), m_n(robot.numCables()),
        m_inertia(robot.rigidInertia().head<Rows>()),
        m_known(robot.knownWrench().head<Rows>()),
        m_dBeta(robot.dBetadq(q).leftCols<Rows>()),
        m_betaddVelocity(MatNR(robot.dBetadqDot(q, v).leftCols<Rows>()) * VecW(v.head<Rows>())),
        m_wrenchWeight(wrenchWeight(m_inertia)),
        m_betad(betad) {}

  /// Minimum-norm tensions for acceleration a: the torque limits become
  /// per-cable tension bounds (tau_lim - b_i(a)) / r_i.
  Solution forAcceleration(const TensionAllocator& allocator, const VecW& a) const {
    Solution sol;
    sol.qdd = a;
    sol.W = m_inertia.cwiseProduct(a) - m_known;
    const VecN b = pulleyTorque(a);
    VecN lower = VecN::Constant(m_n, m_limits.min_N), upper = VecN::Constant(m_n, m_limits.max_N);
    for (int i = 0; i < m_n; ++i) {
      const double ri = m_robot.radii()[i];
      lower[i] = std::max(lower[i], (m_params.tau_min_Nm - b[i]) / ri);  // -inf when tau_min = -inf
      upper[i] = std::min(upper[i], (m_params.tau_max_Nm - b[i]) / ri);  // +inf when tau_max = +inf
      if (lower[i] > upper[i]) {
        // No tension in [T_min, T_max] is reachable within the torque limits:
        // the motor limit is physical, so take the reachable tension closest
        // to the tension range.
        sol.conflict = true;
        lower[i] = upper[i] = upper[i] < m_limits.min_N ? upper[i] : lower[i];
      }
    }
    const AllocationResult alloc = allocator.allocate(m_S, sol.W, lower, upper);
    sol.status = alloc.status;
    sol.T = alloc.tensions_N;
    sol.tau = m_robot.torquesFromTensions(sol.T, m_betad, betadd(a));
    return sol;
  }

  /// The acceleration closest to a_law that the limits can deliver. In the
  /// tensions T the acceleration is a(T) = M_r^-1 (S T + W_known), so the
  /// torques are affine in T, tau(T) = (R + B) T + b0, and the problem is
  ///   minimise 1/2 ||D (S T - W_law)||^2 + eps/2 ||T||^2
  ///   subject to T_min <= T <= T_max, tau_min <= tau(T) <= tau_max,
  /// with W_law = M_r a_law - W_known and D the wrench weight (identity for
  /// the point mass; wrenchWeight says why the moment row is weighted by
  /// 1/k_G for a platform), a strictly convex QP (eps breaks ties towards
  /// least tension), solved
  /// exactly from a feasible start: the tensions of a = 0 when the limits
  /// allow it, else the end of a phase-1 QP that minimises the violation.
  /// Status Infeasible when no tensions satisfy all the limits (the caller
  /// then keeps its own result).
  Solution closestFeasible(const TensionAllocator& allocator, const VecW& a_law) const {
    const VecN R = m_robot.radii();
    const Eigen::MatrixXd B = pulleyTorquePerTension();  // db/dT, m
    const Eigen::MatrixXd RB = Eigen::MatrixXd(R.asDiagonal()) + B;
    // b(a(T)) = b(0) + B T + J dbeta/dq M_r^-1 W_known = B T + b0
    const VecN b0 = pulleyTorque(VecW::Zero()) + pulleyTorqueOfKnownWrench();
    // Rows A T >= lo: the tension limits first, then the torque limits.
    std::vector<Eigen::RowVectorXd> rows;
    std::vector<double> rhs;
    for (int i = 0; i < m_n; ++i) {
      const Eigen::RowVectorXd e = Eigen::RowVectorXd::Unit(m_n, i);
      rows.push_back(e), rhs.push_back(m_limits.min_N);
      if (std::isfinite(m_limits.max_N)) rows.push_back(-e), rhs.push_back(-m_limits.max_N);
    }
    const Eigen::Index tensionRows = static_cast<Eigen::Index>(rows.size());
    for (int i = 0; i < m_n; ++i) {
      if (std::isfinite(m_params.tau_min_Nm))
        rows.push_back(RB.row(i)), rhs.push_back(m_params.tau_min_Nm - b0[i]);
      if (std::isfinite(m_params.tau_max_Nm))
        rows.push_back(-RB.row(i)), rhs.push_back(b0[i] - m_params.tau_max_Nm);
    }
    Eigen::MatrixXd A(static_cast<Eigen::Index>(rows.size()), m_n);
    Eigen::VectorXd lo(static_cast<Eigen::Index>(rows.size()));
    for (size_t k = 0; k < rows.size(); ++k) A.row(k) = rows[k], lo[k] = rhs[k];

    Solution sol;
    sol.status = AllocationStatus::Optimal;
    VecN T0;
    const Solution rest = forAcceleration(allocator, VecW::Zero());
    if (rest.ok()) {
      T0 = rest.T;
    } else {
      // No a = 0 within the limits: start from the least violation of the
      // tension limits that the (physical) torque limits allow. When that
      // violation is not zero, no tensions meet every limit: the tension
      // limits are relaxed by it (the cables stay as close to taut within
      // [T_min, T_max] as the motors allow) and the status says so.
      VecN violation;
      if (!leastTensionViolation(A, lo, tensionRows, RB, b0, T0, violation)) {
        sol.status = AllocationStatus::SolverFailed;
        return sol;
      }
      if (violation.maxCoeff() > kViolationTol_N) {
        lo.head(tensionRows) -= violation;
        sol.status = AllocationStatus::Infeasible;
      }
    }
    // D S and D W_law (D = I for the point mass: multiplying by 1 is exact).
    const MatS DS = m_wrenchWeight.asDiagonal() * m_S;
    const VecW DW_law = m_wrenchWeight.cwiseProduct(m_inertia.cwiseProduct(a_law) - m_known);
    const Eigen::MatrixXd StS = DS.transpose() * DS;
    const double eps = 1e-9 * std::max(1.0, StS.trace());  // tie-break weight, dimensionless
    const Eigen::MatrixXd H = StS + eps * Eigen::MatrixXd::Identity(m_n, m_n);
    const detail::DenseQpResult qp = detail::solveDenseQp(H, -DS.transpose() * DW_law, A, lo, T0);
    sol.T = qp.x;
    sol.W = m_S * sol.T;
    sol.qdd = (sol.W + m_known).cwiseQuotient(m_inertia);
    sol.tau = m_robot.torquesFromTensions(sol.T, m_betad, betadd(sol.qdd));
    if (!qp.optimal) sol.status = AllocationStatus::SolverFailed;
    return sol;
  }

  /// The size of an acceleration difference da in the metric closestFeasible
  /// minimises, m/s^2: ||D M_r da|| / m = sqrt(|da_X|^2 + (k_G da_theta)^2),
  /// the translational size plus theta's at the radius of gyration (the
  /// 2-norm |da| for 2 rows).
  double accelerationNorm(const VecW& da) const {
    VecW k = VecW::Ones();
    if constexpr (Rows == 3) k[2] = 1.0 / m_wrenchWeight[2];  // k_G, m
    return k.cwiseProduct(da).norm();
  }

 private:
  /// Round-off below which a tension limit counts as met, N.
  static constexpr double kViolationTol_N = 1e-9;

  /// Phase 1: T meeting the torque rows of A T >= lo (rows from tensionRows
  /// on) exactly, with the least violation v >= 0 of the tension rows:
  ///   minimise 1/2 ||v||^2 + eps/2 ||T||^2
  ///   subject to A_tension T + v >= lo_tension, A_torque T >= lo_torque, v >= 0,
  /// from the torques in the middle of their limits (or 1 N m inside a
  /// one-sided limit), T0 = (R + B)^-1 (tau0 - b0), v0 = the violation there.
  /// T receives the tensions and v the violation; false when the QP did not
  /// converge.
  bool leastTensionViolation(const Eigen::MatrixXd& A, const Eigen::VectorXd& lo, Eigen::Index tensionRows,
                             const Eigen::MatrixXd& RB, const VecN& b0, VecN& T, VecN& v) const {
    const Eigen::Index m = A.rows(), n = A.cols(), k = tensionRows;
    const double lo_tau = m_params.tau_min_Nm, hi_tau = m_params.tau_max_Nm;
    const double tau0 = std::isfinite(lo_tau) && std::isfinite(hi_tau) ? 0.5 * (lo_tau + hi_tau)
                        : std::isfinite(lo_tau)                         ? lo_tau + 1.0
                        : std::isfinite(hi_tau)                         ? hi_tau - 1.0
                                                                        : 0.0;
    Eigen::VectorXd z0(n + k);
    z0.head(n) = RB.partialPivLu().solve(VecN::Constant(n, tau0) - b0);
    z0.tail(k) = (lo.head(k) - A.topRows(k) * z0.head(n)).cwiseMax(0.0);
    Eigen::MatrixXd H = Eigen::MatrixXd::Identity(n + k, n + k);
    H.topLeftCorner(n, n) *= 1e-12;  // tie-break; biases v by ~1e-12 T, far below kViolationTol_N
    Eigen::MatrixXd A1 = Eigen::MatrixXd::Zero(m + k, n + k);
    A1.topLeftCorner(m, n) = A;
    A1.topRightCorner(k, k).setIdentity();
    A1.bottomRightCorner(k, k).setIdentity();
    Eigen::VectorXd lo1 = Eigen::VectorXd::Zero(m + k);
    lo1.head(m) = lo;
    const detail::DenseQpResult qp = detail::solveDenseQp(H, Eigen::VectorXd::Zero(n + k), A1, lo1, z0);
    T = qp.x.head(n);
    // Margin of round-off so that T is feasible for the relaxed rows.
    v = (lo.head(k) - A.topRows(k) * T).cwiseMax(0.0).array() + (qp.x.tail(k).maxCoeff() > 0 ? 1e-12 : 0.0);
    return qp.optimal;
  }

  /// eq. (8): betadd(a) = dbeta/dq a + d/dt(dbeta/dq) qd, rad/s^2.
  VecN betadd(const VecW& a) const { return m_dBeta * a + m_betaddVelocity; }
  /// b(a) = J betadd(a) + C betad - tau_f(betad), N m.
  VecN pulleyTorque(const VecW& a) const { return m_robot.pulleyTorques(m_betad, betadd(a)); }

  /// B = db/dT = J dbeta/dq M_r^-1 S, m (n x n). With 2 rows M_r = m I and
  /// the product is divided by m last; with 3 rows M_r^-1 is applied inside.
  Eigen::MatrixXd pulleyTorquePerTension() const {
    const auto J = m_robot.inertias().asDiagonal();
    if constexpr (Rows == 2) {
      return J * m_dBeta * m_S / m_inertia[0];
    } else {
      return J * m_dBeta * m_inertia.cwiseInverse().asDiagonal() * m_S;
    }
  }
  /// J dbeta/dq M_r^-1 W_known, N m: the pulley torque of the acceleration the
  /// known wrench alone gives (the same orders of operations as B).
  VecN pulleyTorqueOfKnownWrench() const {
    if constexpr (Rows == 2) {
      return m_robot.inertias().cwiseProduct(m_dBeta * m_known) / m_inertia[0];
    } else {
      return m_robot.inertias().cwiseProduct(m_dBeta * m_known.cwiseQuotient(m_inertia));
    }
  }

  /// D, the weight of the wrench rows in closestFeasible's objective: 1 on
  /// the force rows and 1/k_G on the moment row, k_G = sqrt(I_G / m) the
  /// platform's radius of gyration (m). Then ||D (S T - W_law)||^2 =
  /// m (a - a_law)^T M_r (a - a_law): the distance between accelerations is
  /// the rigid body's kinetic metric, the one of Gauss's principle of least
  /// constraint (the accelerations a set of forces leaves closest to a_law
  /// in it are what the body itself would "choose"). It needs no length
  /// of the attachment layout (the reach would make the trade between a
  /// force error and a moment error change when attachments move while the
  /// body, and so what an acceleration error costs, stays the same), it
  /// keeps the theta row in force units (N m / m = N), and for 2 rows it is
  /// the identity: the objective m^2 |a - a_law|^2.
  static VecW wrenchWeight(const VecW& inertia) {
    VecW D = VecW::Ones();
    if constexpr (Rows == 3) D[2] = 1.0 / std::sqrt(inertia[2] / inertia[0]);
    return D;
  }

  const Robot& m_robot;
  const ControllerParams& m_params;
  const TensionLimits& m_limits;
  const MatS& m_S;
  int m_n;
  VecW m_inertia;        ///< M_r = diag(m, m[, I_G]): kg, kg[, kg m^2]
  VecW m_known;          ///< W_known = {m g + F_ext[; 0]}, N[, N m]
  MatNR m_dBeta;         ///< dbeta/dq, rad/m[, rad/rad]
  VecN m_betaddVelocity; ///< d/dt(dbeta/dq) qd, rad/s^2
  VecW m_wrenchWeight;   ///< D of closestFeasible: 1, 1[, 1/k_G in 1/m]
  const VecN& m_betad;   ///< the measured rates, rad/s
};

}  // namespace cddr::detail
