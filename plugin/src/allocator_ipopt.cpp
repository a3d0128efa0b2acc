// IpoptAllocator: the tension-allocation QP of allocator.hpp handed to Ipopt
// (interior point), as a cross-check of ExactAllocator and as the paper's
// "real actuator torque calculation" done by a general NLP solver.
//
//     minimise   1/2 ||T||^2                      (same minimiser as ||T||^2)
//     subject to S T = W                          (eq. 5, F = S T; S from eq. 6)
//                T_min <= T_i <= T_max            (N)
//
// Status mapping (Ipopt's ApplicationReturnStatus -> AllocationStatus):
//   Solve_Succeeded, Solved_To_Acceptable_Level   -> Optimal
//   Infeasible_Problem_Detected                   -> Infeasible
//   anything else                                 -> SolverFailed (T = Ipopt's
//                                                    last iterate, clamped)
// For Infeasible the closest feasible tensions (least ||S T - W|| over the
// box, ties broken by least ||T||) are not taken from Ipopt's restoration
// phase, whose point is only locally least-infeasible and not least-norm:
// they come from the exact solver's lexicographic fallback (ExactAllocator),
// which computes exactly that point. The status stays Ipopt's verdict.
//
// Per-call cost and state: the IpoptApplication (options, journalist) and
// the TNLP object are created once per allocator and reused. Every
// OptimizeTNLP() call builds a fresh algorithm object and starts from the same
// input-derived point (no warm start), so results do not depend on call
// history. Because allocate() is const, those members are `mutable`; a mutex
// shared by all IpoptAllocator objects serialises the solves (the members are
// written during a solve, and the sequential MUMPS that Ipopt uses is not
// known to be re-entrant), so one allocator may be shared between threads.
#include "cddr/allocator.hpp"

#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpTNLP.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>

namespace cddr {
namespace {

using StructureMatrix = Eigen::Matrix<double, 2, Eigen::Dynamic>;
using Ipopt::Index;
using Ipopt::Number;

/// Ipopt treats bounds >= nlp_upper_bound_inf (default 1e19) as absent.
constexpr double kIpoptInfinity = 2e19;

/// The QP as an Ipopt TNLP. Problem data are set by setProblem() before each
/// solve; the callbacks never throw (any exception is stored and rethrown by
/// the caller after OptimizeTNLP returns).
class TensionQp final : public Ipopt::TNLP {
 public:
  void setProblem(const StructureMatrix* S, const Eigen::Vector2d& W, double t_min, double t_max) {
    m_S = S;
    m_W = W;
    m_t_min = t_min;
    m_t_max = t_max;
    m_error = nullptr;
    m_have_solution = false;
    m_iterations = 0;
    m_T.setConstant(S->cols(), t_min);
  }

