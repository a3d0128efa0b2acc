// The tension-allocation QP of allocator.hpp as an Ipopt TNLP (the callbacks
// Ipopt calls: sizes, bounds, the objective 1/2 ||T||^2, its gradient T, the
// constraints S T = W (eq. 5) and their constant Jacobian S, the Hessian I).
// Used by allocator_ipopt.cpp only.
#pragma once

#include "allocator_bounds.hpp"
#include "allocator_continuation.hpp"
#include "allocator_rank.hpp"

#include <IpTNLP.hpp>

#include <Eigen/Dense>

#include <exception>
#include <vector>

namespace cddr::ipopt_detail {

using detail::MatR;
using detail::StructureMatrixR;
using detail::VecR;
using Ipopt::Index;
using Ipopt::Number;

/// Ipopt treats bounds >= nlp_upper_bound_inf (default 1e19) as absent.
constexpr double kIpoptInfinity = 2e19;

/// The QP as an Ipopt TNLP with R equality constraints S T = W. Problem data
/// are set by setProblem() before each solve; the callbacks never throw (any
/// exception is stored and rethrown by the caller after OptimizeTNLP returns).
template <int R>
class TensionQp final : public Ipopt::TNLP {
 public:
  /// Per-cable bounds lower_i <= T_i <= upper_i (N; upper may be +inf).
  void setProblem(const StructureMatrixR<R>* S, const VecR<R>& W, const Eigen::VectorXd& lower,
                  const Eigen::VectorXd& upper) {
    m_S = S;
    m_W = W;
    m_lo = lower;
    m_hi = upper;
    m_error = nullptr;
    m_have_solution = false;
    m_iterations = 0;
    m_T = lower;
    m_seed = nullptr;
  }

  /// Starting point for the next solve only (warm-start options on): primal
  /// x, bound multipliers z_L, z_U and constraint multipliers lambda.
  struct Seed {
    Eigen::VectorXd x, z_L, z_U;
    VecR<R> lambda;
  };
  void setSeed(const Seed* seed) { m_seed = seed; }

  std::exception_ptr error() const { return m_error; }
  bool haveSolution() const { return m_have_solution; }
  const Eigen::VectorXd& tensions() const { return m_T; }
  int iterations() const { return m_iterations; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Index>(m_S->cols());
    m = R;
    nnz_jac_g = R * n;  // S is dense
    nnz_h_lag = n;      // Hessian of 1/2 ||T||^2 is the identity
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    return guarded([&] {
      for (Index i = 0; i < n; ++i) {
        x_l[i] = m_lo[i];
        x_u[i] = std::isfinite(m_hi[i]) ? m_hi[i] : kIpoptInfinity;
      }
      for (Index k = 0; k < m; ++k) g_l[k] = g_u[k] = m_W[k];  // S T = W
    });
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L,
                          Number* z_U, Index m, bool init_lambda, Number* lambda) override {
    return guarded([&] {
      if (m_seed != nullptr) {
        // Seeded solve (IpoptSettings::seed_from_exact): the point built by
        // IpoptAllocator::makeSeed(), itself a function of the input only.
        if (init_x) Eigen::Map<Eigen::VectorXd>(x, n) = m_seed->x;
        if (init_z) {
          Eigen::Map<Eigen::VectorXd>(z_L, n) = m_seed->z_L;
          Eigen::Map<Eigen::VectorXd>(z_U, n) = m_seed->z_U;
        }
        if (init_lambda)
          for (Index k = 0; k < m; ++k) lambda[k] = m_seed->lambda[k];
        return;
      }
      // The unconstrained least-norm tensions S^T (S S^T)^+ W, clamped to the
      // box: a function of the input only (no warm start from earlier calls).
      if (!init_x) return;
      const StructureMatrixR<R>& S = *m_S;
      const MatR<R> G = S * S.transpose();
      const VecR<R> nu = G.completeOrthogonalDecomposition().solve(m_W);
      for (Index i = 0; i < n; ++i) {
        const double t = S.col(i).dot(nu);
        x[i] = std::isfinite(t) ? std::min(std::max(t, m_lo[i]), m_hi[i]) : m_lo[i];
      }
    });
  }

  bool eval_f(Index n, const Number* x, bool /*new_x*/, Number& obj_value) override {
    obj_value = 0.5 * Eigen::Map<const Eigen::VectorXd>(x, n).squaredNorm();
    return true;
  }

  bool eval_grad_f(Index n, const Number* x, bool /*new_x*/, Number* grad_f) override {
    for (Index i = 0; i < n; ++i) grad_f[i] = x[i];
    return true;
  }

  bool eval_g(Index n, const Number* x, bool /*new_x*/, Index /*m*/, Number* g) override {
    Eigen::Map<VecR<R>> g_map(g);
    g_map.noalias() = *m_S * Eigen::Map<const Eigen::VectorXd>(x, n);
    return true;
  }

  bool eval_jac_g(Index n, const Number* /*x*/, bool /*new_x*/, Index /*m*/, Index /*nele_jac*/,
                  Index* iRow, Index* jCol, Number* values) override {
    // Row-major dense R x n Jacobian: dg_k/dT_i = S(k, i).
    for (Index k = 0; k < R; ++k) {
      for (Index i = 0; i < n; ++i) {
        const Index e = k * n + i;
        if (values == nullptr) {
          iRow[e] = k;
          jCol[e] = i;
        } else {
          values[e] = (*m_S)(k, i);
        }
      }
    }
    return true;
  }

  bool eval_h(Index n, const Number* /*x*/, bool /*new_x*/, Number obj_factor, Index /*m*/,
              const Number* /*lambda*/, bool /*new_lambda*/, Index /*nele_hess*/, Index* iRow,
              Index* jCol, Number* values) override {
    // Constraints are linear: the Lagrangian Hessian is obj_factor * I.
    for (Index i = 0; i < n; ++i) {
      if (values == nullptr) {
        iRow[i] = i;
        jCol[i] = i;
      } else {
        values[i] = obj_factor;
      }
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn /*status*/, Index n, const Number* x,
                         const Number* /*z_L*/, const Number* /*z_U*/, Index /*m*/,
                         const Number* /*g*/, const Number* /*lambda*/, Number /*obj_value*/,
                         const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* /*ip_cq*/) override {
    guarded([&] {
      if (x != nullptr && n == m_T.size()) {
        m_T = Eigen::Map<const Eigen::VectorXd>(x, n);
        m_have_solution = true;
      }
      if (ip_data != nullptr) m_iterations = ip_data->iter_count();
    });
  }

 private:
  /// Runs f, converting any exception into a stored exception_ptr and a
  /// `false` return (Ipopt then stops); exceptions never cross into Ipopt.
  template <class F>
  bool guarded(F&& f) noexcept {
    try {
      f();
      return true;
    } catch (...) {
      if (!m_error) m_error = std::current_exception();
      return false;
    }
  }

  const StructureMatrixR<R>* m_S = nullptr;  // eq. (6); owned by the caller of allocate()
  VecR<R> m_W = VecR<R>::Zero();                  // N (N m for a moment row)
  Eigen::VectorXd m_lo;                           // N, per cable
  Eigen::VectorXd m_hi;                           // N, per cable, may be +inf
  Eigen::VectorXd m_T;                            // N, Ipopt's final iterate
  int m_iterations = 0;
  bool m_have_solution = false;
  std::exception_ptr m_error;
  const Seed* m_seed = nullptr;  // owned by the caller of allocate()
};

}  // namespace cddr::ipopt_detail
