// The exact allocator's problem (allocator_exact.cpp): the QP's data, the
// box of each cable and the tolerances its solution paths share. Internal to
// the plugin; included by allocator_exact.cpp and its parts (the Newton path,
// the small solves, the arrangement and the enumeration).
#pragma once

#include "allocator_bounds.hpp"
#include "allocator_rank.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>

namespace cddr::detail::exact {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;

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
/// ||S T - W|| <= kFeasibleRelTol (|W| + sum |s_i| T_i) counts as S T = W.
constexpr double kFeasibleRelTol = 1e-11;
/// Tolerance of the enumeration's optimality checks (a)-(c). It only picks
/// the active set; the tensions are then computed exactly from it. Wrong
/// active sets violate the checks by O(1) relative amounts.
constexpr double kVerifyRelTol = 1e-9;
/// Two columns count as parallel when |s_j x s_k| <= kParallelRelTol |s_j||s_k|
/// (three as coplanar when |s_j . (s_k x s_l)| <= kParallelRelTol |s_j||s_k||s_l|).
constexpr double kParallelRelTol = 1e-12;

/// Work vectors of the Newton path: up to MaxN entries without heap
/// allocation (kMaxFixedCables), or VectorXd for MaxN = Eigen::Dynamic.
template <int MaxN>
using WorkVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, MaxN, 1>;
template <int MaxN>
constexpr int twice() {
  return MaxN == Eigen::Dynamic ? Eigen::Dynamic : 2 * MaxN;
}

/// Where a cable's tension sits in its box.
enum class Side : signed char { Lower, Free, Upper };

/// Problem data shared by every solution path. The box is either one pair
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

}  // namespace cddr::detail::exact