  std::exception_ptr error() const { return m_error; }
  bool haveSolution() const { return m_have_solution; }
  const Eigen::VectorXd& tensions() const { return m_T; }
  int iterations() const { return m_iterations; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = static_cast<Index>(m_S->cols());
    m = 2;
    nnz_jac_g = 2 * n;  // S is dense
    nnz_h_lag = n;      // Hessian of 1/2 ||T||^2 is the identity
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    return guarded([&] {
      for (Index i = 0; i < n; ++i) {
        x_l[i] = m_t_min;
        x_u[i] = std::isfinite(m_t_max) ? m_t_max : kIpoptInfinity;
      }
      for (Index k = 0; k < m; ++k) g_l[k] = g_u[k] = m_W[k];  // S T = W
    });
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool /*init_z*/, Number* /*z_L*/,
                          Number* /*z_U*/, Index /*m*/, bool /*init_lambda*/,
                          Number* /*lambda*/) override {
    // The unconstrained least-norm tensions S^T (S S^T)^+ W, clamped to the
    // box: a function of the input only (no warm start from earlier calls).
    return guarded([&] {
      if (!init_x) return;
      const StructureMatrix& S = *m_S;
      const Eigen::Matrix2d G = S * S.transpose();
      const Eigen::Vector2d nu = G.completeOrthogonalDecomposition().solve(m_W);
      for (Index i = 0; i < n; ++i) {
        const double t = S.col(i).dot(nu);
        x[i] = std::isfinite(t) ? std::min(std::max(t, m_t_min), m_t_max) : m_t_min;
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
    Eigen::Map<Eigen::Vector2d> g_map(g);
    g_map.noalias() = *m_S * Eigen::Map<const Eigen::VectorXd>(x, n);
    return true;
  }

  bool eval_jac_g(Index n, const Number* /*x*/, bool /*new_x*/, Index /*m*/, Index /*nele_jac*/,
                  Index* iRow, Index* jCol, Number* values) override {
    // Row-major dense 2 x n Jacobian: dg_k/dT_i = S(k, i).
    for (Index k = 0; k < 2; ++k) {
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

  const StructureMatrix* m_S = nullptr;  // eq. (6); owned by the caller of allocate()
  Eigen::Vector2d m_W = Eigen::Vector2d::Zero();  // N
  double m_t_min = 0;                             // N
  double m_t_max = 0;                             // N, may be +inf
  Eigen::VectorXd m_T;                            // N, Ipopt's final iterate
  int m_iterations = 0;
  bool m_have_solution = false;
  std::exception_ptr m_error;
};

/// Serialises every Ipopt solve in the process (see file comment).
std::mutex& ipoptMutex() {
  static std::mutex mutex;
  return mutex;
}

std::string format(double value) {
  std::ostringstream os;
  os << value;
  return os.str();
}

class IpoptAllocator final : public TensionAllocator {
 public:
  IpoptAllocator(const TensionLimits& limits, const IpoptSettings& settings)
      : m_exact(makeExactAllocator(limits)),  // validates the limits
        m_limits(limits),
        m_settings(settings) {
    if (!(settings.tolerance > 0) || !std::isfinite(settings.tolerance))
      throw std::invalid_argument("allocator: ipopt tolerance = " + format(settings.tolerance) +
                                  " must be finite and > 0");
    if (settings.max_iterations < 1)
      throw std::invalid_argument("allocator: ipopt max_iterations = " +
                                  std::to_string(settings.max_iterations) + " must be >= 1");

    // No console journal at all, plus print_level 0 and the undocumented
    // "sb" option that suppresses the banner.
    m_app = new Ipopt::IpoptApplication(/*create_console_out=*/false);
    m_app->RethrowNonIpoptException(false);
    auto opts = m_app->Options();
    bool ok = true;
    ok &= opts->SetIntegerValue("print_level", 0);
    ok &= opts->SetStringValue("sb", "yes");
    ok &= opts->SetNumericValue("tol", settings.tolerance);
    ok &= opts->SetIntegerValue("max_iter", settings.max_iterations);
    ok &= opts->SetStringValue("hessian_constant", "yes");  // eval_h once
    ok &= opts->SetStringValue("jac_c_constant", "yes");    // S is constant per solve
    ok &= opts->SetStringValue("jac_d_constant", "yes");    // (no inequalities)
    ok &= opts->SetStringValue("mu_strategy", "adaptive");
    // Keep Ipopt's iterates inside the true box (its default relaxes bounds
    // by 1e-8 relative, which at 60 N breaks S T = W by ~1e-6 N once the
    // result is clipped back), and ask for the same accuracy on S T = W.
    ok &= opts->SetNumericValue("bound_relax_factor", 0.0);
    ok &= opts->SetNumericValue("constr_viol_tol", settings.tolerance);
    if (!ok) throw std::runtime_error("allocator: Ipopt rejected an option");
    // Empty file name: do not read an ipopt.opt from the working directory.
    if (m_app->Initialize("") != Ipopt::Solve_Succeeded)
      throw std::runtime_error("allocator: Ipopt failed to initialise");
    m_qp = new TensionQp();
  }

  AllocationResult allocate(const StructureMatrix& S, const Eigen::Vector2d& W) const override {
    AllocationResult result;
    const int n = static_cast<int>(S.cols());
    if (!S.allFinite() || !W.allFinite() || n == 0) {
      if (n == 0) return m_exact->allocate(S, W);  // nothing for Ipopt to solve
      result.status = AllocationStatus::SolverFailed;
      result.tensions_N = Eigen::VectorXd::Constant(n, m_limits.min_N);
      result.wrench_residual_N = std::numeric_limits<double>::quiet_NaN();
      return result;
    }

    Ipopt::ApplicationReturnStatus ipopt_status;
    {
      std::lock_guard<std::mutex> lock(ipoptMutex());
      m_qp->setProblem(&S, W, m_limits.min_N, m_limits.max_N);
      try {
        ipopt_status = m_app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(GetRawPtr(m_qp)));
      } catch (...) {
        ipopt_status = Ipopt::NonIpopt_Exception_Thrown;
      }
      if (m_qp->error()) std::rethrow_exception(m_qp->error());
      result.iterations = m_qp->iterations();
      result.tensions_N = m_qp->tensions();  // T_min if Ipopt gave no point
    }

    switch (ipopt_status) {
      case Ipopt::Solve_Succeeded:
      case Ipopt::Solved_To_Acceptable_Level:
        result.status = AllocationStatus::Optimal;
        break;
      case Ipopt::Infeasible_Problem_Detected: {
        // Closest feasible tensions from the exact lexicographic solver.
        const int ipopt_iterations = result.iterations;
        result = m_exact->allocate(S, W);
        result.status = AllocationStatus::Infeasible;
        result.iterations = ipopt_iterations;
        return result;
      }
      default:
        result.status = AllocationStatus::SolverFailed;
        break;
    }
    // Ipopt relaxes bounds by bound_relax_factor internally; return tensions
    // inside the true box.
    result.tensions_N =
        result.tensions_N.cwiseMax(m_limits.min_N).cwiseMin(m_limits.max_N).eval();
    result.wrench_residual_N = (S * result.tensions_N - W).norm();
    return result;
  }

  const TensionLimits& limits() const override { return m_limits; }
  std::string name() const override { return "ipopt"; }

 private:
  std::unique_ptr<TensionAllocator> m_exact;  ///< for the Infeasible fallback
  TensionLimits m_limits;
  IpoptSettings m_settings;
  // Reused across calls; written only under ipoptMutex().
  mutable Ipopt::SmartPtr<Ipopt::IpoptApplication> m_app;
  mutable Ipopt::SmartPtr<TensionQp> m_qp;
};

}  // namespace

std::unique_ptr<TensionAllocator> makeIpoptAllocator(const TensionLimits& limits,
                                                     const IpoptSettings& settings) {
  return std::make_unique<IpoptAllocator>(limits, settings);
}

}  // namespace cddr
