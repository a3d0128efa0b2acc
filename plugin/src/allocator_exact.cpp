// ExactAllocator: exact solution of the static tension-allocation QP
//
//     minimise ||T||^2   s.t.   S T = W   (eq. 5, F = S T),   T_min <= T_i <= T_max,
//
// where S is the 2 x n structure matrix of eq. (6) (columns: unit vectors
// from the end effector towards the anchors), W the wrench in N and T the
// cable tensions in N.
//
// Method
// ------
// The KKT conditions say T = clamp(S^T nu) for a multiplier nu in R^2 (the
// bound multipliers are mu = T - S^T nu: mu_i >= 0 where T_i = T_min,
// mu_i <= 0 where T_i = T_max, 0 in between), so the problem reduces to the
// 2-D piecewise-linear equation
//
//     S clamp(S^T nu) = W,
//
// which is the stationarity condition of the concave, C^1, piecewise-quadratic
// dual function
//
//     g(nu) = nu.W - sum_i ( c_i a_i - c_i^2 / 2 ),   a = S^T nu,  c = clamp(a).
//
// 1. Fast path (rank S = 2): semismooth Newton ascent on g. At nu the free set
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
//    No heap allocation happens here for n <= kMaxFixedCables.
//
// 2. Fallback (infeasible W, rank S < 2, no convergence): finite enumeration.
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
// columns) is not an error: the QP stays well posed and goes through the
// enumeration, which returns Optimal when W is reachable and Infeasible with
// the closest feasible tensions otherwise. Non-finite S or W gives status
// SolverFailed with T = T_min for every cable and a NaN residual.
#include "cddr/allocator.hpp"

