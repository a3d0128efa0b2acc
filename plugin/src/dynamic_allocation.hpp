// Dynamic allocation (Allocation::Dynamic): the tensions and motor torques
// that give the point mass a commanded acceleration through the pulley
// dynamics, within the tension and torque limits. Internal to the plugin;
// used by allocateDynamic (controller_stages.cpp).
#pragma once

#include "cddr/controller.hpp"

#include "dense_qp.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace cddr::detail {

// The dynamic allocation at one instant (ControllerParams::Allocation::Dynamic).
// For a Cartesian acceleration a (m/s^2):
//   the cable force the point mass needs (eq. 1 and 5): S T = m a - m g - F_ext;
//   the pulley torque that accelerates, damps and overcomes the friction of
//   the pulleys, eq. (2) with eq. (8): b(a) = J betadd(a) + C betad - tau_f(betad)
//   (Robot::pulleyTorques), betadd(a) = dbeta/dX a + d/dt(dbeta/dX) Xd
//   (betad: the measured rates);
//   motor torques tau = R T + b(a) (eq. 4 inverted, Robot::torquesFromTensions);
//   limits T_min <= T_i <= T_max and tau_min <= tau_i <= tau_max.
class DynamicAllocation {
 public:
  struct Solution {
    Vec2 Xdd = Vec2::Zero();  ///< the acceleration delivered, m/s^2
    Vec2 W = Vec2::Zero();    ///< S T, N
    VecN T, tau;              ///< N, N m
    AllocationStatus status = AllocationStatus::SolverFailed;
    bool conflict = false;    ///< some cable had no tension within both limits
    bool ok() const { return status == AllocationStatus::Optimal && !conflict; }
  };

  DynamicAllocation(const Robot& robot, const ControllerParams& params, const TensionLimits& limits,
                    const Mat2N& S, const Vec2& X, const Vec2& Xd, const VecN& betad)
      : m_robot(robot), m_params(params), m_limits(limits), m_S(S), m_n(robot.numCables()),
        m_mass(robot.params().mass_kg),
        m_known(robot.knownForce()),
        m_dBeta(robot.dBetadX(X)),
        m_betaddVelocity(robot.dBetadXDot(X, Xd) * Xd),
        m_betad(betad) {}

  /// Minimum-norm tensions for acceleration a: the torque limits become
  /// per-cable tension bounds (tau_lim - b_i(a)) / r_i.
  Solution forAcceleration(const TensionAllocator& allocator, const Vec2& a) const {
    Solution sol;
    sol.Xdd = a;
    sol.W = m_mass * a - m_known;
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
  /// tensions T the acceleration is a(T) = (S T + m g + F_ext) / m, so the
  /// torques are affine in T, tau(T) = (R + B) T + b0, and the problem is
  ///   minimise 1/2 ||S T - W_law||^2 + eps/2 ||T||^2
  ///   subject to T_min <= T <= T_max, tau_min <= tau(T) <= tau_max,
  /// a strictly convex QP (eps breaks ties towards least tension), solved
  /// exactly from a feasible start: the tensions of a = 0 when the limits
  /// allow it, else the end of a phase-1 QP that minimises the violation.
  /// Status Infeasible when no tensions satisfy all the limits (the caller
  /// then keeps its own result).
  Solution closestFeasible(const TensionAllocator& allocator, const Vec2& a_law) const {
    const VecN R = m_robot.radii();
    const Eigen::MatrixXd B = m_robot.inertias().asDiagonal() * m_dBeta * m_S / m_mass;  // db/dT, m
    const Eigen::MatrixXd RB = Eigen::MatrixXd(R.asDiagonal()) + B;
    // b(a(T)) = b(0) + B T + J dbeta/dX (m g + F_ext) / m = B T + b0
    const VecN b0 = pulleyTorque(Vec2::Zero()) + m_robot.inertias().cwiseProduct(m_dBeta * m_known) / m_mass;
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
    const Solution rest = forAcceleration(allocator, Vec2::Zero());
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
    const Vec2 W_law = m_mass * a_law - m_known;
    const Eigen::MatrixXd StS = m_S.transpose() * m_S;
    const double eps = 1e-9 * std::max(1.0, StS.trace());  // tie-break weight, dimensionless
    const Eigen::MatrixXd H = StS + eps * Eigen::MatrixXd::Identity(m_n, m_n);
    const detail::DenseQpResult qp = detail::solveDenseQp(H, -m_S.transpose() * W_law, A, lo, T0);
    sol.T = qp.x;
    sol.W = m_S * sol.T;
    sol.Xdd = (sol.W + m_known) / m_mass;
    sol.tau = m_robot.torquesFromTensions(sol.T, m_betad, betadd(sol.Xdd));
    if (!qp.optimal) sol.status = AllocationStatus::SolverFailed;
    return sol;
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

  /// eq. (8): betadd(a) = dbeta/dX a + d/dt(dbeta/dX) Xd, rad/s^2.
  VecN betadd(const Vec2& a) const { return m_dBeta * a + m_betaddVelocity; }
  /// b(a) = J betadd(a) + C betad - tau_f(betad), N m.
  VecN pulleyTorque(const Vec2& a) const { return m_robot.pulleyTorques(m_betad, betadd(a)); }

  const Robot& m_robot;
  const ControllerParams& m_params;
  const TensionLimits& m_limits;
  const Mat2N& m_S;
  int m_n;
  double m_mass;
  Vec2 m_known;          ///< m g + F_ext, N
  MatN2 m_dBeta;         ///< dbeta/dX, rad/m
  VecN m_betaddVelocity; ///< d/dt(dbeta/dX) Xd, rad/s^2
  const VecN& m_betad;   ///< the measured rates, rad/s
};

}  // namespace cddr::detail
