// Shared by the test_allocator sources: tolerances, the geometry of
// regular polygons, and the checks of an allocation against the KKT
// conditions of eq. (5) and the closest-feasible problem.
//
//
// The exact solver is held to the KKT conditions of
//     min ||T||^2  s.t.  S T = W (eq. 5),  T_min <= T_i <= T_max,
// checked here independently of its implementation; Ipopt is held to the
// exact solver; infeasible wrenches are held to the optimality conditions of
// the lexicographic "closest feasible" problem and to an independent
// projected-gradient reference.
//
// Units: tensions and wrenches in N, lengths in m; S (eq. 6) is
// dimensionless (unit column vectors), so multipliers nu are in N.
#pragma once

#include "cddr/allocator.hpp"

#include "allocator_platforms.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace allocator_test {

using cddr::AllocationResult;
using cddr::AllocationStatus;
using cddr::IpoptSettings;
using cddr::TensionAllocator;
using cddr::TensionLimits;
using StructureMatrix = Eigen::Matrix<double, 2, Eigen::Dynamic>;
using Vec2 = Eigen::Vector2d;

constexpr double kInf = std::numeric_limits<double>::infinity();
inline const double kPi = std::acos(-1.0);

// ------------------------------------------------------------- tolerances
// Tensions in these tests are at most a few hundred N. Double precision
// round-off in the exact solver's 2x2 solves is ~1e-16 relative, i.e. ~1e-13 N.

/// ||S T - W|| for an Optimal exact result: 1e3 x round-off at 100 N.
constexpr double kExactResidualTol_N = 1e-10;
/// Stationarity T_F = S_F^T nu and the sign of the bound multipliers
/// mu = T - S^T nu (>= 0 at T_min, <= 0 at T_max): nu is recovered in the
/// test by least squares from the free cables, which adds the conditioning
/// of S_F (random geometries reach cond ~1e2) to round-off: 1e-9 N.
constexpr double kKktTol_N = 1e-9;
/// A tension within this distance of a bound counts as "at the bound" when
/// the test sorts cables into free and bound. The solver puts bound cables
/// exactly on the bound; a free cable this close has |mu| ~ 1e-9 N, which
/// the sign check above tolerates.
constexpr double kActiveTol_N = 1e-9;
/// Ipopt vs exact. Ipopt stops when its scaled KKT error is below
/// IpoptSettings::tolerance = 1e-10; for this QP (Hessian = identity,
/// well-conditioned S) the distance to the optimum is of the order of that
/// error times the tension scale (~10 N) and the barrier parameter, whose
/// final value is ~tol/10. The worst case observed over the seeded cases is
/// ~1e-8 N; 1e-6 N leaves two orders of margin and is still far below any
/// physically meaningful tension difference.
constexpr double kIpoptVsExactTol_N = 1e-6;
/// Ipopt's constraint violation at an Optimal return: constr_viol_tol is
/// 1e-4 by default but tol = 1e-10 governs the scaled problem; observed
/// ~1e-12 N. 1e-7 N keeps the same two-orders margin as above.
constexpr double kIpoptResidualTol_N = 1e-7;
/// Least-squares optimality conditions of an Infeasible result,
/// (S^T r)_i = 0 / <= 0 / >= 0 with r = W - S T: round-off on r (~1e-13 N)
/// times |s_i| = 1, with three orders of margin.
constexpr double kLeastSquaresTol_N = 1e-10;
/// Weight of ||T||^2 in the projected-gradient reference
/// 1/2 ||S T - W||^2 + eps/2 ||T||^2 for the closest feasible tensions. The
/// penalty moves the reference off the lexicographic optimum by
/// O(eps |T| / lambda), lambda the curvature of ||S T - W||^2 across the
/// optimal face (>= ~1e-2 for these geometries): < 1e-6 N for |T| < 1e3 N.
constexpr double kReferenceWeight = 1e-9;
/// Exact vs that reference: the O(1e-6 N) bias above plus the reference's
/// own stopping error (1e-12 N), with a factor 10 of margin.
constexpr double kReferenceTol_N = 1e-5;
/// The exact solver's ||S T - W|| may not exceed the reference's by more
/// than round-off (the reference minimises it only approximately, so it can
/// only be worse, up to round-off in the exact answer).
constexpr double kResidualOrderTol_N = 1e-10;

// ---------------------------------------------------------------- geometry

/// Anchors of a regular n-gon centred at the origin, circumradius R (m).
inline std::vector<Vec2> regularPolygon(int n, double circumradius_m) {
  std::vector<Vec2> anchors;
  for (int k = 0; k < n; ++k) {
    const double angle = kPi / 2 + 2 * kPi * k / n;
    anchors.emplace_back(circumradius_m * std::cos(angle), circumradius_m * std::sin(angle));
  }
  return anchors;
}

