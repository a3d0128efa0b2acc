// The exact allocator's enumeration (allocator_exact.cpp, paths 2 and 4):
// the fallback off the fast path, exact and finite. Every candidate active
// set of allocator_exact_arrangement.cpp gives the tensions
// T_B = bounds, T_F = pinv(S_F) (W - S_B T_B), which are checked against the
// optimality conditions (a)-(c) of the lexicographic problem ("Infeasible
// wrenches" in allocator_exact.cpp); the best candidate that passes is the
// answer. pinv(H_F) of H_F = S_F S_F^T is in closed form for 2 rows and from
// Eigen's SelfAdjointEigenSolver for 3, and check (c) is a small
// feasibility problem in the null space of S_F^T (of dimension R - rank H_F:
// a point, an interval or a polygon, boundCablesHaveMultiplier).
//
// This costs O(n^3) for 2 rows and O(n^4) for 3: 60 us for 4 cables and
// 1 ms for 8 cables with upper bounds (BM_ExactPlatformUnreachable in
// tests/benchmarks/bench_allocator.cpp; the fast path takes 0.2-0.3 us), and
// is only used off the fast path. A finite primal active-set method would
// be cheaper on average, but needs anti-cycling and two-level multiplier
// tests (the lexicographic problem) with tolerances on each; the
// enumeration's only decisions are "is this point on that plane", and the
// answer is the lexicographic one by construction.
#include "allocator_exact_enumeration.hpp"

#include "allocator_exact_arrangement.hpp"

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace cddr::detail::exact {
namespace {

struct Candidate {
  Eigen::VectorXd T;   ///< N
  double residual = 0; ///< ||S T - W||, N
  double norm = 0;     ///< ||T||, N
  bool verified = false;
};

/// Check (c) of allocator_exact.cpp: some multiplier nu + z, z in the span of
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

/// T_B = bounds, T_F = pinv(S_F)(W - S_B T_B), and the checks (a)-(c) of
/// allocator_exact.cpp.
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
AllocationResult enumerate(const Problem<R>& p, int prior_iterations) {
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
  const Candidate& best = have_verified ? best_verified : best_any;
  result.tensions_N = best.T;
  result.wrench_residual_N = best.residual;
  if (!have_verified)
    result.status = AllocationStatus::SolverFailed;
  else if (best.residual <= kFeasibleRelTol * p.wrenchScale(best.T))
    result.status = AllocationStatus::Optimal;
  else
    result.status = AllocationStatus::Infeasible;
  return result;
}


}  // namespace

AllocationResult solveByEnumeration(const Problem<2>& p, int prior_iterations) {
  return enumerate(p, prior_iterations);
}
AllocationResult solveByEnumeration(const Problem<3>& p, int prior_iterations) {
  return enumerate(p, prior_iterations);
}

}  // namespace cddr::detail::exact
