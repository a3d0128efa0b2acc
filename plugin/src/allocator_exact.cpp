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
// 1. Fast path (rank S = R): semismooth Newton ascent on g. At nu the free set
//    F = {i : T_min < a_i < T_max} fixes the piece of g; its maximiser is the
//    Newton point nu_N = H_F^{-1} (W - S_B T_B) with H_F = S_F S_F^T. If the
//    clamp pattern at nu_N agrees with F (to round-off), nu_N satisfies the
//    KKT conditions and T is recomputed from that active set:
//        T_B = bounds,  T_F = S_F^T nu_N = S_F^T H_F^{-1} (W - S_B T_B).
//    Otherwise an exact line search (g is piecewise quadratic along a line, so
//    the maximiser along d is found by walking its breakpoints) moves nu
//    towards nu_N; g increases strictly, so the iteration cannot cycle. A
//    direction along which g grows without bound certifies that W is not
//    reachable (d.W > max_{T in box} d.S T), i.e. the problem is infeasible.
//    H_F is R x R: for R = 2 it is inverted in closed form with a
//    determinant test, for R = 3 by an LDL^T factorisation with diagonal
//    pivoting whose last pivot bounds the smallest eigenvalue from above
//    (SymmetricSolve), so both apply the same relative rank test
//    lambda_min > kRankRelTol lambda_max. No heap allocation happens here
//    for n <= kMaxFixedCables, with 2 or 3 rows.
//
// 2. Fallback, 2 rows (infeasible W, rank S < 2, no convergence): finite
//    enumeration.
//    Whatever the case, the answer is T* = clamp(S^T nu*) for some nu* (also
//    for infeasible W, see "Infeasible wrenches" below), so its active set is
//    the clamp pattern of one face (vertex, edge or 2-D cell) of the
//    arrangement of the lines  s_i.nu = T_min,  s_i.nu = T_max  in the
//    nu-plane. All O(n^2) faces are enumerated; for each pattern the
//    candidate T_B = bounds, T_F = pinv(S_F) (W - S_B T_B) is formed and
//    checked against the optimality conditions of the lexicographic problem
//    (below). This is exact and costs O(n^3); it is only used off the fast
//    path.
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
//    finite enumeration as 2., over the arrangement of the planes
//    s_i.nu = T_min, s_i.nu = T_max in nu-space R^3. The answer is still
//    T* = clamp(S^T nu*), so its active set is the clamp pattern of the face
//    (vertex, edge, 2-face or 3-cell) of this arrangement that holds nu*;
//    the pattern is constant on each face, so it suffices to meet every
//    face once. Since the normals s_i span R^3, the closure of every face
//    contains a vertex (a face's closure is a polyhedron whose lineality
//    space is {d : s_i.d = 0 for all i} = {0}, so it has a vertex, and that
//    is where three planes with independent normals meet); and the faces
//    whose closure holds a vertex q are, near q, the faces of the central
//    arrangement of the planes through q (planes not through q keep q's
//    side). At every vertex (every three planes of different cables with
//    |det| above kParallelRelTol; Cramer's rule) those local faces are
//    listed exactly:
//      * q itself;
//      * the rays +-(s_a x s_b) along the crossing of two planes through q;
//      * within each plane through q, the sectors between consecutive rays
//        (sorted by angle; the bisector is inside the sector, also when two
//        rays are opposite and the sector is a half-plane);
//      * the cones on either side (+-s_a) of each sector: every cone has a
//        sector on its boundary.
//    A plane through q gets the side of the sample direction d (or, for the
//    cones, of d then +-s_a, a lexicographic perturbation, so no epsilon
//    step is taken); "through q" and "parallel to d" are decided to
//    kOnLineRelTol and kParallelRelTol, so coincidences (more than three
//    planes through a vertex, planes through a common line) are handled
//    as such. For generic input each vertex gives 27 distinct patterns; all
//    are sorted and de-duplicated, then each is evaluated and checked as in
//    2. with the 3x3 H_F decomposed by Eigen's SelfAdjointEigenSolver and
//    check (c) now a small feasibility problem in the null space of S_F^T
//    (of dimension 3 - rank H_F: a point, an interval or a polygon, see
//    boundCablesHaveMultiplier). With m <= 2n planes there are O(m^3)
//    vertices, so this costs O(n^4): 60 us for 4 cables and 1 ms for 8
//    cables with upper bounds (BM_ExactPlatformUnreachable in
//    tests/benchmarks/bench_allocator.cpp; the fast path takes 0.2-0.3 us);
//    again only off the fast path. Patterns are collected as integer codes
//    (2 bits a cable, up to 32 cables) and de-duplicated per vertex first. A finite primal active-set method would be cheaper on
//    average, but needs anti-cycling and two-level multiplier tests (the
//    lexicographic problem) with tolerances on each; the enumeration's only
//    decisions are "is this point on that plane", and the answer is the
//    lexicographic one by construction (see "Infeasible wrenches").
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
// SolverFailed where tensions of ~1e4 N would reach W exactly. Non-finite S or W gives status
// SolverFailed with T = T_min for every cable and a NaN residual.
#include "cddr/allocator.hpp"

