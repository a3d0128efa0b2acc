// A small, dense, strictly convex QP with inequality constraints, solved
// exactly by the primal active-set method (Nocedal & Wright, Numerical
// Optimization, 2nd ed., Algorithm 16.3) from a feasible start:
//
//     minimise   1/2 x^T H x + g^T x      (H symmetric positive definite)
//     subject to A x >= b                 (one row per constraint)
//
// Used by the controller's dynamic allocation (n = number of cables, a few
// variables, a few rows per cable) only when the limits cannot deliver the
// commanded acceleration. Not a public header.
#pragma once

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <vector>

namespace cddr::detail {

struct DenseQpResult {
  Eigen::VectorXd x;
  bool optimal = false;     ///< KKT conditions hold (else x is feasible but not optimal)
  int iterations = 0;
  std::vector<int> active;  ///< the rows of A active at x (the final working set)
};

/// x0 must satisfy A x0 >= b (to round-off). The iterate stays feasible: a
/// step stops at the first constraint it would cross, which then joins the
/// working set; a working constraint whose multiplier is negative leaves it.
/// Rows joining the working set are independent of it by construction
/// (a_i^T p < 0 while A_W p = 0), so the KKT matrix stays nonsingular.
inline DenseQpResult solveDenseQp(const Eigen::MatrixXd& H, const Eigen::VectorXd& g, const Eigen::MatrixXd& A,
                                  const Eigen::VectorXd& b, const Eigen::VectorXd& x0, int max_iterations = 100) {
  const Eigen::Index n = H.rows(), m = A.rows();
  DenseQpResult r;
  r.x = x0;
  std::vector<int>& W = r.active;
  // Scale of the problem for the round-off tests.
  const double scale = std::max({1.0, H.cwiseAbs().maxCoeff(), g.cwiseAbs().maxCoeff()});
  // After a full, unblocked step x minimises the objective on the working
  // set's subspace, so the next step is zero in exact arithmetic; it is
  // taken as zero (Algorithm 16.3 does the same). Testing ||p|| instead
  // stalls when H is ill-conditioned along the subspace: round-off in
  // H x + g then gives ||p|| far above any fixed threshold (seen with the
  // controller's H = S^T S + eps I, eps ~ 1e-9).
  bool onSubspaceMinimum = false;
  for (r.iterations = 0; r.iterations < max_iterations; ++r.iterations) {
    const Eigen::Index k = static_cast<Eigen::Index>(W.size());
    // Equality-constrained step: H p - A_W^T lambda = -(H x + g), A_W p = 0.
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + k, n + k);
    K.topLeftCorner(n, n) = H;
    for (Eigen::Index a = 0; a < k; ++a) {
      K.block(0, n + a, n, 1) = -A.row(W[a]).transpose();
      K.block(n + a, 0, 1, n) = A.row(W[a]);
    }
    Eigen::VectorXd rhs = Eigen::VectorXd::Zero(n + k);
    rhs.head(n) = -(H * r.x + g);
    const Eigen::VectorXd sol = K.fullPivLu().solve(rhs);
    const Eigen::VectorXd p = sol.head(n);
    const Eigen::VectorXd lambda = sol.tail(k);
    if (onSubspaceMinimum || p.norm() <= 1e-12 * (1.0 + r.x.norm())) {
      onSubspaceMinimum = false;
      if (k == 0 || lambda.minCoeff() >= -1e-12 * scale) {
        r.optimal = true;
        return r;
      }
      Eigen::Index drop = 0;
      lambda.minCoeff(&drop);
      W.erase(W.begin() + drop);
      continue;
    }
    double alpha = 1.0;
    int block = -1;
    for (Eigen::Index i = 0; i < m; ++i) {
      if (std::find(W.begin(), W.end(), static_cast<int>(i)) != W.end()) continue;
      const double ap = A.row(i).dot(p);
      if (ap >= -1e-14 * A.row(i).norm() * p.norm()) continue;  // moving away from (or along) row i
      const double step = std::max(0.0, (b[i] - A.row(i).dot(r.x)) / ap);
      if (step < alpha) {
        alpha = step;
        block = static_cast<int>(i);
      }
    }
    r.x += alpha * p;
    if (block >= 0) W.push_back(block);
    else onSubspaceMinimum = true;
  }
  return r;
}

}  // namespace cddr::detail
