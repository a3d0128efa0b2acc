// IpoptAllocator: the tension-allocation QP of allocator.hpp handed to Ipopt
// (interior point), as a cross-check of ExactAllocator and as the paper's
// "real actuator torque calculation" done by a general NLP solver.
//
//     minimise   1/2 ||T||^2                      (same minimiser as ||T||^2)
//     subject to S T = W                          (eq. 5, F = S T; S from eq. 6)
//                T_min <= T_i <= T_max            (N)
//
// with R = 2 equality rows (point end effector) or 3 (rigid platform: force
// rows and moment row, W = (Fx, Fy, M)); one TNLP class templated on R, one
// object per R, sharing the Ipopt applications below.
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
// Per-call cost and state. The controller allocates at every integrator
// stage (~4400 solves per simulated second of the paper's cases), so Ipopt's
// fixed cost per solve is what matters; a solve seeded at the exact optimum
// converges at its starting point (iteration 0, no factorisation). Measured
// with callgrind (3 cables, seeded, per solve): 1.17 M instructions with a
// fresh OptimizeTNLP each call, of which building the algorithm objects and
// MUMPS's initialise/terminate calls ~0.46 M and reading the options ~0.4 M.
// Hence:
//   * The IpoptApplications (options, journalist) and the TNLP object are
//     created once per allocator. The first solve of a structure (R, n and
//     the bound pattern, see boundPattern()) builds Ipopt's algorithm objects
//     with OptimizeTNLP; later solves of that structure reuse them with
//     ReOptimizeTNLP, as Ipopt documents for repeated solves of one
//     structure. ReOptimizeTNLP re-initialises every strategy object from
//     the options and, with warm_start_same_structure left at "no", rebuilds
//     the NLP's spaces, caches and the linear solver's structure, so each
//     solve still starts from the same input-derived point (no warm start
//     from earlier calls) and results do not depend on call history
//     (tests/test_allocator_*.cpp checks them bitwise against fresh objects).
//   * Ipopt's options are read through MemoOptionsList (below), which keeps
//     the answers: they do not change after construction.
// That leaves ~0.33 M instructions and 36 getrusage system calls (Ipopt
// times every evaluation and phase; this cannot be switched off in 3.11).
// Because allocate() is const, the reused members are `mutable`; a mutex
// shared by all IpoptAllocator objects serialises the solves (the members are
// written during a solve, and the sequential MUMPS that Ipopt uses is not
// known to be re-entrant), so one allocator may be shared between threads.
#include "cddr/allocator.hpp"

#include "allocator_ipopt_options.hpp"
#include "allocator_ipopt_qp.hpp"

#include "allocator_bounds.hpp"
#include "allocator_continuation.hpp"
#include "allocator_rank.hpp"

#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpJournalist.hpp>
#include <IpOptionsList.hpp>
#include <IpRegOptions.hpp>
#include <IpTNLP.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace cddr {
namespace {

using detail::MatR;
using detail::StructureMatrixR;
using detail::VecR;
using Ipopt::Index;
using Ipopt::Number;

using ipopt_detail::kIpoptInfinity;
using ipopt_detail::MemoOptionsList;
using ipopt_detail::TensionQp;


/// Serialises every Ipopt solve in the process (see file comment).
std::mutex& ipoptMutex() {
  static std::mutex mutex;
  return mutex;
}


class IpoptAllocator final : public detail::RowTemplatedAllocator<IpoptAllocator> {
 public:
  IpoptAllocator(const TensionLimits& limits, const IpoptSettings& settings)
      : m_exact(makeExactAllocator(limits)),  // validates the limits
        m_limits(limits),
        m_settings(settings) {
    if (!(settings.tolerance > 0) || !std::isfinite(settings.tolerance))
      throw std::invalid_argument("allocator: ipopt tolerance = " + detail::formatValue(settings.tolerance) +
                                  " must be finite and > 0");
    if (settings.max_iterations < 1)
      throw std::invalid_argument("allocator: ipopt max_iterations = " +
                                  std::to_string(settings.max_iterations) + " must be >= 1");
    m_cold.app = makeApplication(/*seeded=*/false);
    if (settings.seed_from_exact) m_seeded.app = makeApplication(/*seeded=*/true);
    m_qp2 = new TensionQp<2>();
    m_qp3 = new TensionQp<3>();
  }

