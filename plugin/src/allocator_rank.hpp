// Rank deficiency of a 3-row structure matrix, shared by the allocators (not
// a public header). Both allocators hand a rank-deficient 3 x n S over as the
// 2-row problem (Q^T S, Q^T W) for an orthonormal basis Q of a plane that
// holds the range of S, so they must agree on when S counts as rank-deficient
// and on Q (see "3. Fallback" in allocator_exact.cpp).
#pragma once

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace cddr::detail {

/// A symmetric PSD matrix counts as singular when
/// lambda_min <= kRankRelTol * lambda_max.
constexpr double kRankRelTol = 1e-12;

/// An orthonormal basis Q (3 x 2) of a plane containing the range of S when
/// rank S < 3, i.e. the smallest eigenvalue of S S^T is <= kRankRelTol times
/// the largest; false when S has full rank 3. A row of S that is exactly
/// zero (a platform whose attachments all sit at its reference point: no
/// moment arm) gives Q = the other two axes, so Q^T S is S without that row,
/// bit for bit; otherwise Q holds the eigenvectors of the two largest
/// eigenvalues.
inline bool rankDeficientBasis(const Eigen::Matrix<double, 3, Eigen::Dynamic>& S,
                               Eigen::Matrix<double, 3, 2>& Q) {
  for (int k = 0; k < 3; ++k) {
    if (!(S.row(k).array() == 0).all()) continue;
    Q.setZero();
    for (int row = 0, col = 0; row < 3; ++row)
      if (row != k) Q(row, col++) = 1;
    return true;
  }
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();  // S S^T
  for (Eigen::Index i = 0; i < S.cols(); ++i) G.noalias() += S.col(i) * S.col(i).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(G);  // ascending
  const double l_max = eig.eigenvalues()[2];
  if (l_max > 0 && eig.eigenvalues()[0] > kRankRelTol * l_max) return false;
  Q.col(0) = eig.eigenvectors().col(2);
  Q.col(1) = eig.eigenvectors().col(1);
  return true;
}

/// The 2-row problem that stands for a rank-deficient 3-row one, for the
/// basis Q of rankDeficientBasis: S2 = Q^T S, W2 = Q^T W, and the part of W
/// outside the plane of Q, which S T - W keeps whatever T is, N.
struct TwoRowProblem {
  Eigen::Matrix<double, 2, Eigen::Dynamic> S;
  Eigen::Vector2d W;
  double unreachable_N;
};
inline TwoRowProblem twoRowProblem(const Eigen::Matrix<double, 3, Eigen::Dynamic>& S, const Eigen::Vector3d& W,
                                   const Eigen::Matrix<double, 3, 2>& Q) {
  TwoRowProblem p{Q.transpose() * S, Q.transpose() * W, 0.0};
  p.unreachable_N = (W - Q * p.W).norm();
  return p;
}

}  // namespace cddr::detail