#include "allocator_bounds.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace cddr {
namespace {

using StructureMatrix = Eigen::Matrix<double, 2, Eigen::Dynamic>;
using Vec2 = Eigen::Vector2d;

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
/// A 2x2 symmetric PSD matrix counts as singular when
/// lambda_min <= kRankRelTol * lambda_max.
constexpr double kRankRelTol = 1e-12;
/// Two columns count as parallel when |s_j x s_k| <= kParallelRelTol |s_j||s_k|.
constexpr double kParallelRelTol = 1e-12;
/// ||S T - W|| <= kFeasibleRelTol (|W| + sum |s_i| T_i) counts as S T = W.
constexpr double kFeasibleRelTol = 1e-11;
/// Tolerance of the enumeration's optimality checks (a)-(c). It only picks
/// the active set; the tensions are then computed exactly from it. Wrong
/// active sets violate the checks by O(1) relative amounts.
constexpr double kVerifyRelTol = 1e-9;
/// Tolerance for "the point lies on the line s_i.nu = bound" when
/// enumerating the faces of the arrangement.
constexpr double kOnLineRelTol = 1e-11;
/// Newton iterations before handing over to the enumeration. The fast path
/// needs 1-3 on the paper's problems; failing to converge only costs time.
constexpr int kMaxNewtonIterations = 40;
/// Regularisation of a singular piece Hessian H_F (fewer than two free
/// cables): the step is (H_F + kRegularisation S S^T)^{-1} grad g.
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
struct Problem {
  const StructureMatrix& S;  ///< eq. (6), 2 x n
  Vec2 W;                    ///< N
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
  double boundScale(int i, const Vec2& nu) const {
    return S.col(i).norm() * nu.norm() + std::abs(lo(i)) + (hasHi(i) ? std::abs(hi(i)) : 0.0);
  }
};

/// Symmetric 2x2 matrix: determinant-based singularity test and inverse.
bool invertible(const Eigen::Matrix2d& H) {
  const double tr = H.trace();
  const double det = H(0, 0) * H(1, 1) - H(0, 1) * H(1, 0);
  // det = l1 l2 and tr = l1 + l2 <= 2 l1, so det > tol tr^2 gives
  // l2 / l1 > tol (up to a factor 4).
  return tr > 0 && det > kRankRelTol * tr * tr;
}
Vec2 solve2(const Eigen::Matrix2d& H, const Vec2& b) {
  const double det = H(0, 0) * H(1, 1) - H(0, 1) * H(1, 0);
  return Vec2(H(1, 1) * b[0] - H(0, 1) * b[1], H(0, 0) * b[1] - H(1, 0) * b[0]) / det;
}

// ================================================================ fast path

enum class NewtonOutcome { Converged, CertifiedInfeasible, NotConverged };

/// Exact line search: the maximiser alpha >= 0 of g(nu + alpha d). With
/// a = S^T nu and c = S^T d,
///     phi'(alpha) = d.W - sum_i c_i clamp(a_i + alpha c_i)
/// is continuous, piecewise linear and non-increasing; its root is found by
/// walking the breakpoints. Sets `unbounded` when phi' stays positive for
/// ever (certificate of infeasibility).
template <int MaxN>
double exactLineSearch(const Problem& p, const WorkVec<MaxN>& a, const WorkVec<MaxN>& c,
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
template <int MaxN>
NewtonOutcome newtonDual(const Problem& p, Eigen::VectorXd& T, int& iterations) {
  const int n = p.n();
  const auto& S = p.S;
  iterations = 0;

  Eigen::Matrix2d G = Eigen::Matrix2d::Zero();  // S S^T
  for (int i = 0; i < n; ++i) G.noalias() += S.col(i) * S.col(i).transpose();
  if (!invertible(G)) return NewtonOutcome::NotConverged;  // rank S < 2

  // Start from the unconstrained least-norm solution T = S^T (S S^T)^{-1} W.
  Vec2 nu = solve2(G, p.W);
  WorkVec<MaxN> a(n), c(n);
  Eigen::Matrix<signed char, Eigen::Dynamic, 1, 0, MaxN, 1> side(n);

  for (iterations = 1; iterations <= kMaxNewtonIterations; ++iterations) {
    // Active set at nu and the quadratic piece of g it selects.
    Vec2 b = p.W;  // W - S_B T_B
    Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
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

    Vec2 d;
    if (invertible(H)) {
      // Newton point = maximiser of this piece. Accept it if its own clamp
      // pattern is the same active set (to round-off): then it satisfies
      // stationarity, complementarity with the right multiplier signs, and
      // S T = W.
      const Vec2 nu_newton = solve2(H, b);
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
      // Fewer than two independent free cables: regularised step.
      for (int i = 0; i < n; ++i) T[i] = p.clamp(i, a[i]);
      const Vec2 grad = p.W - S * T;  // = W - S clamp(S^T nu)
      if (grad.norm() <= kFeasibleRelTol * p.wrenchScale(T)) return NewtonOutcome::Converged;
      d = solve2(H + kRegularisation * G, grad);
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
void classify(const Problem& p, const Vec2& nu, Pattern& pattern, std::vector<signed char>& on) {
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

/// Every clamp pattern of a face of the arrangement of the lines
/// s_i.nu = T_min and s_i.nu = T_max (zero columns have no line; their
/// cable is always at T_min, which is what clamp(0) gives).
std::vector<Pattern> arrangementPatterns(const Problem& p) {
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

struct Candidate {
  Eigen::VectorXd T;   ///< N
  double residual = 0; ///< ||S T - W||, N
  double norm = 0;     ///< ||T||, N
  bool verified = false;
};

/// T_B = bounds, T_F = pinv(S_F)(W - S_B T_B), and the checks (a)-(c) of the
/// file comment.
Candidate evaluate(const Problem& p, const Pattern& pattern) {
  const int n = p.n();
  const auto& S = p.S;
  Candidate cand;
  cand.T.resize(n);
  Vec2 b = p.W;
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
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

  // Eigen-decomposition of the symmetric PSD 2x2 H (closed form).
  const double half_tr = 0.5 * H.trace();
  const double half_diff = 0.5 * (H(0, 0) - H(1, 1));
  const double disc = std::hypot(half_diff, H(0, 1));
  const double l1 = half_tr + disc, l2 = half_tr - disc;
  Vec2 v1 = half_diff >= 0 ? Vec2(half_diff + disc, H(0, 1)) : Vec2(H(0, 1), disc - half_diff);
  v1 = v1.norm() > 0 ? v1.normalized() : Vec2(1, 0);
  const Vec2 v2(-v1.y(), v1.x());
  const int rank = !(l1 > 0) ? 0 : (l2 <= kRankRelTol * l1 ? 1 : 2);
  Vec2 nu = Vec2::Zero();
  if (rank >= 1) nu += v1.dot(b) / l1 * v1;
  if (rank == 2) nu += v2.dot(b) / l2 * v2;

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
  const Vec2 r = p.W - S * cand.T;
  const double wrench_scale = p.wrenchScale(cand.T);
  for (int i = 0; i < n && ok; ++i) {
    const double g = S.col(i).dot(r);
    const double tol = kVerifyRelTol * S.col(i).norm() * wrench_scale;
    if (pattern[i] == 'F') ok = std::abs(g) <= tol;
    if (pattern[i] == 'L') ok = g <= tol;
    if (pattern[i] == 'U') ok = g >= -tol;
  }
  // (c) some multiplier nu + z (z in the null space of S_F^T) reproduces the
  // bound cables: s_i.(nu + z) <= T_min on 'L', >= T_max on 'U'. For rank 0
  // the pattern came from a point of the arrangement, which is a witness.
  if (ok && rank >= 1) {
    double lo = -std::numeric_limits<double>::infinity();
    double hi = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n && ok; ++i) {
      if (pattern[i] == 'F') continue;
      const double a = S.col(i).dot(nu);
      const double tol = kVerifyRelTol * p.boundScale(i, nu);
      // Constraint  sign * (a + z sigma) <= sign * bound  in the free scalar
      // z along v2 (rank 1); fixed z = 0 for rank 2.
      const double sigma = rank == 1 ? S.col(i).dot(v2) : 0.0;
      const double sign = pattern[i] == 'L' ? 1.0 : -1.0;
      const double slack = sign * ((pattern[i] == 'L' ? p.lo(i) : p.hi(i)) - a) + tol;  // >= sign*z*sigma
      const double coef = sign * sigma;
      if (std::abs(sigma) <= kParallelRelTol * S.col(i).norm()) {
        ok = slack >= 0;
      } else if (coef > 0) {
        hi = std::min(hi, slack / coef);
      } else {
        lo = std::max(lo, slack / coef);
      }
    }
    ok = ok && lo <= hi;
  }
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

AllocationResult solveByEnumeration(const Problem& p, int prior_iterations) {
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

template <int MaxN>
AllocationResult solve(const Problem& p) {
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
  return solveByEnumeration(p, iterations);
}

class ExactAllocator final : public TensionAllocator {
 public:
  using TensionAllocator::allocate;
  explicit ExactAllocator(const TensionLimits& limits) : m_limits(limits) {}

  AllocationResult allocate(const StructureMatrix& S, const Eigen::Vector2d& W) const override {
    const Problem p{S, W, m_limits.min_N, m_limits.max_N, std::isfinite(m_limits.max_N)};
    if (!S.allFinite() || !W.allFinite()) {
      AllocationResult result;
      result.status = AllocationStatus::SolverFailed;
      result.tensions_N = Eigen::VectorXd::Constant(S.cols(), m_limits.min_N);
      result.wrench_residual_N = std::numeric_limits<double>::quiet_NaN();
      return result;
    }
    if (S.cols() <= kMaxFixedCables) return solve<kMaxFixedCables>(p);
    return solve<Eigen::Dynamic>(p);
  }
  AllocationResult allocate(const StructureMatrix& S, const Eigen::Vector2d& W,
                            const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) const override {
    const int n = static_cast<int>(S.cols());
    detail::requireBoundSizes(n, lower, upper);
    if (!boundsUsable(lower, upper) || !S.allFinite() || !W.allFinite()) {
      AllocationResult result;
      result.status = AllocationStatus::SolverFailed;
      result.tensions_N = lower.array().isFinite().select(lower, m_limits.min_N);
      result.wrench_residual_N = std::numeric_limits<double>::quiet_NaN();
      return result;
    }
    Problem p{S, W, m_limits.min_N, m_limits.max_N, std::isfinite(m_limits.max_N)};
    p.lo_ptr = lower.data();
    p.hi_ptr = upper.data();
    if (n <= kMaxFixedCables) return solve<kMaxFixedCables>(p);
    return solve<Eigen::Dynamic>(p);
  }
  const TensionLimits& limits() const override { return m_limits; }
  std::string name() const override { return "exact"; }

 private:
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