#include "allocator_bounds.hpp"
#include "allocator_rank.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace cddr {
namespace {

/// R x n structure matrix: R = 2 (point, eq. 6) or 3 (platform).
template <int R>
using StructureMatrixR = Eigen::Matrix<double, R, Eigen::Dynamic>;
template <int R>
using VecR = Eigen::Matrix<double, R, 1>;
template <int R>
using MatR = Eigen::Matrix<double, R, R>;
using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

constexpr double kPi = 3.14159265358979323846;

/// Up to this many cables the Newton path works in fixed-capacity Eigen
/// storage (no heap allocation); above it the same code runs on VectorXd.
constexpr int kMaxFixedCables = 16;

// ---------------------------------------------------------------- tolerances
// All are relative to the magnitude of the quantities compared (N for
// tensions and wrenches), so the solver is unit- and scale-invariant.

/// Round-off tolerance of the Newton path's active-set check: a_i may exceed
/// its bound by this much times |s_i| |nu| + bounds. Double precision gives
/// ~1e-16; 1e-12 leaves room for the 2x2 solves of ill-conditioned S.
constexpr double kRoundoffRelTol = 1e-12;
/// A symmetric PSD R x R matrix counts as singular when
/// lambda_min <= kRankRelTol * lambda_max (2x2: the determinant test of
/// SymmetricSolve<2>; 3x3: the pivots of SymmetricSolve<3>; the
/// enumeration's candidates and the rank of S in the 3-row fallback,
/// detail::rankDeficientBasis: the eigenvalues themselves).
constexpr double kRankRelTol = detail::kRankRelTol;  // 1e-12, shared with the Ipopt allocator
/// Two columns count as parallel when |s_j x s_k| <= kParallelRelTol |s_j||s_k|
/// (three as coplanar when |s_j . (s_k x s_l)| <= kParallelRelTol |s_j||s_k||s_l|).
constexpr double kParallelRelTol = 1e-12;
/// ||S T - W|| <= kFeasibleRelTol (|W| + sum |s_i| T_i) counts as S T = W.
constexpr double kFeasibleRelTol = 1e-11;
/// Tolerance of the enumeration's optimality checks (a)-(c). It only picks
/// the active set; the tensions are then computed exactly from it. Wrong
/// active sets violate the checks by O(1) relative amounts.
constexpr double kVerifyRelTol = 1e-9;
/// Tolerance for "the point lies on the line (plane) s_i.nu = bound" when
/// enumerating the faces of the arrangement.
constexpr double kOnLineRelTol = 1e-11;
/// Two ray directions of the 3-row enumeration's local arrangement closer
/// than this angle are the same ray (the crossing line of two pairs of
/// planes through one line of the arrangement).
constexpr double kSameRayRad = 1e-9;
/// Newton iterations before handing over to the enumeration. The fast path
/// needs 1-3 on the paper's problems; failing to converge only costs time.
constexpr int kMaxNewtonIterations = 40;
/// Regularisation of a singular piece Hessian H_F (fewer than R independent
/// free cables): the step is (H_F + kRegularisation S S^T)^{-1} grad g.
constexpr double kRegularisation = 1e-3;

template <int MaxN>
using WorkVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, MaxN, 1>;
template <int MaxN>
constexpr int twice() {
  return MaxN == Eigen::Dynamic ? Eigen::Dynamic : 2 * MaxN;
}

enum class Side : signed char { Lower, Free, Upper };

/// Problem data shared by both solution paths. The box is either one pair
/// (t_min, t_max) for every cable, or per-cable bounds lo_ptr[i], hi_ptr[i]
/// (allocate(S, W, lower, upper)); lo(i), hi(i), hasHi(i) hide the difference.
template <int R>
struct Problem {
  const StructureMatrixR<R>& S;  ///< eq. (6), R x n
  VecR<R> W;                     ///< N (and N m for the moment row)
  double t_min;              ///< N (used when lo_ptr is null)
  double t_max;              ///< N, may be +inf (used when hi_ptr is null)
  bool has_max;              ///< t_max finite
  const double* lo_ptr = nullptr;  ///< per-cable lower bounds, N, or null
  const double* hi_ptr = nullptr;  ///< per-cable upper bounds, N (may be +inf), or null

  int n() const { return static_cast<int>(S.cols()); }
  double lo(int i) const { return lo_ptr ? lo_ptr[i] : t_min; }
  double hi(int i) const { return hi_ptr ? hi_ptr[i] : t_max; }
  bool hasHi(int i) const { return hi_ptr ? std::isfinite(hi_ptr[i]) : has_max; }
  double clamp(int i, double a) const { return std::min(std::max(a, lo(i)), hi(i)); }
  /// |W| + sum |s_i| |T_i|: the size of the terms that make up S T - W.
  template <class V>
  double wrenchScale(const V& T) const {
    double scale = W.norm();
    for (int i = 0; i < n(); ++i) scale += S.col(i).norm() * std::abs(T[i]);
    return scale;
  }
  /// Size of the terms compared with the bounds for cable i at multiplier nu.
  double boundScale(int i, const VecR<R>& nu) const {
    return S.col(i).norm() * nu.norm() + std::abs(lo(i)) + (hasHi(i) ? std::abs(hi(i)) : 0.0);
  }
  /// The same box for another structure matrix and wrench (the reduced
  /// problem of the 3-row fallback).
  template <int Q>
  Problem<Q> withStructure(const StructureMatrixR<Q>& S_other, const VecR<Q>& W_other) const {
    Problem<Q> other{S_other, W_other, t_min, t_max, has_max};
    other.lo_ptr = lo_ptr;
    other.hi_ptr = hi_ptr;
    return other;
  }
};

/// Solves H x = b for a symmetric PSD R x R matrix H (a piece Hessian
/// H_F = S_F S_F^T or S S^T), with the relative rank test invertible().
template <int R>
class SymmetricSolve;

/// 2x2: determinant-based singularity test and Cramer's rule.
template <>
class SymmetricSolve<2> {
 public:
  explicit SymmetricSolve(const Eigen::Matrix2d& H) : m_H(H) {}
  bool invertible() const {
    const double tr = m_H.trace();
    const double det = m_H(0, 0) * m_H(1, 1) - m_H(0, 1) * m_H(1, 0);
    // det = l1 l2 and tr = l1 + l2 <= 2 l1, so det > tol tr^2 gives
    // l2 / l1 > tol (up to a factor 4).
    return tr > 0 && det > kRankRelTol * tr * tr;
  }
  Vec2 solve(const Vec2& b) const {
    const Eigen::Matrix2d& H = m_H;
    const double det = H(0, 0) * H(1, 1) - H(0, 1) * H(1, 0);
    return Vec2(H(1, 1) * b[0] - H(0, 1) * b[1], H(0, 0) * b[1] - H(1, 0) * b[0]) / det;
  }