  const TensionLimits& limits() const override { return m_limits; }
  std::string name() const override { return "ipopt"; }

  // The `near` overloads: near's active set continued when it certifies
  // (allocator_continuation.hpp), else a full Ipopt solve.
  using detail::RowTemplatedAllocator<IpoptAllocator>::allocate;
  bool usesNear() const override { return true; }
  AllocationResult allocate(const StructureMatrixR<2>& S, const Eigen::Vector2d& W,
                            const AllocationResult& near) const override {
    return allocateNear<2>(S, W, near);
  }
  AllocationResult allocate(const StructureMatrix3& S, const Eigen::Vector3d& W,
                            const AllocationResult& near) const override {
    return allocateNear<3>(S, W, near);
  }

 private:
  friend detail::RowTemplatedAllocator<IpoptAllocator>;

  template <int R>
  AllocationResult allocateWithLimits(const StructureMatrixR<R>& S, const VecR<R>& W) const {
    const int n = static_cast<int>(S.cols());
    if (!S.allFinite() || !W.allFinite() || n == 0) {
      if (n == 0) return m_exact->allocate(S, W);  // nothing for Ipopt to solve
      return detail::solverFailed(Eigen::VectorXd::Constant(n, m_limits.min_N));
    }
    return solveBox(S, W, Eigen::VectorXd::Constant(n, m_limits.min_N),
                    Eigen::VectorXd::Constant(n, m_limits.max_N), /*per_call=*/false);
  }

  template <int R>
  AllocationResult allocateNear(const StructureMatrixR<R>& S, const VecR<R>& W, const AllocationResult& near) const {
    if (!S.allFinite() || !W.allFinite()) return allocateWithLimits<R>(S, W);
    if constexpr (R == 3) {
      // Rank S < 3 (no moment arms): continue the equivalent 2-row problem,
      // as solveRankDeficient solves it; a moment that no tension makes is
      // left to the full solve (Infeasible).
      Eigen::Matrix<double, 3, 2> Q;
      if (detail::rankDeficientBasis(S, Q)) {
        const detail::TwoRowProblem two = detail::twoRowProblem(S, W, Q);
        if (two.unreachable_N <= m_settings.tolerance)
          if (std::optional<AllocationResult> continued = detail::continueActiveSet<2>(two.S, two.W, m_limits, near)) {
            continued->wrench_residual_N = (S * continued->tensions_N - W).norm();
            return *std::move(continued);
          }
        return allocateWithLimits<R>(S, W);
      }
    }
    if (std::optional<AllocationResult> continued = detail::continueActiveSet<R>(S, W, m_limits, near))
      return *std::move(continued);
    return allocateWithLimits<R>(S, W);
  }

  template <int R>
  AllocationResult allocateInBox(const StructureMatrixR<R>& S, const VecR<R>& W,
                                 const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) const {
    const int n = static_cast<int>(S.cols());
    detail::requireBoundSizes(n, lower, upper);
    if (!boundsUsable(lower, upper) || !S.allFinite() || !W.allFinite() || n == 0) {
      if (n == 0) return m_exact->allocate(S, W, lower, upper);
      return detail::solverFailed(lower.array().isFinite().select(lower, m_limits.min_N));
    }
    return solveBox(S, W, lower, upper, /*per_call=*/true);
  }

  /// The structure of a problem beyond n as Ipopt sees it: the number of
  /// equality rows R, then one character per cable: which bounds exist ('l'
  /// lower only, 'b' both) and which cables are fixed ('f': lower == upper,
  /// removed from Ipopt's variables). The 2- and 3-row problems are
  /// different TNLP objects, so a change of R always rebuilds.
  static std::string boundPattern(int rows, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
    std::string pattern(static_cast<size_t>(lower.size()) + 1, 'l');
    pattern[0] = static_cast<char>('0' + rows);
    for (Eigen::Index i = 0; i < lower.size(); ++i)
      if (lower[i] == upper[i]) pattern[static_cast<size_t>(i) + 1] = 'f';
      else if (std::isfinite(upper[i])) pattern[static_cast<size_t>(i) + 1] = 'b';
    return pattern;
  }

