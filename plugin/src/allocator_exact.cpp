// ExactAllocator: exact solution of the static tension-allocation QP
//
//     minimise ||T||^2   s.t.   S T = W   (eq. 5, F = S T),   T_min <= T_i <= T_max,
//
// where S is the 2 x n structure matrix of eq. (6) (columns: unit vectors
// from the end effector towards the anchors), W the wrench in N and T the
// cable tensions in N; or, for a rigid platform, the 3 x n matrix whose
// column i is (-u_i, (R b_i) x (-u_i)) and W = (Fx, Fy, M) (N, N, N m).
// Everything below is written for R = 2 or 3 rows (one implementation,
// templated on R); where the two differ it says so.
//
// Method
// ------
// The KKT conditions say T = clamp(S^T nu) for a multiplier nu in R^R (the
// bound multipliers are mu = T - S^T nu: mu_i >= 0 where T_i = T_min,
// mu_i <= 0 where T_i = T_max, 0 in between), so the problem reduces to the
// R-dimensional piecewise-linear equation
//
//     S clamp(S^T nu) = W,
//
// which is the stationarity condition of the concave, C^1, piecewise-quadratic
// dual function
//
//     g(nu) = nu.W - sum_i ( c_i a_i - c_i^2 / 2 ),   a = S^T nu,  c = clamp(a).
//
// The solution takes one of these paths; the first is the fast one:
//
// 1. Fast path (rank S = R): semismooth Newton ascent on g
//    (allocator_exact_newton.hpp), with the R x R solves of
//    allocator_exact_solves.hpp. No heap allocation happens there for
//    n <= kMaxFixedCables, with 2 or 3 rows.
//
// 2. Fallback, 2 rows (infeasible W, rank S < 2, no convergence): finite
//    enumeration. The active sets of every face of the arrangement of the
//    lines s_i.nu = T_min, s_i.nu = T_max in the nu-plane
//    (allocator_exact_arrangement.cpp) are each turned into tensions and
//    checked against the optimality conditions (a)-(c) below
//    (allocator_exact_enumeration.cpp). Exact, O(n^3).
//
// 3. Fallback, 3 rows, rank S < 3 (to kRankRelTol, e.g. a platform whose
//    attachments all sit at its reference point: the moment row is zero):
//    with Q an orthonormal basis (3 x 2) of a plane that contains the range
//    of S, ||S T - W||^2 = ||Q^T S T - Q^T W||^2 + |W - Q Q^T W|^2, and the
//    second term does not depend on T. So the lexicographic answer of the
//    3-row problem is the 2-row answer for (Q^T S, Q^T W), which 1. and 2.
//    compute exactly; only the status and the residual come from the 3-row
//    problem (a moment that no tension can make is Infeasible). An exactly
//    zero row is dropped as it is (Q = the other two axes), so that case
//    gives the 2-row tensions of the force rows bit for bit.
//
// 4. Fallback, 3 rows, rank S = 3 (infeasible W, no convergence): the same
//    finite enumeration over the arrangement of the planes
//    s_i.nu = T_min, s_i.nu = T_max in nu-space R^3, O(n^4).
//
// Infeasible wrenches
// -------------------
// When no T in the box gives S T = W the allocator returns status Infeasible
// and the lexicographic "closest feasible" tensions: first minimise
// ||S T - W|| over the box; the minimisers all produce the same wrench
// W* = S T (the projection of W on the reachable set), and the tie between
// them is broken by least ||T||, i.e. T solves the original problem with W*
// in place of W. That T is unique. It is characterised by
//   (a) T in the box,
//   (b) with r = W - S T: (S^T r)_i = 0 where T_i is strictly inside the box,
//       <= 0 where T_i = T_min, >= 0 where T_i = T_max (least squares), and
//   (c) T = clamp(S^T nu) for some nu (least norm among those minimisers).
// The status is Optimal when ||S T - W|| is at round-off level
// (kFeasibleRelTol), Infeasible otherwise.
//
// Degenerate input
// ----------------
// Rank-deficient S (collinear cables, n = 2 with parallel cables, zero
// columns; with 3 rows also a zero moment row) is not an error: the QP stays
// well posed and goes through the enumeration (3 rows: the reduction of 3.),
// which returns Optimal when W is reachable and Infeasible with the closest
// feasible tensions otherwise. An S, or the free columns S_F of a candidate
// active set, whose smallest singular value is below sqrt(kRankRelTol) =
// 1e-6 of its largest counts as rank-deficient: the wrench direction it
// nearly lacks is then treated as unreachable. This is a limit of the
// normal equations H_F = S_F S_F^T (their round-off is ~1e-16 cond(S_F)^2):
// a platform whose moment arms are ~1e-3 of the frame size, or a pose very
// close to a singular one, can be reported Infeasible (residual ~1e-5 N) or
// SolverFailed where tensions of ~1e4 N would reach W exactly. Non-finite S
// or W gives status SolverFailed with T = T_min for every cable and a NaN
// residual.
#include "cddr/allocator.hpp"