 private:
  Eigen::Matrix2d m_H;
};

/// 3x3: P^T H P = L D L^T with diagonal pivoting (the largest remaining
/// diagonal entry first, no heap). For PSD H the pivots satisfy
/// d_0 <= lambda_max (a diagonal entry) and d_2 >= lambda_min (the last
/// pivot is a Schur complement, whose eigenvalues are >= those of H), so
/// d_2 <= kRankRelTol d_0 only when lambda_min <= kRankRelTol lambda_max:
/// the test never calls a well-conditioned H singular, and a pivoted
/// Cholesky of a 3x3 does not hide a small eigenvalue behind large pivots
/// by more than a small constant factor.
template <>
class SymmetricSolve<3> {
 public:
  explicit SymmetricSolve(const Eigen::Matrix3d& H) : m_A(H) {
    for (int k = 0; k < 3; ++k) {
      int p = k;
      for (int j = k + 1; j < 3; ++j)
        if (m_A(j, j) > m_A(p, p)) p = j;
      if (p != k) {
        m_A.row(k).swap(m_A.row(p));
        m_A.col(k).swap(m_A.col(p));
        std::swap(m_perm[k], m_perm[p]);
      }
      m_d[k] = m_A(k, k);
      if (!(m_d[k] > 0)) {
        m_positive = false;
        return;
      }
      for (int i = k + 1; i < 3; ++i) m_A(i, k) /= m_d[k];  // L below the diagonal
      for (int i = k + 1; i < 3; ++i)
        for (int j = k + 1; j <= i; ++j) m_A(i, j) -= m_A(i, k) * m_d[k] * m_A(j, k);
      for (int i = k + 1; i < 3; ++i)
        for (int j = i + 1; j < 3; ++j) m_A(i, j) = m_A(j, i);  // keep the trailing block symmetric
    }
  }
  bool invertible() const { return m_positive && m_d[2] > kRankRelTol * m_d[0]; }
  /// Valid when the pivots are positive (invertible(), or H positive definite).
  Vec3 solve(const Vec3& b) const {
    Vec3 y;
    for (int k = 0; k < 3; ++k) y[k] = b[m_perm[k]];
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < k; ++j) y[k] -= m_A(k, j) * y[j];  // L y = P^T b
    for (int k = 0; k < 3; ++k) y[k] /= m_d[k];
    for (int k = 2; k >= 0; --k)
      for (int j = k + 1; j < 3; ++j) y[k] -= m_A(j, k) * y[j];  // L^T z = D^-1 y
    Vec3 x;
    for (int k = 0; k < 3; ++k) x[m_perm[k]] = y[k];
    return x;
  }

 private:
  Eigen::Matrix3d m_A;  // L (strictly lower part), trailing blocks while factoring
  std::array<double, 3> m_d{0, 0, 0};
  std::array<int, 3> m_perm{0, 1, 2};
  bool m_positive = true;
};

// ================================================================ fast path

enum class NewtonOutcome { Converged, CertifiedInfeasible, NotConverged };

/// Exact line search: the maximiser alpha >= 0 of g(nu + alpha d). With
/// a = S^T nu and c = S^T d,
///     phi'(alpha) = d.W - sum_i c_i clamp(a_i + alpha c_i)
/// is continuous, piecewise linear and non-increasing; its root is found by
/// walking the breakpoints. Sets `unbounded` when phi' stays positive for
/// ever (certificate of infeasibility). Independent of the row count: only
/// a and c enter.
template <int MaxN, int R>
double exactLineSearch(const Problem<R>& p, const WorkVec<MaxN>& a, const WorkVec<MaxN>& c,
                       double dW, double certificate_tol, bool& unbounded) {
  const int n = p.n();
  unbounded = false;
  auto phiPrime = [&](double alpha) {
    double v = dW;
    for (int i = 0; i < n; ++i) v -= c[i] * p.clamp(i, a[i] + alpha * c[i]);
    return v;
  };
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, twice<MaxN>(), 1> breaks(2 * n);
  int m = 0;
  for (int i = 0; i < n; ++i) {
    if (c[i] == 0) continue;
    const double to_min = (p.lo(i) - a[i]) / c[i];
    if (to_min > 0) breaks[m++] = to_min;
    if (p.hasHi(i)) {
      const double to_max = (p.hi(i) - a[i]) / c[i];
      if (to_max > 0) breaks[m++] = to_max;
    }
  }
  std::sort(breaks.data(), breaks.data() + m);

  double prev = 0, f_prev = phiPrime(0);
  if (!(f_prev > 0)) return 0;  // not an ascent direction (round-off)
  for (int k = 0; k < m; ++k) {
    const double f = phiPrime(breaks[k]);
    if (f <= 0) return prev + f_prev * (breaks[k] - prev) / (f_prev - f);  // linear piece
    prev = breaks[k];
    f_prev = f;
  }
  // Beyond the last breakpoint only cables with c_i > 0 and no upper bound
  // are still free; phi' falls with slope -sum c_i^2 over them.
  double slope = 0;
  for (int i = 0; i < n; ++i)
    if (c[i] > 0 && !p.hasHi(i)) slope -= c[i] * c[i];
  if (slope < 0) return prev + f_prev / -slope;
  // phi' constant: g grows without bound iff d.W > max_{T in box} d.S T.
  unbounded = f_prev > certificate_tol;
  return prev;
}