  /// The TNLP object of the R-row problem.
  template <int R>
  TensionQp<R>& qp() const {
    if constexpr (R == 2) return *m_qp2;
    else return *m_qp3;
  }

  /// True when Ipopt's algorithm ran to one of its own stopping tests
  /// (converged, infeasible, iteration limit, step failure, ...), so its
  /// objects are in the state any solve leaves them in; false for the
  /// aborts (invalid problem or option, exceptions, out of memory).
  static bool endedInAStoppingTest(Ipopt::ApplicationReturnStatus status) {
    switch (status) {
      case Ipopt::Solve_Succeeded:
      case Ipopt::Solved_To_Acceptable_Level:
      case Ipopt::Infeasible_Problem_Detected:
      case Ipopt::Search_Direction_Becomes_Too_Small:
      case Ipopt::Diverging_Iterates:
      case Ipopt::User_Requested_Stop:
      case Ipopt::Feasible_Point_Found:
      case Ipopt::Maximum_Iterations_Exceeded:
      case Ipopt::Restoration_Failed:
      case Ipopt::Error_In_Step_Computation:
      case Ipopt::Maximum_CpuTime_Exceeded:
        return true;
      default:
        return false;
    }
  }

  /// One Ipopt solve over the box [lower, upper]. per_call selects the
  /// exact solver's per-bound overload for the seed and the infeasible
  /// fallback (false: its two-argument form, the original code path).
  template <int R>
  AllocationResult solveBox(const StructureMatrixR<R>& S, const VecR<R>& W,
                            const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                            bool per_call) const {
    if constexpr (R == 3) {
      Eigen::Matrix<double, 3, 2> Q;
      if (detail::rankDeficientBasis(S, Q)) return solveRankDeficient(S, W, Q, lower, upper, per_call);
    }
    AllocationResult result;
    auto exact = [&] { return per_call ? m_exact->allocate(S, W, lower, upper) : m_exact->allocate(S, W); };

    // Seeded solve only where the exact solver finds the problem feasible;
    // otherwise (and by default) the cold start of get_starting_point().
    typename TensionQp<R>::Seed seed;
    bool seeded = false;
    if (m_settings.seed_from_exact) {
      const AllocationResult exact_result = exact();
      seeded = exact_result.status == AllocationStatus::Optimal &&
               makeSeed<R>(S, W, exact_result.tensions_N, lower, upper, seed);
    }

    Ipopt::ApplicationReturnStatus ipopt_status;
    {
      std::lock_guard<std::mutex> lock(ipoptMutex());
      TensionQp<R>& qp_r = qp<R>();
      qp_r.setProblem(&S, W, lower, upper);
      qp_r.setSeed(seeded ? &seed : nullptr);
      Solver& solver = seeded ? m_seeded : m_cold;
      // Reuse the algorithm objects of the last solve if it was the same
      // structure (see the file comment), else build them afresh.
      std::string pattern = boundPattern(R, lower, upper);
      const bool reuse = !solver.built_for.empty() && solver.built_for == pattern;
      try {
        const Ipopt::SmartPtr<Ipopt::TNLP> tnlp(&qp_r);
        ipopt_status = reuse ? solver.app->ReOptimizeTNLP(tnlp) : solver.app->OptimizeTNLP(tnlp);
      } catch (...) {
        ipopt_status = Ipopt::NonIpopt_Exception_Thrown;
      }
      qp_r.setSeed(nullptr);
      solver.built_for = endedInAStoppingTest(ipopt_status) && !qp_r.error() ? std::move(pattern)
                                                                              : std::string();
      if (qp_r.error()) std::rethrow_exception(qp_r.error());
      result.iterations = qp_r.iterations();
      result.tensions_N = qp_r.tensions();  // T_min if Ipopt gave no point
    }

    switch (ipopt_status) {
      case Ipopt::Solve_Succeeded:
      case Ipopt::Solved_To_Acceptable_Level:
        result.status = AllocationStatus::Optimal;
        break;
      case Ipopt::Infeasible_Problem_Detected: {
        // Closest feasible tensions from the exact lexicographic solver.
        const int ipopt_iterations = result.iterations;
        result = exact();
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
    result.tensions_N = result.tensions_N.cwiseMax(lower).cwiseMin(upper).eval();
    result.wrench_residual_N = (S * result.tensions_N - W).norm();
    return result;
  }

  /// 3 rows, rank S < 3 (e.g. no moment arms: a zero moment row). The three
  /// equality rows are then dependent, which leaves Ipopt's constraint
  /// Jacobian rank-deficient: on such problems it stops "optimal" up to
  /// 1e-3 N away from the optimum (the rank-deficient S of the mu_oracle note
  /// below). Ipopt is given the equivalent 2-row problem (Q^T S, Q^T W)
  /// instead, with Q the basis of detail::rankDeficientBasis, as the exact
  /// solver does. The part of W outside the range of S violates S T = W by
  /// the same amount for every T: above Ipopt's constraint tolerance the
  /// problem is Infeasible, with the exact solver's closest feasible
  /// tensions as for every Infeasible result.
  AllocationResult solveRankDeficient(const StructureMatrixR<3>& S, const Eigen::Vector3d& W,
                                      const Eigen::Matrix<double, 3, 2>& Q, const Eigen::VectorXd& lower,
                                      const Eigen::VectorXd& upper, bool per_call) const {
    const detail::TwoRowProblem two = detail::twoRowProblem(S, W, Q);
    AllocationResult result;
    if (two.unreachable_N > m_settings.tolerance) {
      result = per_call ? m_exact->allocate(S, W, lower, upper) : m_exact->allocate(S, W);
      result.status = AllocationStatus::Infeasible;
      result.iterations = 0;  // decided without Ipopt
      return result;
    }
    result = solveBox<2>(two.S, two.W, lower, upper, per_call);
    result.wrench_residual_N = (S * result.tensions_N - W).norm();
    return result;
  }

  /// Barrier parameter of the seeded start: the seed is a point on the
  /// central path for this mu, and Ipopt starts with mu_init = kSeedMu.
  static constexpr double kSeedMu = 1e-11;

  /// One configured IpoptApplication. Options (see the report in
  /// tests/benchmarks/bench_allocator.cpp for the measurements behind them):
  ///   mu_oracle loqo            adaptive mu with LOQO's formula instead
  ///                             of the default quality-function oracle,
  ///                             which costs 2-3 extra linear solves and
  ///                             ~250 timed tasks (4 getrusage syscalls
  ///                             each) per iteration. (mu_strategy monotone
  ///                             is as cheap but on rank-deficient S it
  ///                             stops "optimal" 7e-4 N away, with huge
  ///                             multipliers hiding the dual infeasibility
  ///                             in the scaled error; mehrotra_algorithm
  ///                             fails there outright.)
  ///   min_refinement_steps 0    no unconditional iterative-refinement
  ///                             solve; Ipopt still refines when the residual
  ///                             ratio is poor (residual_ratio_max).
  ///   constr_mult_init_max 0    lambda_0 = 0 instead of a least-squares
  ///                             estimate (one factorisation + solve less).
  /// Each MUMPS 5.5 call (factorise or solve) has a fixed cost of ~0.3 M
  /// instructions (DMUMPS_COMPUTE_MEMORY_SAVE), so these options cut the
  /// cost roughly in proportion to the number of MUMPS calls.
  Ipopt::SmartPtr<Ipopt::IpoptApplication> makeApplication(bool seeded) const {
    // No console journal at all, plus print_level 0 and the undocumented
    // "sb" option that suppresses the banner. The parts are assembled here
    // as IpoptApplication(/*create_console_out=*/false) would, so that the
    // options list is a MemoOptionsList.
    Ipopt::SmartPtr<Ipopt::RegisteredOptions> registered = new Ipopt::RegisteredOptions();
    Ipopt::IpoptApplication::RegisterAllIpoptOptions(registered);
    Ipopt::SmartPtr<Ipopt::Journalist> journalist = new Ipopt::Journalist();  // no journals
    Ipopt::SmartPtr<Ipopt::OptionsList> options = new MemoOptionsList();
    options->SetJournalist(journalist);
    options->SetRegisteredOptions(registered);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app =
        new Ipopt::IpoptApplication(registered, options, journalist);
    app->RethrowNonIpoptException(false);
    auto opts = app->Options();
    bool ok = true;
    ok &= opts->SetIntegerValue("print_level", 0);
    ok &= opts->SetStringValue("sb", "yes");
    ok &= opts->SetNumericValue("tol", m_settings.tolerance);
    ok &= opts->SetIntegerValue("max_iter", m_settings.max_iterations);
    ok &= opts->SetStringValue("hessian_constant", "yes");  // eval_h once
    ok &= opts->SetStringValue("jac_c_constant", "yes");    // S is constant per solve
    ok &= opts->SetStringValue("jac_d_constant", "yes");    // (no inequalities)
    ok &= opts->SetStringValue("mu_strategy", "adaptive");
    ok &= opts->SetStringValue("mu_oracle", "loqo");
    ok &= opts->SetIntegerValue("min_refinement_steps", 0);
    ok &= opts->SetNumericValue("constr_mult_init_max", 0.0);
    // Keep Ipopt's iterates inside the true box (its default relaxes bounds
    // by 1e-8 relative, which at 60 N breaks S T = W by ~1e-6 N once the
    // result is clipped back), and ask for the same accuracy on S T = W.
    ok &= opts->SetNumericValue("bound_relax_factor", 0.0);
    ok &= opts->SetNumericValue("constr_viol_tol", m_settings.tolerance);
    if (seeded) {
      // Take x, z_L, z_U, lambda from get_starting_point() as they are (the
      // seed is already strictly inside the box and centred for kSeedMu).
      ok &= opts->SetStringValue("warm_start_init_point", "yes");
      ok &= opts->SetNumericValue("mu_init", kSeedMu);
      ok &= opts->SetStringValue("mu_strategy", "monotone");
      ok &= opts->SetNumericValue("warm_start_bound_push", 1e-14);
      ok &= opts->SetNumericValue("warm_start_bound_frac", 1e-14);
      ok &= opts->SetNumericValue("warm_start_mult_bound_push", 1e-14);
    }
    if (!ok) throw std::runtime_error("allocator: Ipopt rejected an option");
    // Empty file name: do not read an ipopt.opt from the working directory.
    if (app->Initialize("") != Ipopt::Solve_Succeeded)
      throw std::runtime_error("allocator: Ipopt failed to initialise");
    return app;
  }

  /// Seed from the exact optimum T: multipliers of the KKT conditions
  /// T + S^T lambda - z_L + z_U = 0 (Ipopt's sign convention), then every
  /// pair (slack, z) moved onto the central path s z = kSeedMu, and the
  /// KKT conditions restored for that point (refineSeed). False when the
  /// seed is not usable (non-finite, or lambda not pinned down: no free
  /// cable, or with 3 rows free cables spanning less than a plane); the
  /// caller then starts cold.
  template <int R>
  bool makeSeed(const StructureMatrixR<R>& S, const VecR<R>& W, const Eigen::VectorXd& T,
                const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                typename TensionQp<R>::Seed& seed) const {
    const int n = static_cast<int>(T.size());
    // Per-cable bounds: lo, hi, has_hi and their tolerances for cable i.
#define CDDR_SEED_BOUNDS(i)                                       \
  const double lo = lower[i], hi = upper[i];                      \
  const bool has_hi = std::isfinite(hi);                          \
  const double tol_lo = 1e-9 * (1 + std::abs(lo));                \
  const double tol_hi = has_hi ? 1e-9 * (1 + std::abs(hi)) : 0.0; \
  (void)tol_hi

    // lambda from the free cables: S_F^T lambda = -T_F (least squares).
    std::vector<int> free;
    for (int i = 0; i < n; ++i)
      {
        CDDR_SEED_BOUNDS(i);
        if (T[i] > lo + tol_lo && (!has_hi || T[i] < hi - tol_hi)) free.push_back(i);
      }
    // All cables at a bound: lambda is not pinned down; start cold.
    if (free.empty()) return false;
    Eigen::MatrixXd A(static_cast<int>(free.size()), R);
    Eigen::VectorXd b(static_cast<int>(free.size()));
    for (size_t k = 0; k < free.size(); ++k) {
      A.row(static_cast<int>(k)) = S.col(free[k]).transpose();
      b[static_cast<int>(k)] = -T[free[k]];
    }
    const auto cod = A.completeOrthogonalDecomposition();
    seed.lambda = cod.solve(b);
    if (cod.rank() < R) {
      // One free direction lambda0 + t v (v spans the null space of S_F^T,
      // degenerate vertex): choose t maximising the smallest bound
      // multiplier, z_i(t) = a_i + c_i t (a 1-D max-min over breakpoints).
      VecR<R> v;
      if constexpr (R == 2) {
        v = cod.rank() == 0 ? Eigen::Vector2d(1, 0) : Eigen::Vector2d(-A(0, 1), A(0, 0)).normalized();
      } else {
        // 3 rows: a one-dimensional null space needs rank 2; v is the cross
        // product of the two free columns that are furthest from parallel.
        if (cod.rank() < 2) return false;
        v.setZero();
        for (Eigen::Index j = 0; j < A.rows(); ++j)
          for (Eigen::Index k = j + 1; k < A.rows(); ++k) {
            const Eigen::Vector3d s_j = A.row(j).transpose(), s_k = A.row(k).transpose();
            const Eigen::Vector3d c = s_j.cross(s_k);
            if (c.norm() > v.norm()) v = c;
          }
        v.normalize();
      }
      std::vector<double> a, c;
      for (int i = 0; i < n; ++i) {
        CDDR_SEED_BOUNDS(i);
        const double sign = T[i] <= lo + tol_lo ? 1.0 : (has_hi && T[i] >= hi - tol_hi ? -1.0 : 0.0);
        if (sign == 0.0) continue;
        a.push_back(sign * (T[i] + S.col(i).dot(seed.lambda)));
        c.push_back(sign * S.col(i).dot(v));
      }
      std::vector<double> candidates{0.0};
      for (size_t i = 0; i < a.size(); ++i)
        for (size_t j = i + 1; j < a.size(); ++j)
          if (c[i] != c[j]) candidates.push_back((a[j] - a[i]) / (c[i] - c[j]));
      double best_t = 0, best = -std::numeric_limits<double>::infinity();
      for (double t : candidates) {
        double worst = std::numeric_limits<double>::infinity();
        for (size_t i = 0; i < a.size(); ++i) worst = std::min(worst, a[i] + c[i] * t);
        if (worst > best) best = worst, best_t = t;
      }
      seed.lambda += best_t * v;
    }
    const Eigen::VectorXd r = T + S.transpose() * seed.lambda;  // = z_L - z_U
    seed.x = T;
    seed.z_L.resize(n);
    seed.z_U.resize(n);
    const double z_floor = std::sqrt(kSeedMu);
    for (int i = 0; i < n; ++i) {
      CDDR_SEED_BOUNDS(i);
      const double half_width = has_hi ? 0.5 * (hi - lo) : 0.0;
      if (T[i] <= lo + tol_lo) {  // at T_min: z_L from the KKT residual
        const double z = std::max(r[i], z_floor);
        seed.x[i] = lo + std::min(kSeedMu / z, 0.5 * (has_hi ? half_width : 1.0));
        seed.z_L[i] = z;
      } else if (has_hi && T[i] >= hi - tol_hi) {  // at T_max
        const double z = std::max(-r[i], z_floor);
        seed.x[i] = hi - std::min(kSeedMu / z, 0.5 * half_width);
        seed.z_U[i] = z;
      }
      seed.z_L[i] = (T[i] <= lo + tol_lo) ? seed.z_L[i] : kSeedMu / (seed.x[i] - lo);
      seed.z_U[i] = (has_hi && T[i] >= hi - tol_hi) ? seed.z_U[i]
                    : has_hi                        ? kSeedMu / (hi - seed.x[i])
                                                    : 0.0;
    }
    if (cod.rank() == R) refineSeed<R>(S, W, lower, upper, free, seed);
#undef CDDR_SEED_BOUNDS
    return seed.x.allFinite() && seed.z_L.allFinite() && seed.z_U.allFinite() &&
           seed.lambda.allFinite();
  }

  /// The seed above is exact for the QP but not for Ipopt's check: a free
  /// cable near a bound carries z = kSeedMu/gap (8e-10 N at a 0.013 N gap,
  /// above tol in the dual infeasibility), and the cables moved kSeedMu/z
  /// inside their bounds leave S x - W of that size. Either costs Ipopt an
  /// iteration (a MUMPS analysis, factorisation and solve: ~10x the cost of
  /// a converged check). With the free cables F spanning the plane, solve
  /// their part of the KKT conditions with those z exactly:
  ///     x_F + S_F^T lambda = z_F (z_L - z_U),   S_F x_F = W - S_A x_A,
  /// i.e. lambda = (S_F S_F^T)^-1 (S_F z_F - W + S_A x_A), and take the
  /// bound cables' z from the new lambda. x_F moves by ~z_F (< 1e-8 N). The
  /// seed is left as it was if the result is not strictly inside the box.
  template <int R>
  static void refineSeed(const StructureMatrixR<R>& S, const VecR<R>& W,
                         const Eigen::VectorXd& lower, const Eigen::VectorXd& upper,
                         const std::vector<int>& free, typename TensionQp<R>::Seed& seed) {
    const int n = static_cast<int>(S.cols());
    std::vector<bool> is_free(n, false);
    for (int i : free) is_free[i] = true;
    VecR<R> W_F = W;
    for (int i = 0; i < n; ++i)
      if (!is_free[i]) W_F -= S.col(i) * seed.x[i];
    MatR<R> G = MatR<R>::Zero();
    VecR<R> rhs = -W_F;
    for (int i : free) {
      G += S.col(i) * S.col(i).transpose();
      rhs += S.col(i) * (seed.z_L[i] - seed.z_U[i]);
    }
    const Eigen::LLT<MatR<R>> llt(G);
    if (llt.info() != Eigen::Success) return;
    const VecR<R> lambda = llt.solve(rhs);
    Eigen::VectorXd x = seed.x;
    for (int i : free) {
      x[i] = seed.z_L[i] - seed.z_U[i] - S.col(i).dot(lambda);
      if (!(x[i] > lower[i] && x[i] < upper[i])) return;
    }
    seed.x = x;
    seed.lambda = lambda;
    const double z_floor = std::sqrt(kSeedMu);
    for (int i = 0; i < n; ++i) {
      if (is_free[i]) continue;
      const double r = x[i] + S.col(i).dot(lambda);  // must equal z_L - z_U
      if (x[i] - lower[i] <= upper[i] - x[i]) seed.z_L[i] = std::max(r + seed.z_U[i], z_floor);
      else seed.z_U[i] = std::max(seed.z_L[i] - r, z_floor);  // at T_max
    }
  }

  std::unique_ptr<TensionAllocator> m_exact;  ///< Infeasible fallback and seed
  TensionLimits m_limits;
  IpoptSettings m_settings;
  /// One configured IpoptApplication and the structure its algorithm
  /// objects were last built for.
  struct Solver {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app;
    /// boundPattern() of the last solve if its objects may be reused by
    /// ReOptimizeTNLP; empty before the first solve and after a solve that
    /// Ipopt aborted (exception, invalid problem or option, out of memory):
    /// the next one then rebuilds everything with OptimizeTNLP.
    std::string built_for;
  };
  // Reused across calls; written only under ipoptMutex().
  mutable Solver m_cold;    // cold start
  mutable Solver m_seeded;  // seed_from_exact
  mutable Ipopt::SmartPtr<TensionQp<2>> m_qp2;  // the 2-row problem
  mutable Ipopt::SmartPtr<TensionQp<3>> m_qp3;  // the 3-row problem
};

}  // namespace

std::unique_ptr<TensionAllocator> makeIpoptAllocator(const TensionLimits& limits,
                                                     const IpoptSettings& settings) {
  return std::make_unique<IpoptAllocator>(limits, settings);
}

}  // namespace cddr
