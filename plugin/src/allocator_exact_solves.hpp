// The exact allocator's small solves: H x = b for the symmetric PSD R x R
// piece Hessians H_F = S_F S_F^T (R = 2 or 3 rows), with the relative rank
// test both solution paths apply (allocator_exact.cpp). No heap allocation.
// Internal to the plugin.
#pragma once

#include "allocator_exact_problem.hpp"

#include <Eigen/Core>

#include <array>
#include <utility>

namespace cddr::detail::exact {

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

}  // namespace cddr::detail::exact