/// Semismooth Newton ascent on the dual; see the file comment. On
/// Converged, T holds the exact tensions of the identified active set.
template <int MaxN, int R>
NewtonOutcome newtonDual(const Problem<R>& p, Eigen::VectorXd& T, int& iterations) {
  const int n = p.n();
  const auto& S = p.S;
  iterations = 0;

  MatR<R> G = MatR<R>::Zero();  // S S^T
  for (int i = 0; i < n; ++i) G.noalias() += S.col(i) * S.col(i).transpose();
  const SymmetricSolve<R> G_solve(G);
  if (!G_solve.invertible()) return NewtonOutcome::NotConverged;  // rank S < R

  // Start from the unconstrained least-norm solution T = S^T (S S^T)^{-1} W.
  VecR<R> nu = G_solve.solve(p.W);
  WorkVec<MaxN> a(n), c(n);
  Eigen::Matrix<signed char, Eigen::Dynamic, 1, 0, MaxN, 1> side(n);

  for (iterations = 1; iterations <= kMaxNewtonIterations; ++iterations) {
    // Active set at nu and the quadratic piece of g it selects.
    VecR<R> b = p.W;  // W - S_B T_B
    MatR<R> H = MatR<R>::Zero();
    for (int i = 0; i < n; ++i) {
      a[i] = S.col(i).dot(nu);
      if (a[i] <= p.lo(i)) {
        side[i] = static_cast<signed char>(Side::Lower);
        b -= p.lo(i) * S.col(i);
      } else if (a[i] >= p.hi(i)) {
        side[i] = static_cast<signed char>(Side::Upper);
        b -= p.hi(i) * S.col(i);
      } else {
        side[i] = static_cast<signed char>(Side::Free);
        H.noalias() += S.col(i) * S.col(i).transpose();
      }
    }

    VecR<R> d;
    const SymmetricSolve<R> H_solve(H);
    if (H_solve.invertible()) {
      // Newton point = maximiser of this piece. Accept it if its own clamp
      // pattern is the same active set (to round-off): then it satisfies
      // stationarity, complementarity with the right multiplier signs, and
      // S T = W.
      const VecR<R> nu_newton = H_solve.solve(b);
      bool consistent = true;
      for (int i = 0; i < n && consistent; ++i) {
        const double an = S.col(i).dot(nu_newton);
        const double tol = kRoundoffRelTol * p.boundScale(i, nu_newton);
        switch (static_cast<Side>(side[i])) {
          case Side::Lower: consistent = an <= p.lo(i) + tol; break;
          case Side::Upper: consistent = an >= p.hi(i) - tol; break;
          case Side::Free:
            consistent = an >= p.lo(i) - tol && (!p.hasHi(i) || an <= p.hi(i) + tol);
            break;
        }
      }
      if (consistent) {
        for (int i = 0; i < n; ++i) {
          switch (static_cast<Side>(side[i])) {
            case Side::Lower: T[i] = p.lo(i); break;
            case Side::Upper: T[i] = p.hi(i); break;
            case Side::Free: T[i] = p.clamp(i, S.col(i).dot(nu_newton)); break;  // clip round-off
          }
        }
        const double residual = (S * T - p.W).norm();
        if (residual <= kFeasibleRelTol * p.wrenchScale(T)) return NewtonOutcome::Converged;
        return NewtonOutcome::NotConverged;  // H_F too ill-conditioned: enumerate
      }
      d = nu_newton - nu;
    } else {
      // Fewer than R independent free cables: regularised step.
      for (int i = 0; i < n; ++i) T[i] = p.clamp(i, a[i]);
      const VecR<R> grad = p.W - S * T;  // = W - S clamp(S^T nu)
      if (grad.norm() <= kFeasibleRelTol * p.wrenchScale(T)) return NewtonOutcome::Converged;
      d = SymmetricSolve<R>(H + kRegularisation * G).solve(grad);
    }

    // Exact line search along d (g strictly increases: no cycling).
    for (int i = 0; i < n; ++i) c[i] = S.col(i).dot(d);
    double bound_scale = p.W.norm();
    for (int i = 0; i < n; ++i)
      bound_scale += S.col(i).norm() * (std::abs(p.lo(i)) + (p.hasHi(i) ? std::abs(p.hi(i)) : 0.0));
    const double certificate_tol = kVerifyRelTol * d.norm() * bound_scale;
    bool unbounded = false;
    const double alpha = exactLineSearch<MaxN>(p, a, c, d.dot(p.W), certificate_tol, unbounded);
    if (unbounded) return NewtonOutcome::CertifiedInfeasible;
    if (!(alpha > 0) || !std::isfinite(alpha)) return NewtonOutcome::NotConverged;
    nu += alpha * d;
  }
  iterations = kMaxNewtonIterations;
  return NewtonOutcome::NotConverged;
}
// ============================================================ enumeration

/// A candidate active set: one character per cable, 'L', 'F' or 'U'.
using Pattern = std::string;

/// Clamp pattern of the point nu; `on[i]` records whether nu lies on the
/// line s_i.nu = T_min (1) or s_i.nu = T_max (2), within kOnLineRelTol.
template <int R>
void classify(const Problem<R>& p, const std::common_type_t<VecR<R>>& nu, Pattern& pattern,
              std::vector<signed char>& on) {  // nu not deduced: expressions convert
  const int n = p.n();
  pattern.assign(n, 'L');
  on.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    const double a = p.S.col(i).dot(nu);
    const double tol = kOnLineRelTol * p.boundScale(i, nu);
    if (std::abs(a - p.lo(i)) <= tol) {
      pattern[i] = 'L';
      on[i] = 1;
    } else if (p.hasHi(i) && std::abs(a - p.hi(i)) <= tol) {
      pattern[i] = 'U';
      on[i] = 2;
    } else if (a < p.lo(i)) {
      pattern[i] = 'L';
    } else if (a > p.hi(i)) {
      pattern[i] = 'U';
    } else {
      pattern[i] = 'F';
    }
  }
}