/// Eq. (6): column i is the unit vector from the end effector X to anchor A_i,
/// -(X - A_i)/|X - A_i|.
inline StructureMatrix structureMatrix(const std::vector<Vec2>& anchors, const Vec2& X_m) {
  StructureMatrix S(2, static_cast<int>(anchors.size()));
  for (size_t i = 0; i < anchors.size(); ++i) S.col(i) = -(X_m - anchors[i]).normalized();
  return S;
}

/// The paper's triangle: side 1 m, centroid at the origin.
inline std::vector<Vec2> paperTriangle() {
  const double r3 = std::sqrt(3.0);
  return {Vec2(-0.5, -0.5 / r3), Vec2(0.5, -0.5 / r3), Vec2(0.0, 1.0 / r3)};
}

/// Uniform random point in a disc strictly inside the polygon (radius 0.9 x
/// the inradius R cos(pi/n)).
inline Vec2 randomPointInside(int n, double circumradius_m, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double radius = 0.9 * circumradius_m * std::cos(kPi / n) * std::sqrt(unit(rng));
  const double angle = 2 * kPi * unit(rng);
  return Vec2(radius * std::cos(angle), radius * std::sin(angle));
}

inline std::string describe(const StructureMatrix& S, const Vec2& W, const TensionLimits& limits) {
  std::ostringstream os;
  os.precision(17);
  os << "S =\n" << S << "\nW = " << W.transpose() << " N, T in [" << limits.min_N << ", "
     << limits.max_N << "] N";
  return os.str();
}

inline std::string vec(const Eigen::VectorXd& v) {
  std::ostringstream os;
  os.precision(12);
  os << "(" << v.transpose() << ")";
  return os.str();
}

// ------------------------------------------------------------------ checks

/// Independent KKT check of an Optimal result: primal feasibility, and a
/// multiplier nu with T = S^T nu + mu, mu_i >= 0 where T_i = T_min,
/// mu_i <= 0 where T_i = T_max, mu_i = 0 where T_i is free. Because the QP
/// is convex these conditions prove optimality.
inline ::testing::AssertionResult satisfiesKkt(const StructureMatrix& S, const Vec2& W,
                                        const TensionLimits& limits, const AllocationResult& res) {
  const int n = static_cast<int>(S.cols());
  const Eigen::VectorXd& T = res.tensions_N;
  if (res.status != AllocationStatus::Optimal)
    return ::testing::AssertionFailure() << "status " << cddr::toString(res.status)
                                         << ", expected optimal";
  if (T.size() != n) return ::testing::AssertionFailure() << "T has size " << T.size();
  for (int i = 0; i < n; ++i)
    if (!(T[i] >= limits.min_N && T[i] <= limits.max_N))
      return ::testing::AssertionFailure() << "T_" << i << " = " << T[i] << " N outside ["
                                           << limits.min_N << ", " << limits.max_N << "]";
  const double residual = (S * T - W).norm();
  if (!(residual <= kExactResidualTol_N))
    return ::testing::AssertionFailure() << "||S T - W|| = " << residual
                                         << " N, tolerance " << kExactResidualTol_N;
  if (std::abs(res.wrench_residual_N - residual) > kExactResidualTol_N)
    return ::testing::AssertionFailure() << "reported residual " << res.wrench_residual_N
                                         << " N, found " << residual << " N";

  // Multiplier from the free cables (least squares on T_F = S_F^T nu).
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  Vec2 rhs = Vec2::Zero();
  int free_count = 0;
  for (int i = 0; i < n; ++i) {
    if (T[i] > limits.min_N + kActiveTol_N && T[i] < limits.max_N - kActiveTol_N) {
      H += S.col(i) * S.col(i).transpose();
      rhs += T[i] * S.col(i);
      ++free_count;
    }
  }
  if (free_count < 2 || std::abs(H.determinant()) < 1e-12) {
    // Fewer than two free cables (e.g. all three at T_min at the centre):
    // nu is not fixed by the free set, and the KKT conditions ask whether
    // some nu satisfies the linear conditions
    //   s_f . nu = T_f (free), s_i . nu <= T_i (at T_min), s_i . nu >= T_i (at T_max).
    // That set is a polygon, a segment or a line in the plane; if it is not
    // empty, one of its vertices (an intersection of two boundary lines) or,
    // for a whole line, the foot point T_f s_f is in it. Try them all.
    std::vector<Vec2> candidates{Vec2::Zero()};
    for (int i = 0; i < n; ++i) {
      candidates.push_back(T[i] * S.col(i));
      for (int j = i + 1; j < n; ++j) {
        Eigen::Matrix2d A;
        A << S.col(i).transpose(), S.col(j).transpose();
        if (std::abs(A.determinant()) > 1e-12) candidates.push_back(A.inverse() * Vec2(T[i], T[j]));
      }
    }
    for (const Vec2& nu : candidates) {
      bool ok = true;
      for (int i = 0; i < n && ok; ++i) {
        const double mu = T[i] - S.col(i).dot(nu);
        const bool at_min = T[i] <= limits.min_N + kActiveTol_N;
        const bool at_max = T[i] >= limits.max_N - kActiveTol_N;
        if (at_min && at_max) continue;  // T_min == T_max: any mu
        if (at_min) ok = mu >= -kKktTol_N;
        else if (at_max) ok = mu <= kKktTol_N;
        else ok = std::abs(mu) <= kKktTol_N;
      }
      if (ok) return ::testing::AssertionSuccess();
    }
    return ::testing::AssertionFailure()
           << free_count << " free cable(s): no multiplier nu satisfies the KKT sign conditions"
           << " (tried " << candidates.size() << " vertices)";
  }
  const Vec2 nu = H.ldlt().solve(rhs);
  for (int i = 0; i < n; ++i) {
    const double mu = T[i] - S.col(i).dot(nu);  // bound multiplier, N
    const bool at_min = T[i] <= limits.min_N + kActiveTol_N;
    const bool at_max = T[i] >= limits.max_N - kActiveTol_N;
    const char* what = nullptr;
    if (at_min && mu < -kKktTol_N) what = "mu >= 0 at T_min";
    if (at_max && mu > kKktTol_N) what = "mu <= 0 at T_max";
    if (!at_min && !at_max && std::abs(mu) > kKktTol_N) what = "T_i = (S^T nu)_i for free cables";
    if (what)
      return ::testing::AssertionFailure()
             << "KKT violated (" << what << ") for cable " << i << ": T_i = " << T[i]
             << " N, (S^T nu)_i = " << S.col(i).dot(nu) << " N, mu_i = " << mu
             << " N, tolerance " << kKktTol_N << " N";
  }
  return ::testing::AssertionSuccess();
}

