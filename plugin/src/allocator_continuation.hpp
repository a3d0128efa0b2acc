// Active-set continuation of an allocation (not a public header): the QP of
// allocator.hpp,
//
//     minimise 1/2 ||T||^2   s.t.   S T = W,   T_min <= T_i <= T_max,
//
// solved on the active set of a nearby answer `near` (the start of the
// integrator step that this stage belongs to), and returned only with a
// certificate of optimality. Its KKT conditions (allocator_exact.cpp,
// "Method") say T* = clamp(S^T nu) with S clamp(S^T nu) = W. With near's
// cables at a bound (B: within kNearBoundTol of T_min or T_max) held there
// and the others free (F):
//
//     nu = (S_F S_F^T)^-1 (W - S_B T_B),   T_F = S_F^T nu,   T_B = bounds,
//
// which satisfies S T = W by construction. The QP is strictly convex, so T is
// its unique optimum exactly when T = clamp(S^T nu), i.e. when
//     T_min < s_i.nu < T_max   for every free cable,
//     s_i.nu <= T_min          for every cable at T_min (z_L >= 0),
//     s_i.nu >= T_max          for every cable at T_max (z_U >= 0).
// Any failure (a free tension at or past a bound, a multiplier of the wrong
// sign, S_F S_F^T singular to kRankRelTol, a non-finite number, a residual
// ||S T - W|| above round-off, kResidualRelTol) returns nothing, and the
// caller solves the problem in full. There is no tolerance in the sign
// tests: an accepted T is the optimum up to the round-off of one R x R
// solve of the normal equations, which grows as cond(S_F)^2: ~1e-13 N on
// the paper's geometries (the exact solver's answer to that round-off, and
// Ipopt's to its tolerance), ~1e-8 relative on nearly singular platforms
// (where the exact solver has the same limit).
#pragma once

#include "allocator_rank.hpp"
#include "cddr/allocator.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <cmath>
#include <optional>

namespace cddr::detail {

/// A cable of `near` within this of a bound counts as at it (N, relative to
/// 1 + |bound|). Ipopt's answers sit ~1e-10 N inside their active bounds
/// (its barrier), free cables of the paper's cases >= 1e-3 N away except
/// at the instants they reach a bound; a misclassified cable only fails
/// the certificate (the caller then solves in full), it cannot change an
/// accepted answer.
constexpr double kNearBoundTol = 1e-7;
/// ||S T - W|| of an accepted answer, relative to ||S|| ||T|| + ||W||: ~5000
/// times double precision, the round-off of the normal equations at
/// cond(S_F) ~ 70; worse conditioned answers are left to the full solve.
constexpr double kResidualRelTol = 1e-12;

template <int R>
std::optional<AllocationResult> continueActiveSet(const Eigen::Matrix<double, R, Eigen::Dynamic>& S,
                                                  const Eigen::Matrix<double, R, 1>& W,
                                                  const TensionLimits& limits, const AllocationResult& near) {
  const Eigen::Index n = S.cols();
  if (near.status != AllocationStatus::Optimal || near.tensions_N.size() != n || n < R) return std::nullopt;
  const double lo = limits.min_N, hi = limits.max_N;
  const double tol_lo = kNearBoundTol * (1 + std::abs(lo));
  const double tol_hi = std::isfinite(hi) ? kNearBoundTol * (1 + std::abs(hi)) : 0.0;
  // -1: at T_min, +1: at T_max, 0: free (near's tensions).
  auto side = [&](Eigen::Index i) {
    const double t = near.tensions_N[i];
    if (t <= lo + tol_lo) return -1;
    if (std::isfinite(hi) && t >= hi - tol_hi) return 1;
    return 0;
  };
  using MatR = Eigen::Matrix<double, R, R>;
  using VecR = Eigen::Matrix<double, R, 1>;
  MatR G = MatR::Zero();  // S_F S_F^T
  VecR rhs = W;           // W - S_B T_B
  int free_count = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const int s = side(i);
    if (s == 0) {
      G.noalias() += S.col(i) * S.col(i).transpose();
      ++free_count;
    } else {
      rhs -= S.col(i) * (s < 0 ? lo : hi);
    }
  }
  if (free_count < R) return std::nullopt;
  const Eigen::SelfAdjointEigenSolver<MatR> eig(G, Eigen::EigenvaluesOnly);
  const double l_max = eig.eigenvalues()[R - 1];
  if (!(l_max > 0) || !(eig.eigenvalues()[0] > kRankRelTol * l_max)) return std::nullopt;
  const VecR nu = G.llt().solve(rhs);
  if (!nu.allFinite()) return std::nullopt;

  AllocationResult result;
  result.tensions_N.resize(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double a = S.col(i).dot(nu);  // s_i.nu, N
    switch (side(i)) {
      case 0:
        if (!(a > lo && a < hi)) return std::nullopt;
        result.tensions_N[i] = a;
        break;
      case -1:
        if (!(a <= lo)) return std::nullopt;
        result.tensions_N[i] = lo;
        break;
      default:
        if (!(a >= hi)) return std::nullopt;
        result.tensions_N[i] = hi;
        break;
    }
  }
  result.status = AllocationStatus::Optimal;
  result.wrench_residual_N = (S * result.tensions_N - W).norm();
  if (!(result.wrench_residual_N <= kResidualRelTol * (S.norm() * result.tensions_N.norm() + W.norm())))
    return std::nullopt;
  result.iterations = 0;
  result.continued = true;
  return result;
}

}  // namespace cddr::detail