/// 2 rows: every clamp pattern of a face of the arrangement of the lines
/// s_i.nu = T_min and s_i.nu = T_max (zero columns have no line; their
/// cable is always at T_min, which is what clamp(0) gives).
std::vector<Pattern> arrangementPatterns(const Problem<2>& p) {
  struct Line {
    int cable;
    double bound;   // N
    signed char which;  // 1 = T_min, 2 = T_max
    Vec2 s;
    Vec2 point;     // closest point to the origin
    Vec2 along;     // unit direction of the line
  };
  std::vector<Line> lines;
  for (int i = 0; i < p.n(); ++i) {
    const Vec2 s = p.S.col(i);
    const double s2 = s.squaredNorm();
    if (s2 == 0) continue;
    const Vec2 along = Vec2(-s.y(), s.x()) / std::sqrt(s2);
    lines.push_back({i, p.lo(i), 1, s, p.lo(i) * s / s2, along});
    if (p.hasHi(i)) lines.push_back({i, p.hi(i), 2, s, p.hi(i) * s / s2, along});
  }

  std::vector<Pattern> patterns;
  Pattern pattern;
  std::vector<signed char> on;
  classify(p, Vec2::Zero(), pattern, on);  // covers "no lines at all"
  patterns.push_back(pattern);

  // Vertices, and where they sit along each line.
  std::vector<std::vector<double>> stops(lines.size());
  for (size_t j = 0; j < lines.size(); ++j) {
    for (size_t k = j + 1; k < lines.size(); ++k) {
      const Vec2& sj = lines[j].s;
      const Vec2& sk = lines[k].s;
      const double cross = sj.x() * sk.y() - sj.y() * sk.x();
      if (std::abs(cross) <= kParallelRelTol * sj.norm() * sk.norm()) continue;
      const Vec2 v((lines[j].bound * sk.y() - lines[k].bound * sj.y()) / cross,
                   (sj.x() * lines[k].bound - sk.x() * lines[j].bound) / cross);
      classify(p, v, pattern, on);
      pattern[lines[j].cable] = lines[j].which == 1 ? 'L' : 'U';
      pattern[lines[k].cable] = lines[k].which == 1 ? 'L' : 'U';
      patterns.push_back(pattern);
      stops[j].push_back(lines[j].along.dot(v));
      stops[k].push_back(lines[k].along.dot(v));
    }
  }

  // Edges: between consecutive vertices, beyond the extreme ones, or the
  // whole line if nothing crosses it; each with the cells on both sides.
  std::vector<double> samples;
  for (size_t k = 0; k < lines.size(); ++k) {
    auto& t = stops[k];
    std::sort(t.begin(), t.end());
    samples.clear();
    if (t.empty()) {
      samples.push_back(0.0);
    } else {
      double reach = std::max({t.back() - t.front(), std::abs(t.front()), std::abs(t.back()),
                               lines[k].point.norm()});
      if (!(reach > 0)) reach = 1.0;
      samples.push_back(t.front() - reach);
      for (size_t q = 0; q + 1 < t.size(); ++q) samples.push_back(0.5 * (t[q] + t[q + 1]));
      samples.push_back(t.back() + reach);
    }
    const Line& line = lines[k];
    const Vec2 normal = line.s.normalized();
    for (double tk : samples) {
      classify(p, line.point + tk * line.along, pattern, on);
      pattern[line.cable] = line.which == 1 ? 'L' : 'U';
      on[line.cable] = line.which;
      patterns.push_back(pattern);
      for (double side : {+1.0, -1.0}) {
        Pattern cell = pattern;
        for (int i = 0; i < p.n(); ++i) {
          if (on[i] == 0) continue;
          const double rate = side * p.S.col(i).dot(normal);  // d a_i / d(step)
          if (on[i] == 1 && rate > 0) cell[i] = 'F';
          if (on[i] == 2 && rate < 0) cell[i] = 'F';
        }
        patterns.push_back(cell);
      }
    }
  }
  std::sort(patterns.begin(), patterns.end());
  patterns.erase(std::unique(patterns.begin(), patterns.end()), patterns.end());
  return patterns;
}

/// Sign of s.d for a unit (or zero) d, 0 when s is orthogonal to d to
/// round-off; s_norm = |s|.
int directionSign(const Vec3& s, double s_norm, const Vec3& d) {
  const double v = s.dot(d);
  if (std::abs(v) <= kParallelRelTol * s_norm) return 0;
  return v > 0 ? 1 : -1;
}

/// The patterns of the 3-row enumeration while they are collected: up to 32
/// cables as integer codes (2 bits per cable: 0 'L', 1 'F', 2 'U'), which
/// sort and de-duplicate ~10x faster than strings; beyond that as strings.
class PatternSet {
 public:
  explicit PatternSet(int n) : m_n(n) {}
  static constexpr int kMaxCoded = 32;
  void add(const Pattern& pattern) {
    if (m_n > kMaxCoded) {
      m_strings.push_back(pattern);
      return;
    }
    std::uint64_t code = 0;
    for (int i = 0; i < m_n; ++i)
      code |= static_cast<std::uint64_t>(pattern[i] == 'L' ? 0 : (pattern[i] == 'F' ? 1 : 2)) << (2 * i);
    m_codes.push_back(code);
  }
  /// A pattern already coded as above (n <= 32).
  void addCode(std::uint64_t code) { m_codes.push_back(code); }
  bool coded() const { return m_n <= kMaxCoded; }
  std::vector<Pattern> distinct() {
    std::vector<Pattern> patterns;
    if (!coded()) {
      std::sort(m_strings.begin(), m_strings.end());
      m_strings.erase(std::unique(m_strings.begin(), m_strings.end()), m_strings.end());
      return std::move(m_strings);
    }
    std::sort(m_codes.begin(), m_codes.end());
    m_codes.erase(std::unique(m_codes.begin(), m_codes.end()), m_codes.end());
    patterns.reserve(m_codes.size());
    for (const std::uint64_t code : m_codes) {
      Pattern pattern(m_n, 'L');
      for (int i = 0; i < m_n; ++i) pattern[i] = "LFU"[(code >> (2 * i)) & 3];
      patterns.push_back(std::move(pattern));
    }
    return patterns;
  }

