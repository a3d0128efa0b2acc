// The rigid platform's allocation (3 rows), shared by test_allocator_platform.cpp:
// its tolerances, random platforms and an independent brute force over
// active sets.
#pragma once

#include "allocator_test_support.hpp"

namespace allocator_test {

using cddr_test::StructureMatrix3;
using Vec3 = Eigen::Vector3d;

// ------------------------------------------------------------- tolerances
/// The brute force's own acceptance of a candidate active set: the free
/// tensions inside the box and the least-squares signs (S^T r)_i, each to
/// this fraction of the wrench scale |W| + sum |s_i| |T_i| (N). Its solves
/// (Eigen's complete orthogonal decomposition of a 3 x |F| matrix) are
/// accurate to ~1e-15 relative times the conditioning of S_F (~1e2-1e3 for
/// these random platforms); a wrong active set violates a condition by an
/// O(1) fraction. 1e-9 sits in between with margins of 1e3 or more.
constexpr double kBruteForceRelTol = 1e-9;
/// The brute force calls W reachable when its least residual is below this
/// fraction of the wrench scale: round-off of the optimal candidate is
/// ~1e-14 relative, the random infeasible wrenches here miss by >= 1e-3.
constexpr double kBruteForceFeasibleRelTol = 1e-10;
/// Exact allocator vs brute force, relative to max(|T|, 1 N): this plus
/// kNormalEquationsFactor eps cond(S_F)^2. Both compute T of the same active
/// set, but the exact solver through the normal equations H_F = S_F S_F^T,
/// whose round-off is ~eps cond(S_F)^2 relative (eps = 2.2e-16), and random
/// platforms have free columns close to dependent (cond(S_F) up to ~1e4,
/// tensions up to 6e4 N; observed errors up to 2e-9 relative there). The
/// fixed part covers well-conditioned cases, where the pick between two
/// active sets that both pass kBruteForceRelTol moves T by about 1e-9.
constexpr double kBruteForceVsExactRelTol = 1e-9;
constexpr double kNormalEquationsFactor = 10;
/// 3-row with a zero moment row vs the 2-row allocator on the force rows:
/// the reduction drops the zero row exactly, so the two are the same
/// computation (bit for bit today); 1e-12 relative is what the brief asks.
constexpr double kRankTwoRelTol = 1e-12;
/// A rank-2 S turned by a random rotation Q (S' = Q S, W' = Q W) has the
/// same optimum; the rotation adds ~1e-16 relative round-off to S and W,
/// which the active-set solve amplifies by cond(S_F) (<= ~1e3 here):
/// 1e-11 relative has a margin of ~1e2.
constexpr double kRotatedRelTol = 1e-11;

// ---------------------------------------------------------------- geometry
// Platform, platformStructure, onRectangle, evenPlatform, platformPath:
// tests/allocator_platforms.hpp.
using cddr_test::Platform;
using cddr_test::platformStructure;

/// n anchors on a 2 m x 1.5 m frame and n attachments on a 0.2 m x 0.1 m
/// platform, each at a random place on its rectangle (cable i from the
/// i-th anchor in order round the frame, attachments in random order, so
/// cables may cross).
inline Platform randomPlatform(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Platform platform;
  for (int i = 0; i < n; ++i) {
    platform.anchors.push_back(cddr_test::onRectangle(2.0, 1.5, (i + unit(rng)) / n));
    platform.attachments.push_back(cddr_test::onRectangle(0.2, 0.1, unit(rng)));
  }
  return platform;
}

inline std::string describe3(const StructureMatrix3& S, const Vec3& W, const Eigen::VectorXd& lo,
                      const Eigen::VectorXd& hi) {
  std::ostringstream os;
  os.precision(17);
  os << "S =\n" << S << "\nW = " << W.transpose() << " (N, N, N m)\nlower = " << lo.transpose()
     << " N\nupper = " << hi.transpose() << " N";
  return os.str();
}

// ------------------------------------------------------------ brute force

struct BruteForce {
  Eigen::VectorXd T;     ///< the lexicographic answer, N
  double residual = 0;   ///< ||S T - W||
  bool reachable = false;
  int accepted = 0;      ///< active sets that passed the checks
  double free_condition = 1;  ///< cond(S_F) of the answer's free cables (1 if none)