/// Optimality conditions of min ||S T - W|| over the box: with r = W - S T,
/// (S^T r)_i = 0 for free cables, <= 0 at T_min, >= 0 at T_max.
inline ::testing::AssertionResult isLeastSquaresOptimal(const StructureMatrix& S, const Vec2& W,
                                                 const TensionLimits& limits,
                                                 const Eigen::VectorXd& T) {
  const Vec2 r = W - S * T;
  for (int i = 0; i < S.cols(); ++i) {
    if (!(T[i] >= limits.min_N && T[i] <= limits.max_N))
      return ::testing::AssertionFailure() << "T_" << i << " = " << T[i] << " N out of bounds";
    const double g = S.col(i).dot(r);
    const bool at_min = T[i] <= limits.min_N + kActiveTol_N;
    const bool at_max = T[i] >= limits.max_N - kActiveTol_N;
    const bool ok = at_min ? g <= kLeastSquaresTol_N
                           : (at_max ? g >= -kLeastSquaresTol_N : std::abs(g) <= kLeastSquaresTol_N);
    if (!ok)
      return ::testing::AssertionFailure()
             << "cable " << i << " (T = " << T[i] << " N): s_i.(W - S T) = " << g
             << " N has the wrong sign or is not 0, tolerance " << kLeastSquaresTol_N << " N";
  }
  return ::testing::AssertionSuccess();
}

/// Reference for the closest feasible tensions: projected accelerated
/// gradient (FISTA, constant momentum for strongly convex problems) on
/// 1/2 ||S T - W||^2 + eps/2 ||T||^2 over the box. Independent of the
/// solvers under test.
inline Eigen::VectorXd closestFeasibleReference(const StructureMatrix& S, const Vec2& W,
                                         const TensionLimits& limits, double eps) {
  const int n = static_cast<int>(S.cols());
  const double L = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(S * S.transpose())
                       .eigenvalues()
                       .maxCoeff() + eps;
  const double q = std::sqrt(eps / L);
  const double beta = (1 - q) / (1 + q);
  auto project = [&](const Eigen::VectorXd& v) {
    return v.cwiseMax(limits.min_N).cwiseMin(limits.max_N).eval();
  };
  Eigen::VectorXd T = project(Eigen::VectorXd::Zero(n)), Y = T;
  for (int k = 0; k < 20'000'000; ++k) {
    const Eigen::VectorXd grad = S.transpose() * (S * Y - W) + eps * Y;
    const Eigen::VectorXd T_next = project(Y - grad / L);
    const double step = (T_next - T).cwiseAbs().maxCoeff();
    Y = T_next + beta * (T_next - T);
    T = T_next;
    if (k > 100 && step < 1e-15 * (1 + T.cwiseAbs().maxCoeff())) break;
  }
  return T;
}