 private:
  int m_n;
  std::vector<std::uint64_t> m_codes;
  std::vector<Pattern> m_strings;
};

/// 3 rows, rank S = 3: every clamp pattern of a face of the arrangement of
/// the planes s_i.nu = lower_i, s_i.nu = upper_i in R^3, found from the
/// local arrangement at each vertex (see "4. Fallback" in the file
/// comment). The cable of a zero column has no plane and is at its lower
/// bound, as clamp(0) gives.
std::vector<Pattern> arrangementPatterns(const Problem<3>& p) {
  const int n = p.n();
  struct Plane {
    int cable;
    double bound;  // N
    bool upper;    // the plane s_i.nu = upper_i (else lower_i)
  };
  std::vector<Plane> planes;
  std::vector<double> norms(n);  // |s_i|
  for (int i = 0; i < n; ++i) {
    norms[i] = p.S.col(i).norm();
    if (norms[i] == 0) continue;
    planes.push_back({i, p.lo(i), false});
    // lower == upper (a fixed cable): one plane; the states below then
    // give 'L' on it and below, 'U' above, both T_i = lower_i.
    if (p.hasHi(i) && p.hi(i) != p.lo(i)) planes.push_back({i, p.hi(i), true});
  }

  PatternSet patterns(n);
  Pattern pattern;
  std::vector<signed char> on;
  classify(p, Vec3::Zero(), pattern, on);  // a witness if there were no vertex
  patterns.add(pattern);

  // Per vertex q: where each cable's a_i = s_i.q sits against its bounds
  // (-1 below, 0 on the plane to kOnLineRelTol, +1 above), the cables whose
  // planes pass through q, and the ray directions of their local arrangement.
  std::vector<signed char> lower_state(n), upper_state(n);
  std::vector<int> through;
  std::vector<Vec3> rays;
  std::vector<double> angles;
  Pattern base;
  std::uint64_t base_code = 0;
  // Local patterns already emitted at this vertex (codes over the cables
  // through q, base 3), when there are at most 5 of them: most repeat.
  std::array<bool, 243> seen{};
  // The pattern of the face that leaves q in direction d1 (then d2, for the
  // cones beside a 2-face): a cable through q takes the side of the first
  // of d1, d2 that is not parallel to its plane (none: it stays on it).
  auto emit = [&](const Vec3& d1, const Vec3& d2) {
    int local = 0;
    std::uint64_t code = base_code;
    if (!patterns.coded()) pattern = base;
    for (size_t t = 0; t < through.size(); ++t) {
      const int i = through[t];
      const Vec3 s = p.S.col(i);
      int delta = directionSign(s, norms[i], d1);
      if (delta == 0) delta = directionSign(s, norms[i], d2);
      const int lower = lower_state[i] == 0 ? delta : lower_state[i];
      const int upper = upper_state[i] == 0 ? delta : upper_state[i];
      const int side = lower <= 0 ? 0 : (upper >= 0 ? 2 : 1);  // 'L', 'U', 'F'
      local = 3 * local + side;
      code |= static_cast<std::uint64_t>(side) << (2 * i);
      if (!patterns.coded()) pattern[i] = "LFU"[side];
    }
    if (through.size() <= 5) {
      if (seen[local]) return;
      seen[local] = true;
    }
    if (patterns.coded()) patterns.addCode(code);
    else patterns.add(pattern);
  };

  const size_t m = planes.size();
  for (size_t j = 0; j < m; ++j) {
    for (size_t k = j + 1; k < m; ++k) {
      if (planes[k].cable == planes[j].cable) continue;  // parallel
      for (size_t l = k + 1; l < m; ++l) {
        if (planes[l].cable == planes[j].cable || planes[l].cable == planes[k].cable) continue;
        const int cj = planes[j].cable, ck = planes[k].cable, cl = planes[l].cable;
        const Vec3 sj = p.S.col(cj), sk = p.S.col(ck), sl = p.S.col(cl);
        const Vec3 skl = sk.cross(sl);
        const double det = sj.dot(skl);
        if (std::abs(det) <= kParallelRelTol * norms[cj] * norms[ck] * norms[cl]) continue;
        // The vertex: s_j.q = b_j, s_k.q = b_k, s_l.q = b_l (Cramer's rule).
        const Vec3 q = (planes[j].bound * skl + planes[k].bound * sl.cross(sj) +
                        planes[l].bound * sj.cross(sk)) / det;
        const double q_norm = q.norm();

        for (int i = 0; i < n; ++i) {
          const double a = p.S.col(i).dot(q);
          const double tol = kOnLineRelTol * (norms[i] * q_norm + std::abs(p.lo(i)) +
                                              (p.hasHi(i) ? std::abs(p.hi(i)) : 0.0));  // boundScale
          lower_state[i] = std::abs(a - p.lo(i)) <= tol ? 0 : (a < p.lo(i) ? -1 : 1);
          upper_state[i] = !p.hasHi(i) ? -1 : (std::abs(a - p.hi(i)) <= tol ? 0 : (a < p.hi(i) ? -1 : 1));
        }
        for (const size_t e : {j, k, l}) {  // the defining planes, whatever round-off says
          const int c = planes[e].cable;
          (planes[e].upper ? upper_state : lower_state)[c] = 0;
          if (!planes[e].upper && p.hi(c) == p.lo(c)) upper_state[c] = 0;
        }
        through.clear();
        base_code = 0;
        if (!patterns.coded()) base.assign(n, 'L');
        for (int i = 0; i < n; ++i) {
          if ((lower_state[i] == 0 || upper_state[i] == 0) && norms[i] > 0) {
            through.push_back(i);
            continue;
          }
          const int side = lower_state[i] <= 0 ? 0 : (upper_state[i] >= 0 ? 2 : 1);
          base_code |= static_cast<std::uint64_t>(side) << (2 * i);
          if (!patterns.coded()) base[i] = "LFU"[side];
        }
        seen.fill(false);

        // The local arrangement of the planes through q is central: its
        // faces are q itself, the rays along the intersections of two
        // planes, the sectors between consecutive rays within one plane,
        // and the cones on either side of each sector.
        emit(Vec3::Zero(), Vec3::Zero());
        rays.clear();
        for (size_t x = 0; x < through.size(); ++x) {
          for (size_t y = x + 1; y < through.size(); ++y) {
            const Vec3 c = p.S.col(through[x]).cross(p.S.col(through[y]));
            const double c_norm = c.norm();
            if (c_norm <= kParallelRelTol * norms[through[x]] * norms[through[y]]) continue;
            rays.push_back(c / c_norm);
            rays.push_back(-rays.back());
          }
        }
        for (const Vec3& r : rays) emit(r, Vec3::Zero());
        for (int i : through) {
          const Vec3 normal = p.S.col(i) / norms[i];
          angles.clear();
          Vec3 u = Vec3::Zero(), v = Vec3::Zero();
          for (const Vec3& r : rays) {
            if (directionSign(normal, 1.0, r) != 0) continue;  // not in this plane
            if (u.squaredNorm() == 0) {
              u = r;
              v = normal.cross(u);
            }
            angles.push_back(std::atan2(r.dot(v), r.dot(u)));
          }
          if (angles.empty()) continue;  // no other plane crosses it here
          std::sort(angles.begin(), angles.end());
          angles.push_back(angles.front() + 2 * kPi);
          for (size_t e = 0; e + 1 < angles.size(); ++e) {
            if (!(angles[e + 1] - angles[e] > kSameRayRad)) continue;  // the same ray twice
            const double mid = 0.5 * (angles[e] + angles[e + 1]);
            const Vec3 in_sector = std::cos(mid) * u + std::sin(mid) * v;
            emit(in_sector, Vec3::Zero());
            emit(in_sector, normal);
            emit(in_sector, -normal);
          }
        }
      }
    }
  }
  return patterns.distinct();
}