#include "allocator_bounds.hpp"
#include "allocator_exact_enumeration.hpp"
#include "allocator_exact_newton.hpp"
#include "allocator_exact_problem.hpp"
#include "allocator_rank.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace cddr {
namespace {

using detail::exact::kFeasibleRelTol;
using detail::exact::kMaxFixedCables;
using detail::exact::NewtonOutcome;
using detail::exact::Problem;
using detail::StructureMatrixR;
using detail::VecR;

template <int MaxN, int R>
AllocationResult solve(const Problem<R>& p);

/// 3 rows, rank S < 3: min ||S T - W|| = min ||Q^T S T - Q^T W|| +
/// (the part of W outside the range of S, which no T changes) for an
/// orthonormal basis Q (3 x 2) of a plane containing the range, so the
/// lexicographic answer is the 2-row one for (Q^T S, Q^T W); only the status
/// and the residual are those of the 3-row problem. A row of S that is
/// exactly zero (all attachments at the platform's reference point: no
/// moment arm) is simply dropped, so that case gives the 2-row tensions of
/// the other rows bit for bit.
template <int MaxN>
AllocationResult solveReduced(const Problem<3>& p, const Eigen::Matrix<double, 3, 2>& Q,
                              int prior_iterations) {
  const detail::TwoRowProblem two = detail::twoRowProblem(p.S, p.W, Q);
  AllocationResult result = solve<MaxN>(p.withStructure(two.S, two.W));
  result.iterations += prior_iterations;
  result.wrench_residual_N = (p.S * result.tensions_N - p.W).norm();
  if (result.status != AllocationStatus::SolverFailed)
    result.status = result.wrench_residual_N <= kFeasibleRelTol * p.wrenchScale(result.tensions_N)
                        ? AllocationStatus::Optimal
                        : AllocationStatus::Infeasible;
  return result;
}

template <int MaxN, int R>
AllocationResult solve(const Problem<R>& p) {
  AllocationResult result;
  result.tensions_N.resize(p.n());
  int iterations = 0;
  const NewtonOutcome outcome = detail::exact::newtonDual<MaxN>(p, result.tensions_N, iterations);
  if (outcome == NewtonOutcome::Converged) {
    result.status = AllocationStatus::Optimal;
    result.iterations = iterations;
    result.wrench_residual_N = (p.S * result.tensions_N - p.W).norm();
    return result;
  }
  if constexpr (R == 3) {
    Eigen::Matrix<double, 3, 2> Q;
    if (detail::rankDeficientBasis(p.S, Q)) return solveReduced<MaxN>(p, Q, iterations);
  }
  return detail::exact::solveByEnumeration(p, iterations);
}

class ExactAllocator final : public detail::RowTemplatedAllocator<ExactAllocator> {
 public:
  explicit ExactAllocator(const TensionLimits& limits) : m_limits(limits) {}

  const TensionLimits& limits() const override { return m_limits; }
  std::string name() const override { return "exact"; }

 private:
  friend detail::RowTemplatedAllocator<ExactAllocator>;

  template <int R>
  AllocationResult allocateWithLimits(const StructureMatrixR<R>& S, const VecR<R>& W) const {
    const Problem<R> p{S, W, m_limits.min_N, m_limits.max_N, std::isfinite(m_limits.max_N)};
    if (!S.allFinite() || !W.allFinite())
      return detail::solverFailed(Eigen::VectorXd::Constant(S.cols(), m_limits.min_N));
    if (S.cols() <= kMaxFixedCables) return solve<kMaxFixedCables>(p);
    return solve<Eigen::Dynamic>(p);
  }
  template <int R>
  AllocationResult allocateInBox(const StructureMatrixR<R>& S, const VecR<R>& W,
                                 const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) const {
    const int n = static_cast<int>(S.cols());
    detail::requireBoundSizes(n, lower, upper);
    if (!boundsUsable(lower, upper) || !S.allFinite() || !W.allFinite())
      return detail::solverFailed(lower.array().isFinite().select(lower, m_limits.min_N));
    Problem<R> p{S, W, m_limits.min_N, m_limits.max_N, std::isfinite(m_limits.max_N)};
    p.lo_ptr = lower.data();
    p.hi_ptr = upper.data();
    if (n <= kMaxFixedCables) return solve<kMaxFixedCables>(p);
    return solve<Eigen::Dynamic>(p);
  }

  TensionLimits m_limits;
};

}  // namespace

std::unique_ptr<TensionAllocator> makeExactAllocator(const TensionLimits& limits) {
  if (!(limits.min_N >= 0) || !std::isfinite(limits.min_N))
    throw std::invalid_argument("allocator: min_tension = " + detail::formatValue(limits.min_N) +
                                " N must be finite and >= 0");
  if (!(limits.max_N > limits.min_N))
    throw std::invalid_argument("allocator: max_tension = " + detail::formatValue(limits.max_N) +
                                " N must be > min_tension = " + detail::formatValue(limits.min_N) +
                                " N (use infinity for no upper limit)");
  return std::make_unique<ExactAllocator>(limits);
}

}  // namespace cddr