inline std::unique_ptr<TensionAllocator> exact(const TensionLimits& limits) {
  return cddr::makeExactAllocator(limits);
}
/// Ipopt from its own cold start, independent of the exact solver.
inline std::unique_ptr<TensionAllocator> ipopt(const TensionLimits& limits) {
  cddr::IpoptSettings cold;
  cold.seed_from_exact = false;
  return cddr::makeIpoptAllocator(limits, cold);
}

/// Number of random cases to draw: `full`, scaled by CDDR_TEST_CASES_SCALE in
/// (0, 1] when it is set. tools/sanitize.sh sets it (the projected-gradient
/// reference is ~50x slower under ASan); the seeds are the same, so a scaled
/// run checks the first cases of the full run.
inline int scaledCases(int full) {
  const char* env = std::getenv("CDDR_TEST_CASES_SCALE");
  const double scale = env ? std::atof(env) : 1.0;
  if (!(scale > 0 && scale <= 1)) return full;
  return std::max(1, static_cast<int>(full * scale));
}

/// A continued answer solves one R x R system (R = 2, 3) of well-conditioned
/// geometry: round-off ~1e-14 N at 40 N, times the conditioning of S_F
/// (~1e2 on these poses), with two orders of margin.
inline constexpr double kContinuedVsExactTol_N = 1e-10;

/// What checkNearAnswers counted.
struct NearCounts {
  int continued = 0, solved = 0;
  int not_optimal = 0;  ///< problems whose exact answer is not Optimal
  int at_max = 0;       ///< continued answers with a cable at T_max
  double worst_continued_N = 0, worst_solved_N = 0;  ///< largest |T - T_exact|
};

/// allocate(S, W, near) on each problem k with near = answers[k - offset]
/// (cyclically; Ipopt's own answers to the problems). Each answer must be the exact optimum:
/// a continued one to kContinuedVsExactTol_N with a round-off residual, a
/// solved one to Ipopt's kIpoptVsExactTol_N / kIpoptResidualTol_N; where the
/// exact answer is not Optimal, Ipopt's status and no continuation. The
/// exact allocator must ignore near: bit for bit its two-argument answer.
template <class Problem>
NearCounts checkNearAnswers(const TensionAllocator& ex, const TensionAllocator& ip,
                            const std::vector<Problem>& problems, const std::vector<AllocationResult>& answers,
                            const TensionLimits& limits, size_t offset) {
  NearCounts c;
  for (size_t k = 0; k < problems.size(); ++k) {
    const Problem& p = problems[k];
    const AllocationResult& near = answers[(k + problems.size() - offset) % problems.size()];
    const auto a = ex.allocate(p.S, p.W);
    const auto b = ip.allocate(p.S, p.W, near);
    std::ostringstream context;
    context.precision(17);
    context << "problem " << k << ", near = problem k - " << offset << "\nS =\n"
            << p.S << "\nW = " << p.W.transpose() << ", T in [" << limits.min_N << ", " << limits.max_N
            << "] N\nnear " << vec(near.tensions_N) << ", exact " << vec(a.tensions_N) << ", found "
            << vec(b.tensions_N);
    const auto e = ex.allocate(p.S, p.W, near);
    EXPECT_FALSE(e.continued) << context.str();
    EXPECT_TRUE((e.tensions_N.array() == a.tensions_N.array()).all()) << context.str();
    if (a.status != AllocationStatus::Optimal) {
      ++c.not_optimal;
      EXPECT_FALSE(b.continued) << context.str();
      EXPECT_EQ(b.status, a.status) << context.str();
      continue;
    }
    EXPECT_EQ(b.status, AllocationStatus::Optimal) << context.str();
    const double diff = (a.tensions_N - b.tensions_N).cwiseAbs().maxCoeff();
    const double tol = b.continued ? kContinuedVsExactTol_N : kIpoptVsExactTol_N;
    EXPECT_LE(diff, tol) << (b.continued ? "continued" : "solved") << ": expected the exact optimum within " << tol
                         << " N, found " << diff << " N off\n" << context.str();
    EXPECT_LE(b.wrench_residual_N, b.continued ? kExactResidualTol_N : kIpoptResidualTol_N) << context.str();
    double& worst = b.continued ? c.worst_continued_N : c.worst_solved_N;
    worst = std::max(worst, diff);
    ++(b.continued ? c.continued : c.solved);
    if (b.continued && (b.tensions_N.array() == limits.max_N).any()) ++c.at_max;
  }
  return c;
}

}  // namespace allocator_test