struct Candidate {
  Eigen::VectorXd T;   ///< N
  double residual = 0; ///< ||S T - W||, N
  double norm = 0;     ///< ||T||, N
  bool verified = false;
};

/// Check (c) of the file comment: some multiplier nu + z, z in the span of
/// the first k columns of Z (the null space of S_F^T, k = 0, 1 or 2),
/// reproduces the bound cables: s_i.(nu + z) <= T_min on 'L', >= T_max on
/// 'U', each to kVerifyRelTol. A small linear feasibility problem in z:
///   k = 0: z = 0;
///   k = 1: an interval, intersected constraint by constraint;
///   k = 2: a polygon in the plane, tried at z = 0, at the foot of every
///          boundary line and at the crossing of every two of them (a
///          non-empty polygon has a vertex, which is a crossing, or
///          contains a line, and then one of its boundary lines, or is the
///          plane).
template <int R>
bool boundCablesHaveMultiplier(const Problem<R>& p, const Pattern& pattern, const VecR<R>& nu,
                               const MatR<R>& Z, int k) {
  const int n = p.n();
  const auto& S = p.S;
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  std::vector<Vec2> coefs;  // k = 2: constraints coef.z <= slack
  std::vector<double> slacks;
  for (int i = 0; i < n; ++i) {
    if (pattern[i] == 'F') continue;
    const double a = S.col(i).dot(nu);
    const double tol = kVerifyRelTol * p.boundScale(i, nu);
    // Constraint  sign * (a + z.sigma) <= sign * bound  in z.
    const double sign = pattern[i] == 'L' ? 1.0 : -1.0;
    const double slack = sign * ((pattern[i] == 'L' ? p.lo(i) : p.hi(i)) - a) + tol;  // >= sign*z.sigma
    if (k == 2) {
      const Vec2 coef = sign * Vec2(S.col(i).dot(Z.col(0)), S.col(i).dot(Z.col(1)));
      if (coef.norm() <= kParallelRelTol * S.col(i).norm()) {
        if (!(slack >= 0)) return false;
      } else {
        coefs.push_back(coef);
        slacks.push_back(slack);
      }
      continue;
    }
    const double sigma = k == 1 ? S.col(i).dot(Z.col(0)) : 0.0;
    const double coef = sign * sigma;
    if (std::abs(sigma) <= kParallelRelTol * S.col(i).norm()) {
      if (!(slack >= 0)) return false;
    } else if (coef > 0) {
      hi = std::min(hi, slack / coef);
    } else {
      lo = std::max(lo, slack / coef);
    }
  }
  if (k < 2) return lo <= hi;

  auto feasible = [&](const Vec2& z) {
    for (size_t c = 0; c < coefs.size(); ++c)
      if (coefs[c].dot(z) > slacks[c] + kRoundoffRelTol * (std::abs(slacks[c]) + coefs[c].norm() * z.norm()))
        return false;
    return true;
  };
  if (feasible(Vec2::Zero())) return true;
  for (size_t c = 0; c < coefs.size(); ++c) {
    if (feasible(slacks[c] / coefs[c].squaredNorm() * coefs[c])) return true;
    for (size_t e = c + 1; e < coefs.size(); ++e) {
      const double cross = coefs[c].x() * coefs[e].y() - coefs[c].y() * coefs[e].x();
      if (std::abs(cross) <= kParallelRelTol * coefs[c].norm() * coefs[e].norm()) continue;
      const Vec2 z((slacks[c] * coefs[e].y() - slacks[e] * coefs[c].y()) / cross,
                   (coefs[c].x() * slacks[e] - coefs[e].x() * slacks[c]) / cross);
      if (feasible(z)) return true;
    }
  }
  return false;
}

