// Which cables in contact are taut, and with what tension: the linear
// complementarity problem of rigid unilateral cables (the Simbody plant's
// CableResolver). Not a public header.
//
// For the k cables in contact (taut, or slack with no gap), with a0 the path
// accelerations d_i'' they would have with no tension, m/s^2, and
// A = G M^-1 G^T (k x k, symmetric positive definite: how a unit tension in
// cable j changes d_i'', m/s^2 per N), the tensions T (N) must satisfy
//     T >= 0,   w = A T - a0 >= 0,   T_i w_i = 0,
// w_i = -d_i'' being the rate at which cable i's gap opens: a taut cable
// (T_i >= 0) keeps d_i'' = 0, a slack one (T_i = 0) opens, d_i'' <= 0. For a
// positive definite A the solution exists and is unique; it is the minimiser
// of 1/2 T^T A T - a0^T T over T >= 0.
//
// Solved by block principal pivoting (Judice and Pires, Comput. Oper. Res.
// 21(5), 1994): guess the taut set F, solve A_FF T_F = a0_F, flip every
// index that violates a sign condition; after three flips that do not reduce
// the number of violations, flip only the largest violating index (Murty's
// rule), which terminates for any P-matrix. Each iteration is one k x k
// solve; a good first guess (the cables taut before the event) needs one or
// two. Cost polynomial in k per iteration, instead of the 2^k splits of a
// search.
#pragma once

#include <Eigen/Dense>

#include <vector>

namespace cddr::detail {

struct CableLcpResult {
  Eigen::VectorXd T;         ///< tensions, N (zero where slack)
  Eigen::VectorXd w;         ///< gap-opening accelerations -d'', m/s^2 (zero where taut)
  std::vector<bool> taut;    ///< the taut set
  int iterations = 0;
  bool solved = false;       ///< every condition holds within the tolerances
};

/// `tension_tol_N`, `opening_tol_mps2`: round-off within which T_i >= 0 and
/// w_i >= 0 count as met. `forced_slack[i]`: cable i is slack whatever its
/// w_i (empty: none). `guess`: the first taut set (empty: every cable).
/// `bilateral[i]`: cable i is taut whatever the sign of T_i, w_i = 0 (empty:
/// none); the rest is still a P-matrix LCP (its Schur complement), so the
/// solution stays unique.
inline CableLcpResult solveCableLcp(const Eigen::MatrixXd& A, const Eigen::VectorXd& a0, double tension_tol_N,
                                    double opening_tol_mps2, const std::vector<bool>& forced_slack = {},
                                    std::vector<bool> guess = {}, const std::vector<bool>& bilateral = {}) {
  const Eigen::Index k = a0.size();
  auto fixed = [&](Eigen::Index i) {  // its side is not the LCP's to choose
    return (!forced_slack.empty() && forced_slack[i]) || (!bilateral.empty() && bilateral[i]);
  };
  CableLcpResult r;
  r.taut = guess.empty() ? std::vector<bool>(k, true) : std::move(guess);
  for (Eigen::Index i = 0; i < k; ++i)
    if (fixed(i)) r.taut[i] = !bilateral.empty() && bilateral[i];
  Eigen::Index bestViolations = k + 1;
  int backups = 3;
  const int maxIterations = 10 + 4 * static_cast<int>(k);  // far above what is seen (1-3)
  for (r.iterations = 1; r.iterations <= maxIterations; ++r.iterations) {
    std::vector<Eigen::Index> F;
    for (Eigen::Index i = 0; i < k; ++i)
      if (r.taut[i]) F.push_back(i);
    r.T = Eigen::VectorXd::Zero(k);
    if (!F.empty()) {
      const Eigen::Index f = static_cast<Eigen::Index>(F.size());
      Eigen::MatrixXd AFF(f, f);
      Eigen::VectorXd aF(f);
      for (Eigen::Index a = 0; a < f; ++a) {
        aF[a] = a0[F[a]];
        for (Eigen::Index b = 0; b < f; ++b) AFF(a, b) = A(F[a], F[b]);
      }
      const Eigen::VectorXd TF = AFF.ldlt().solve(aF);
      for (Eigen::Index a = 0; a < f; ++a) r.T[F[a]] = TF[a];
    }
    r.w = A * r.T - a0;
    std::vector<Eigen::Index> violating;
    for (Eigen::Index i = 0; i < k; ++i) {
      if (fixed(i)) continue;
      if (r.taut[i] ? r.T[i] < -tension_tol_N : r.w[i] < -opening_tol_mps2) violating.push_back(i);
    }
    if (violating.empty()) {
      for (Eigen::Index i = 0; i < k; ++i)
        if (r.taut[i]) r.w[i] = 0;  // zero by construction; drop the round-off
      r.solved = true;
      return r;
    }
    const Eigen::Index count = static_cast<Eigen::Index>(violating.size());
    if (count < bestViolations) {
      bestViolations = count;
      backups = 3;
      for (Eigen::Index i : violating) r.taut[i] = !r.taut[i];
    } else if (backups > 0) {
      --backups;
      for (Eigen::Index i : violating) r.taut[i] = !r.taut[i];
    } else {
      r.taut[violating.back()] = !r.taut[violating.back()];
    }
  }
  r.iterations = maxIterations;
  return r;
}

}  // namespace cddr::detail