  /// Tolerance for the exact allocator's T (kBruteForceVsExactRelTol).
  double exactTolerance_N() const {
    const double eps = std::numeric_limits<double>::epsilon();
    return std::max(1.0, T.cwiseAbs().maxCoeff()) *
           (kBruteForceVsExactRelTol + kNormalEquationsFactor * eps * free_condition * free_condition);
  }
};

/// Independent reference: every active-set pattern (each cable at lower,
/// free or at upper: 3^n, fewer without upper bounds) is solved,
///   T_B = bounds,  T_F = min-norm least-squares solution of S_F T_F = W - S_B T_B
/// (Eigen's complete orthogonal decomposition), and accepted if the free
/// tensions are in the box and (S^T (W - S T))_i is 0 on free cables, <= 0
/// at lower and >= 0 at upper bounds: then T minimises ||S T - W|| over the
/// box (convexity). The lexicographic answer is then the accepted T of least
/// ||S T - W|| (ties to kBruteForceFeasibleRelTol: in exact arithmetic all
/// accepted T share the least residual, but with the acceptance tolerance
/// an ill-conditioned S lets a wrong pattern through with a residual of
/// ~1e-4 N) and, among those, least ||T||: its own pattern is in the list,
/// and its free part is then exactly that min-norm solution. For a
/// reachable W this is the KKT optimum of min ||T||^2 s.t. S T = W.
inline BruteForce bruteForce(const StructureMatrix3& S, const Vec3& W, const Eigen::VectorXd& lo,
                      const Eigen::VectorXd& hi) {
  const int n = static_cast<int>(S.cols());
  BruteForce best;
  double best_norm = kInf;
  best.residual = kInf;
  std::vector<int> digit(n, 0);
  int patterns = 1;
  for (int i = 0; i < n; ++i) patterns *= 3;
  for (int code = 0; code < patterns; ++code) {
    bool skip = false;
    for (int i = 0, c = code; i < n; ++i, c /= 3) {
      digit[i] = c % 3;  // 0 lower, 1 free, 2 upper
      if (digit[i] == 2 && !std::isfinite(hi[i])) skip = true;
      if (digit[i] != 0 && lo[i] == hi[i]) skip = true;  // a fixed cable is at "lower"
    }
    if (skip) continue;
    Eigen::VectorXd T(n);
    std::vector<int> free;
    Vec3 b = W;
    for (int i = 0; i < n; ++i) {
      if (digit[i] == 1) {
        free.push_back(i);
        continue;
      }
      T[i] = digit[i] == 0 ? lo[i] : hi[i];
      b -= T[i] * S.col(i);
    }
    Eigen::MatrixXd S_F(3, static_cast<int>(free.size()));
    if (!free.empty()) {
      for (size_t k = 0; k < free.size(); ++k) S_F.col(static_cast<int>(k)) = S.col(free[k]);
      const Eigen::VectorXd T_F = S_F.completeOrthogonalDecomposition().solve(b);
      for (size_t k = 0; k < free.size(); ++k) T[free[k]] = T_F[static_cast<int>(k)];
    }
    double scale = W.norm();
    for (int i = 0; i < n; ++i) scale += S.col(i).norm() * std::abs(T[i]);
    const double tol = kBruteForceRelTol * scale;
    const Vec3 r = W - S * T;
    bool ok = true;
    for (int i = 0; i < n && ok; ++i) {
      const double g = S.col(i).dot(r);
      if (digit[i] == 1) ok = T[i] >= lo[i] - tol && T[i] <= hi[i] + tol && std::abs(g) <= tol;
      else if (lo[i] == hi[i]) ok = true;  // fixed: no sign condition
      else ok = digit[i] == 0 ? g <= tol : g >= -tol;
    }
    if (!ok) continue;
    ++best.accepted;
    const Eigen::VectorXd clipped = T.cwiseMax(lo).cwiseMin(hi);
    const double residual = (S * clipped - W).norm();
    const double tie = kBruteForceFeasibleRelTol * scale;
    if (residual < best.residual - tie || (residual <= best.residual + tie && clipped.norm() < best_norm)) {
      best_norm = clipped.norm();
      best.T = clipped;
      best.residual = residual;
      best.reachable = residual <= kBruteForceFeasibleRelTol * scale;
      best.free_condition = 1;
      if (!free.empty()) {
        const Eigen::VectorXd sv = S_F.jacobiSvd().singularValues();
        const double smallest = sv[sv.size() - 1];
        best.free_condition = smallest > 0 ? sv[0] / smallest : kInf;
      }
    }
  }
  return best;
}

/// Result of one allocator held to the brute force: status (Optimal iff
/// reachable; Infeasible or, for Ipopt, not Optimal otherwise), tensions in
/// the box, reported residual, and T itself to `tol_N` (for Ipopt on an
/// unreachable W only when it says Infeasible: its T then comes from the
/// exact solver; SolverFailed carries no claim).
inline ::testing::AssertionResult matchesBruteForce(const BruteForce& ref, const AllocationResult& res,
                                             const StructureMatrix3& S, const Vec3& W,
                                             const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                                             bool is_ipopt, double tol_N, double& worst_N) {
  const int n = static_cast<int>(S.cols());
  if (res.tensions_N.size() != n) return ::testing::AssertionFailure() << "T has size " << res.tensions_N.size();
  for (int i = 0; i < n; ++i)
    if (!(res.tensions_N[i] >= lo[i] && res.tensions_N[i] <= hi[i]))
      return ::testing::AssertionFailure() << "T_" << i << " = " << res.tensions_N[i] << " N outside ["
                                           << lo[i] << ", " << hi[i] << "]";
  const double residual = (S * res.tensions_N - W).norm();
  if (!(std::abs(res.wrench_residual_N - residual) <= kExactResidualTol_N))
    return ::testing::AssertionFailure() << "reported residual " << res.wrench_residual_N << ", found "
                                         << residual << ", tolerance " << kExactResidualTol_N;
  const AllocationStatus expected = ref.reachable ? AllocationStatus::Optimal : AllocationStatus::Infeasible;
  if (res.status != expected && !(is_ipopt && !ref.reachable && res.status == AllocationStatus::SolverFailed))
    return ::testing::AssertionFailure() << "status " << cddr::toString(res.status) << ", expected "
                                         << cddr::toString(expected) << " (brute-force residual "
                                         << ref.residual << ")";
  if (res.status == AllocationStatus::SolverFailed) return ::testing::AssertionSuccess();
  const double diff = (res.tensions_N - ref.T).cwiseAbs().maxCoeff();
  worst_N = std::max(worst_N, diff);
  if (!(diff <= tol_N))
    return ::testing::AssertionFailure() << "max |T - T_brute| = " << diff << " N, tolerance " << tol_N
                                         << " N\n  expected " << vec(ref.T) << "\n  found    "
                                         << vec(res.tensions_N) << " (" << cddr::toString(res.status) << ")";
  return ::testing::AssertionSuccess();
}


}  // namespace allocator_test