/// T_B = bounds, T_F = pinv(S_F)(W - S_B T_B), and the checks (a)-(c) of the
/// file comment.
template <int R>
Candidate evaluate(const Problem<R>& p, const Pattern& pattern) {
  const int n = p.n();
  const auto& S = p.S;
  Candidate cand;
  cand.T.resize(n);
  VecR<R> b = p.W;
  MatR<R> H = MatR<R>::Zero();
  for (int i = 0; i < n; ++i) {
    if (pattern[i] == 'L') {
      cand.T[i] = p.lo(i);
      b -= p.lo(i) * S.col(i);
    } else if (pattern[i] == 'U') {
      cand.T[i] = p.hi(i);
      b -= p.hi(i) * S.col(i);
    } else {
      H.noalias() += S.col(i) * S.col(i).transpose();
    }
  }

  // nu = pinv(H) b from the eigen-decomposition of the symmetric PSD H,
  // eigenvalues below kRankRelTol lambda_max dropped; Z spans the rest.
  int rank = 0;
  VecR<R> nu = VecR<R>::Zero();
  MatR<R> Z = MatR<R>::Zero();  // the first R - rank columns span the null space of H
  int nullity = 0;
  if constexpr (R == 2) {
    // Closed form for 2x2.
    const double half_tr = 0.5 * H.trace();
    const double half_diff = 0.5 * (H(0, 0) - H(1, 1));
    const double disc = std::hypot(half_diff, H(0, 1));
    const double l1 = half_tr + disc, l2 = half_tr - disc;
    Vec2 v1 = half_diff >= 0 ? Vec2(half_diff + disc, H(0, 1)) : Vec2(H(0, 1), disc - half_diff);
    v1 = v1.norm() > 0 ? v1.normalized() : Vec2(1, 0);
    const Vec2 v2(-v1.y(), v1.x());
    rank = !(l1 > 0) ? 0 : (l2 <= kRankRelTol * l1 ? 1 : 2);
    if (rank >= 1) nu += v1.dot(b) / l1 * v1;
    if (rank == 2) nu += v2.dot(b) / l2 * v2;
    if (rank == 1) {
      Z.col(0) = v2;
      nullity = 1;
    }
  } else {
    const Eigen::SelfAdjointEigenSolver<MatR<R>> eig(H);  // ascending eigenvalues
    const double l_max = eig.eigenvalues()[R - 1];
    for (int e = 0; e < R; ++e) {
      const double l = eig.eigenvalues()[e];
      if (l_max > 0 && l > kRankRelTol * l_max) {
        ++rank;
        nu += eig.eigenvectors().col(e).dot(b) / l * eig.eigenvectors().col(e);
      } else {
        Z.col(nullity++) = eig.eigenvectors().col(e);
      }
    }
  }

  bool ok = true;
  // (a) free tensions inside the box (to tolerance), then clipped exactly.
  for (int i = 0; i < n; ++i) {
    if (pattern[i] != 'F') continue;
    const double t = S.col(i).dot(nu);
    const double tol = kVerifyRelTol * p.boundScale(i, nu);
    if (t < p.lo(i) - tol || (p.hasHi(i) && t > p.hi(i) + tol)) ok = false;
    cand.T[i] = p.clamp(i, t);
  }
  // (b) least-squares optimality of T for ||S T - W|| over the box.
  const VecR<R> r = p.W - S * cand.T;
  const double wrench_scale = p.wrenchScale(cand.T);
  for (int i = 0; i < n && ok; ++i) {
    const double g = S.col(i).dot(r);
    const double tol = kVerifyRelTol * S.col(i).norm() * wrench_scale;
    if (pattern[i] == 'F') ok = std::abs(g) <= tol;
    if (pattern[i] == 'L') ok = g <= tol;
    if (pattern[i] == 'U') ok = g >= -tol;
  }
  // (c) For rank 0 the pattern came from a point of the arrangement, which
  // is a witness.
  if (ok && rank >= 1) ok = boundCablesHaveMultiplier(p, pattern, nu, Z, nullity);
  cand.residual = r.norm();
  cand.norm = cand.T.norm();
  cand.verified = ok;
  return cand;
}

/// Lexicographic comparison: smaller residual first (to round-off), then
/// smaller norm.
bool better(const Candidate& x, const Candidate& y, double residual_tol) {
  if (x.residual < y.residual - residual_tol) return true;
  if (x.residual > y.residual + residual_tol) return false;
  return x.norm < y.norm;
}

template <int R>
AllocationResult solveByEnumeration(const Problem<R>& p, int prior_iterations) {
  const std::vector<Pattern> patterns = arrangementPatterns(p);
  double residual_tol = kFeasibleRelTol * p.W.norm();
  Candidate best_verified, best_any;
  bool have_verified = false, have_any = false;
  for (const Pattern& pattern : patterns) {
    Candidate cand = evaluate(p, pattern);
    const double tol = residual_tol + kFeasibleRelTol * p.wrenchScale(cand.T);
    if (cand.verified && (!have_verified || better(cand, best_verified, tol))) {
      best_verified = cand;
      have_verified = true;
    }
    if (!have_any || better(cand, best_any, tol)) {
      best_any = cand;
      have_any = true;
    }
  }
  AllocationResult result;
  result.iterations = prior_iterations + static_cast<int>(patterns.size());
  const Candidate& chosen = have_verified ? best_verified : best_any;
  result.tensions_N = chosen.T;
  result.wrench_residual_N = chosen.residual;
  if (!have_verified)
    result.status = AllocationStatus::SolverFailed;
  else if (chosen.residual <= kFeasibleRelTol * p.wrenchScale(chosen.T))
    result.status = AllocationStatus::Optimal;
  else
    result.status = AllocationStatus::Infeasible;
  return result;
}

// ================================================================ allocator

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
  const NewtonOutcome outcome = newtonDual<MaxN>(p, result.tensions_N, iterations);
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
  return solveByEnumeration(p, iterations);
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
