// Tests of the tension allocators (plugin/include/cddr/allocator.hpp).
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

namespace {

using cddr::AllocationResult;
using cddr::AllocationStatus;
using cddr::IpoptSettings;
using cddr::TensionAllocator;
using cddr::TensionLimits;
using StructureMatrix = Eigen::Matrix<double, 2, Eigen::Dynamic>;
using Vec2 = Eigen::Vector2d;

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kPi = std::acos(-1.0);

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
std::vector<Vec2> regularPolygon(int n, double circumradius_m) {
  std::vector<Vec2> anchors;
  for (int k = 0; k < n; ++k) {
    const double angle = kPi / 2 + 2 * kPi * k / n;
    anchors.emplace_back(circumradius_m * std::cos(angle), circumradius_m * std::sin(angle));
  }
  return anchors;
}

/// Eq. (6): column i is the unit vector from the end effector X to anchor A_i,
/// -(X - A_i)/|X - A_i|.
StructureMatrix structureMatrix(const std::vector<Vec2>& anchors, const Vec2& X_m) {
  StructureMatrix S(2, static_cast<int>(anchors.size()));
  for (size_t i = 0; i < anchors.size(); ++i) S.col(i) = -(X_m - anchors[i]).normalized();
  return S;
}

/// The paper's triangle: side 1 m, centroid at the origin.
std::vector<Vec2> paperTriangle() {
  const double r3 = std::sqrt(3.0);
  return {Vec2(-0.5, -0.5 / r3), Vec2(0.5, -0.5 / r3), Vec2(0.0, 1.0 / r3)};
}

/// Uniform random point in a disc strictly inside the polygon (radius 0.9 x
/// the inradius R cos(pi/n)).
Vec2 randomPointInside(int n, double circumradius_m, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double radius = 0.9 * circumradius_m * std::cos(kPi / n) * std::sqrt(unit(rng));
  const double angle = 2 * kPi * unit(rng);
  return Vec2(radius * std::cos(angle), radius * std::sin(angle));
}

std::string describe(const StructureMatrix& S, const Vec2& W, const TensionLimits& limits) {
  std::ostringstream os;
  os.precision(17);
  os << "S =\n" << S << "\nW = " << W.transpose() << " N, T in [" << limits.min_N << ", "
     << limits.max_N << "] N";
  return os.str();
}

std::string vec(const Eigen::VectorXd& v) {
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
::testing::AssertionResult satisfiesKkt(const StructureMatrix& S, const Vec2& W,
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
::testing::AssertionResult isLeastSquaresOptimal(const StructureMatrix& S, const Vec2& W,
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
Eigen::VectorXd closestFeasibleReference(const StructureMatrix& S, const Vec2& W,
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

std::unique_ptr<TensionAllocator> exact(const TensionLimits& limits) {
  return cddr::makeExactAllocator(limits);
}
/// Ipopt from its own cold start, independent of the exact solver.
std::unique_ptr<TensionAllocator> ipopt(const TensionLimits& limits) {
  cddr::IpoptSettings cold;
  cold.seed_from_exact = false;
  return cddr::makeIpoptAllocator(limits, cold);
}

// ------------------------------------------------------------------- tests

TEST(AllocationStatus, ToString) {
  EXPECT_EQ(cddr::toString(AllocationStatus::Optimal), "optimal");
  EXPECT_EQ(cddr::toString(AllocationStatus::Infeasible), "infeasible");
  EXPECT_EQ(cddr::toString(AllocationStatus::SolverFailed), "solver failed");
}

TEST(ExactAllocator, NameAndLimits) {
  const TensionLimits limits{2.0, 50.0};
  const auto alloc = exact(limits);
  EXPECT_EQ(alloc->name(), "exact");
  EXPECT_EQ(alloc->limits().min_N, 2.0);
  EXPECT_EQ(alloc->limits().max_N, 50.0);
  EXPECT_EQ(ipopt(limits)->name(), "ipopt");
}

/// Random feasible wrenches on regular n-gons: the exact result satisfies
/// the KKT conditions. W is either random in a disc (always reachable from a
/// point inside the polygon when T_max = inf) or S T0 for random T0 in the
/// box (reachable by construction when T_max is finite).
/// Number of random cases to draw: `full`, scaled by CDDR_TEST_CASES_SCALE in
/// (0, 1] when it is set. tools/sanitize.sh sets it (the projected-gradient
/// reference is ~50x slower under ASan); the seeds are the same, so a scaled
/// run checks the first cases of the full run.
int scaledCases(int full) {
  const char* env = std::getenv("CDDR_TEST_CASES_SCALE");
  const double scale = env ? std::atof(env) : 1.0;
  if (!(scale > 0 && scale <= 1)) return full;
  return std::max(1, static_cast<int>(full * scale));
}

void runKktCases(int n, bool finite_max, int cases, unsigned seed) {
  cases = scaledCases(cases);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto anchors = regularPolygon(n, 1.0);
  int failures = 0;
  for (int c = 0; c < cases && failures < 5; ++c) {
    TensionLimits limits;
    limits.min_N = c % 5 == 0 ? 0.0 : 1.0 + 4 * unit(rng);
    limits.max_N = finite_max ? limits.min_N + 5 + 60 * unit(rng) : kInf;
    const Vec2 X = randomPointInside(n, 1.0, rng);
    const StructureMatrix S = structureMatrix(anchors, X);
    Vec2 W;
    if (finite_max || c % 2 == 0) {
      const double top = finite_max ? limits.max_N : limits.min_N + 60;
      Eigen::VectorXd T0(n);
      for (int i = 0; i < n; ++i) T0[i] = limits.min_N + (top - limits.min_N) * unit(rng);
      W = S * T0;
    } else {
      const double magnitude = 80 * unit(rng), angle = 2 * kPi * unit(rng);
      W = Vec2(magnitude * std::cos(angle), magnitude * std::sin(angle));
    }
    const auto res = exact(limits)->allocate(S, W);
    const auto ok = satisfiesKkt(S, W, limits, res);
    EXPECT_TRUE(ok) << "case " << c << ", n = " << n << "\n" << describe(S, W, limits)
                    << "\nT = " << vec(res.tensions_N);
    if (!ok) ++failures;
  }
}

TEST(ExactAllocator, KktOnRandomFeasibleWrenchesTriangle) {
  runKktCases(3, false, 2000, 11);
  runKktCases(3, true, 2000, 12);
}
TEST(ExactAllocator, KktOnRandomFeasibleWrenchesSquare) {
  runKktCases(4, false, 2000, 21);
  runKktCases(4, true, 2000, 22);
}
TEST(ExactAllocator, KktOnRandomFeasibleWrenchesPentagon) {
  runKktCases(5, false, 2000, 31);
  runKktCases(5, true, 2000, 32);
}
TEST(ExactAllocator, KktOnRandomFeasibleWrenchesManyCables) {
  // 12 cables: the largest expected robot; 20: beyond the fixed-capacity
  // storage, exercising the heap-allocated instantiation.
  runKktCases(12, false, 300, 41);
  runKktCases(12, true, 300, 42);
  runKktCases(20, false, 100, 43);
  runKktCases(20, true, 100, 44);
}

TEST(ExactAllocator, LeastNormSolutionHasANegativeTensionAtTheCentre) {
  // Centre of the triangle, W along +y. The null space of S is spanned by
  // h = (1, 1, 1) > 0 and the least-norm solution T_p = S^+ W is orthogonal
  // to it, so T_p always has a negative entry: the unconstrained answer is
  // never usable, and the allocator must move along h. With T_min = 0 the
  // optimum is T_p + alpha h with alpha = -min(T_p), one cable at 0 N.
  const StructureMatrix S = structureMatrix(paperTriangle(), Vec2::Zero());
  const Vec2 W(0, 30);
  const TensionLimits limits{0.0, kInf};
  const auto res = exact(limits)->allocate(S, W);
  const Eigen::VectorXd T_p = S.transpose() * (S * S.transpose()).inverse() * W;
  ASSERT_LT(T_p.minCoeff(), 0.0) << "T_p = " << vec(T_p);
  const Eigen::VectorXd expected = (T_p.array() - T_p.minCoeff()).matrix();
  ASSERT_EQ(res.status, AllocationStatus::Optimal);
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(res.tensions_N[i], expected[i], kExactResidualTol_N) << "cable " << i;
  EXPECT_TRUE(satisfiesKkt(S, W, limits, res));
}

/// Ipopt vs exact on random feasible wrenches.
void runIpoptVsExact(int n, bool finite_max, int cases, unsigned seed, double& worst_N) {
  cases = scaledCases(cases);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto anchors = regularPolygon(n, 1.0);
  TensionLimits limits;
  limits.min_N = 1.0;
  limits.max_N = finite_max ? 60.0 : kInf;
  const auto ex = exact(limits);
  const auto ip = ipopt(limits);
  int failures = 0;
  for (int c = 0; c < cases && failures < 5; ++c) {
    const StructureMatrix S = structureMatrix(anchors, randomPointInside(n, 1.0, rng));
    Eigen::VectorXd T0(n);
    for (int i = 0; i < n; ++i) T0[i] = limits.min_N + 50 * unit(rng);
    const Vec2 W = S * T0;
    const auto a = ex->allocate(S, W);
    const auto b = ip->allocate(S, W);
    ASSERT_EQ(a.status, AllocationStatus::Optimal) << describe(S, W, limits);
    EXPECT_EQ(b.status, AllocationStatus::Optimal) << describe(S, W, limits);
    EXPECT_GT(b.iterations, 0);
    EXPECT_LE(b.wrench_residual_N, kIpoptResidualTol_N) << describe(S, W, limits);
    const double diff = (a.tensions_N - b.tensions_N).cwiseAbs().maxCoeff();
    worst_N = std::max(worst_N, diff);
    EXPECT_LE(diff, kIpoptVsExactTol_N)
        << "case " << c << ": exact " << vec(a.tensions_N) << ", ipopt " << vec(b.tensions_N)
        << "\n" << describe(S, W, limits);
    if (diff > kIpoptVsExactTol_N) ++failures;
  }
}

TEST(IpoptAllocator, AgreesWithExactOnRandomFeasibleWrenches) {
  double worst_N = 0;
  runIpoptVsExact(3, false, 200, 51, worst_N);
  runIpoptVsExact(3, true, 200, 52, worst_N);
  runIpoptVsExact(4, false, 200, 53, worst_N);
  runIpoptVsExact(4, true, 200, 54, worst_N);
  runIpoptVsExact(5, true, 100, 55, worst_N);
  RecordProperty("worst_ipopt_vs_exact_N", std::to_string(worst_N));
  std::cout << "[ info     ] worst |T_ipopt - T_exact| = " << worst_N << " N (tolerance "
            << kIpoptVsExactTol_N << " N)\n";
}

TEST(Allocators, AgreeOnThePaperGeometry) {
  // Triangle of side 1 m, X on the circle of radius 0.2165 m, T_min = 1 N.
  const auto anchors = paperTriangle();
  const TensionLimits limits{1.0, kInf};
  const auto ex = exact(limits);
  const auto ip = ipopt(limits);
  const int poses = scaledCases(72);
  for (int k = 0; k < poses; ++k) {
    const double phi = 2 * kPi * k / 72;
    const Vec2 X = 0.2165 * Vec2(std::cos(phi), std::sin(phi));
    const StructureMatrix S = structureMatrix(anchors, X);
    // Wrenches: the centripetal-like inward push, the opposite, gravity-like
    // and tangential ones, from 0 to 40 N.
    const Vec2 radial(std::cos(phi), std::sin(phi)), tangent(-std::sin(phi), std::cos(phi));
    for (const Vec2& W : {Vec2(Vec2::Zero()), Vec2(-10 * radial), Vec2(10 * radial),
                          Vec2(0, -9.81), Vec2(0, 9.81), Vec2(40 * tangent - 5 * radial)}) {
      const auto a = ex->allocate(S, W);
      const auto b = ip->allocate(S, W);
      EXPECT_TRUE(satisfiesKkt(S, W, limits, a)) << describe(S, W, limits);
      ASSERT_EQ(b.status, AllocationStatus::Optimal) << describe(S, W, limits);
      for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(b.tensions_N[i], a.tensions_N[i], kIpoptVsExactTol_N)
            << "cable " << i << " at phi = " << phi << " rad, W = " << W.transpose() << " N";
    }
  }
}

TEST(Allocators, ResultsDoNotDependOnCallHistory) {
  const auto anchors = paperTriangle();
  const TensionLimits limits{1.0, 80.0};
  const StructureMatrix S1 = structureMatrix(anchors, Vec2(0.1, -0.05));
  const StructureMatrix S2 = structureMatrix(anchors, Vec2(-0.15, 0.12));
  const Vec2 W1(3, -9.81), W2(-25, 4);
  for (const auto& alloc : {exact(limits), ipopt(limits)}) {
    const auto first = alloc->allocate(S1, W1);
    const auto other = alloc->allocate(S2, W2);
    const auto again = alloc->allocate(S1, W1);
    EXPECT_EQ(first.status, again.status) << alloc->name();
    EXPECT_EQ(first.iterations, again.iterations) << alloc->name();
    // Bitwise equal: same input, no state carried between calls.
    EXPECT_EQ(first.tensions_N, again.tensions_N)
        << alloc->name() << ": " << vec(first.tensions_N) << " vs " << vec(again.tensions_N);
    EXPECT_NE(first.tensions_N, other.tensions_N);
    // A fresh object gives the same answer too.
    const auto fresh = (alloc->name() == "exact" ? exact(limits) : ipopt(limits))->allocate(S1, W1);
    EXPECT_EQ(first.tensions_N, fresh.tensions_N) << alloc->name();
  }
}

// ------------------------------------------------------------ infeasible

/// Infeasible result: status, bounds, least-squares optimality, reported
/// residual, and agreement with the projected-gradient reference.
void expectClosestFeasible(const StructureMatrix& S, const Vec2& W, const TensionLimits& limits,
                           const AllocationResult& res, const std::string& context) {
  EXPECT_EQ(res.status, AllocationStatus::Infeasible) << context;
  ASSERT_EQ(res.tensions_N.size(), S.cols()) << context;
  EXPECT_TRUE(isLeastSquaresOptimal(S, W, limits, res.tensions_N))
      << context << "\nT = " << vec(res.tensions_N);
  const double residual = (S * res.tensions_N - W).norm();
  EXPECT_NEAR(res.wrench_residual_N, residual, kExactResidualTol_N) << context;
  const Eigen::VectorXd ref = closestFeasibleReference(S, W, limits, kReferenceWeight);
  const double ref_residual = (S * ref - W).norm();
  EXPECT_LE(residual, ref_residual + kResidualOrderTol_N)
      << context << "\nT = " << vec(res.tensions_N) << ", reference " << vec(ref);
  const double diff = (res.tensions_N - ref).cwiseAbs().maxCoeff();
  EXPECT_LE(diff, kReferenceTol_N) << context << "\nT = " << vec(res.tensions_N)
                                   << ", reference " << vec(ref);
}

TEST(ExactAllocator, InfeasibleOutsideThePolygonAllAtMinimum) {
  // X below the triangle: every cable pulls upwards, W pushes down. Moving
  // any tension above T_min only adds upward force, so the closest feasible
  // choice is T = T_min for all cables, with residual |W - T_min S 1|.
  const auto anchors = paperTriangle();
  const StructureMatrix S = structureMatrix(anchors, Vec2(0, -1.0));
  const Vec2 W(0, -10);
  const TensionLimits limits{1.0, kInf};
  for (const auto& alloc : {exact(limits), ipopt(limits)}) {
    const auto res = alloc->allocate(S, W);
    ASSERT_EQ(res.status, AllocationStatus::Infeasible) << alloc->name();
    for (int i = 0; i < 3; ++i) EXPECT_EQ(res.tensions_N[i], 1.0) << alloc->name() << " cable " << i;
    EXPECT_NEAR(res.wrench_residual_N, (W - S * Eigen::Vector3d::Ones()).norm(), kExactResidualTol_N);
    expectClosestFeasible(S, W, limits, res, alloc->name());
  }
}

TEST(ExactAllocator, InfeasibleOutsideThePolygonOnTheConeBoundary) {
  // X to the right of the triangle, W mostly downwards-left: the closest
  // reachable wrench lies on the edge of the cone of S, so one cable is free.
  const auto anchors = paperTriangle();
  const StructureMatrix S = structureMatrix(anchors, Vec2(1.0, -0.6));
  const TensionLimits limits{1.0, kInf};
  for (const Vec2& W : {Vec2(-20, -15), Vec2(5, -30), Vec2(-30, 40)}) {
    for (const auto& alloc : {exact(limits), ipopt(limits)}) {
      const auto res = alloc->allocate(S, W);
      expectClosestFeasible(S, W, limits, res,
                            alloc->name() + ", W = (" + std::to_string(W.x()) + ", " +
                                std::to_string(W.y()) + ") N\n" + describe(S, W, limits));
    }
  }
}

TEST(ExactAllocator, InfeasibleWhenMaxTensionIsTooLow) {
  // Centre of the triangle: every wrench is reachable without an upper
  // limit, but 100 N upwards needs more than 5 N per cable.
  const StructureMatrix S = structureMatrix(paperTriangle(), Vec2::Zero());
  const TensionLimits limits{1.0, 5.0};
  for (const Vec2& W : {Vec2(0, 100), Vec2(30, -60), Vec2(8, 3)}) {
    for (const auto& alloc : {exact(limits), ipopt(limits)}) {
      const auto res = alloc->allocate(S, W);
      expectClosestFeasible(S, W, limits, res, alloc->name() + "\n" + describe(S, W, limits));
    }
  }
  // Straight up at 100 N: cable 2 pulls straight up, cables 0 and 1 pull
  // 30 deg below the horizontal, so S T = (cos30 (T1 - T0), T2 - (T0 + T1)/2).
  // Closest: T = (T_min, T_min, T_max) = (1, 1, 5) N, residual 100 - 4 = 96 N.
  const auto res = exact(limits)->allocate(S, Vec2(0, 100));
  EXPECT_NEAR(res.tensions_N[0], 1.0, kExactResidualTol_N);
  EXPECT_NEAR(res.tensions_N[1], 1.0, kExactResidualTol_N);
  EXPECT_NEAR(res.tensions_N[2], 5.0, kExactResidualTol_N);
  EXPECT_NEAR(res.wrench_residual_N, 96.0, kExactResidualTol_N);
}

/// Random infeasible and borderline cases: points outside the polygon, and
/// points inside with a low T_max. Checked against the reference; feasible
/// draws are checked with KKT. At least a third of the draws must be
/// infeasible for the test to mean something.
void runRandomClosestFeasible(int n, int cases, unsigned seed) {
  cases = scaledCases(cases);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto anchors = regularPolygon(n, 1.0);
  int infeasible = 0;
  for (int c = 0; c < cases; ++c) {
    TensionLimits limits;
    limits.min_N = 1.0 + 2 * unit(rng);
    Vec2 X;
    if (c % 2 == 0) {  // outside: radius 1.2 R .. 3 R
      const double radius = 1.2 + 1.8 * unit(rng), angle = 2 * kPi * unit(rng);
      X = Vec2(radius * std::cos(angle), radius * std::sin(angle));
      limits.max_N = c % 4 == 0 ? kInf : limits.min_N + 5 + 40 * unit(rng);
    } else {
      X = randomPointInside(n, 1.0, rng);
      limits.max_N = limits.min_N + 1 + 10 * unit(rng);
    }
    const StructureMatrix S = structureMatrix(anchors, X);
    const double magnitude = 5 + 60 * unit(rng), angle = 2 * kPi * unit(rng);
    const Vec2 W(magnitude * std::cos(angle), magnitude * std::sin(angle));
    const auto res = exact(limits)->allocate(S, W);
    const std::string context = "case " + std::to_string(c) + "\n" + describe(S, W, limits);
    if (res.status == AllocationStatus::Optimal) {
      EXPECT_TRUE(satisfiesKkt(S, W, limits, res)) << context;
      const Eigen::VectorXd ref = closestFeasibleReference(S, W, limits, kReferenceWeight);
      EXPECT_LE((res.tensions_N - ref).cwiseAbs().maxCoeff(), kReferenceTol_N) << context;
    } else {
      ++infeasible;
      expectClosestFeasible(S, W, limits, res, context);
    }
  }
  EXPECT_GE(infeasible, cases / 3) << "too few infeasible draws to test anything";
}

TEST(ExactAllocator, ClosestFeasibleOnRandomInfeasibleWrenches) {
  runRandomClosestFeasible(3, 150, 61);
  runRandomClosestFeasible(4, 150, 62);
  runRandomClosestFeasible(5, 100, 63);
}

TEST(IpoptAllocator, InfeasibleRandomCasesMatchExact) {
  std::mt19937 rng(71);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto anchors = regularPolygon(4, 1.0);
  const TensionLimits limits{1.0, 30.0};
  const auto ex = exact(limits);
  const auto ip = ipopt(limits);
  int infeasible = 0;
  for (int c = 0; c < 60; ++c) {
    const double radius = 1.2 + 1.8 * unit(rng), angle = 2 * kPi * unit(rng);
    const StructureMatrix S = structureMatrix(anchors, radius * Vec2(std::cos(angle), std::sin(angle)));
    const double magnitude = 5 + 60 * unit(rng), w_angle = 2 * kPi * unit(rng);
    const Vec2 W(magnitude * std::cos(w_angle), magnitude * std::sin(w_angle));
    const auto a = ex->allocate(S, W);
    const auto b = ip->allocate(S, W);
    EXPECT_EQ(a.status, b.status) << "case " << c << "\n" << describe(S, W, limits);
    if (a.status == AllocationStatus::Infeasible) ++infeasible;
    EXPECT_LE((a.tensions_N - b.tensions_N).cwiseAbs().maxCoeff(), kIpoptVsExactTol_N)
        << "case " << c << ": exact " << vec(a.tensions_N) << " (" << cddr::toString(a.status)
        << "), ipopt " << vec(b.tensions_N) << " (" << cddr::toString(b.status) << ")";
  }
  EXPECT_GE(infeasible, 20) << "too few infeasible draws to test anything";
}

// ------------------------------------------------------------ degenerate

TEST(Allocators, CollinearCablesRankOne) {
  // Two anchors on the x axis either side of X = 0: S = [-1 1; 0 0].
  StructureMatrix S(2, 2);
  S << -1, 1, 0, 0;
  const TensionLimits limits{1.0, kInf};
  // Along the line: -T1 + T2 = 3, least norm with T >= 1: T = (1, 4).
  const auto along = exact(limits)->allocate(S, Vec2(3, 0));
  ASSERT_EQ(along.status, AllocationStatus::Optimal);
  EXPECT_NEAR(along.tensions_N[0], 1.0, kExactResidualTol_N);
  EXPECT_NEAR(along.tensions_N[1], 4.0, kExactResidualTol_N);
  // Across the line: unreachable; closest is S T = 0 with least norm, T = (1, 1).
  const auto across = exact(limits)->allocate(S, Vec2(0, -10));
  ASSERT_EQ(across.status, AllocationStatus::Infeasible);
  EXPECT_NEAR(across.tensions_N[0], 1.0, kExactResidualTol_N);
  EXPECT_NEAR(across.tensions_N[1], 1.0, kExactResidualTol_N);
  EXPECT_NEAR(across.wrench_residual_N, 10.0, kExactResidualTol_N);

  // Three collinear anchors at x = -1, 1, 2 seen from X = 0.
  StructureMatrix S3(2, 3);
  S3 << -1, 1, 1, 0, 0, 0;
  const auto along3 = exact(limits)->allocate(S3, Vec2(5, 0));  // -T1 + T2 + T3 = 5
  ASSERT_EQ(along3.status, AllocationStatus::Optimal);
  EXPECT_NEAR(along3.tensions_N[0], 1.0, kExactResidualTol_N);
  EXPECT_NEAR(along3.tensions_N[1], 3.0, kExactResidualTol_N);
  EXPECT_NEAR(along3.tensions_N[2], 3.0, kExactResidualTol_N);
  // Off the line: closest is -T1 + T2 + T3 = 0, least norm T = (2, 1, 1).
  const auto off3 = exact(limits)->allocate(S3, Vec2(0, 1));
  ASSERT_EQ(off3.status, AllocationStatus::Infeasible);
  EXPECT_NEAR(off3.tensions_N[0], 2.0, kExactResidualTol_N);
  EXPECT_NEAR(off3.tensions_N[1], 1.0, kExactResidualTol_N);
  EXPECT_NEAR(off3.tensions_N[2], 1.0, kExactResidualTol_N);
  EXPECT_NEAR(off3.wrench_residual_N, 1.0, kExactResidualTol_N);

  // Ipopt on the same rank-deficient problems: no crash, a status, tensions
  // in the box; when it claims Optimal or Infeasible it must agree with exact.
  for (const auto& [Sd, W] : {std::pair{S, Vec2(3, 0)}, std::pair{S, Vec2(0, -10)},
                              std::pair{S3, Vec2(5, 0)}, std::pair{S3, Vec2(0, 1)}}) {
    const auto e = exact(limits)->allocate(Sd, W);
    const auto res = ipopt(limits)->allocate(Sd, W);
    ASSERT_EQ(res.tensions_N.size(), Sd.cols());
    EXPECT_TRUE((res.tensions_N.array() >= limits.min_N).all()) << vec(res.tensions_N);
    if (res.status != AllocationStatus::SolverFailed) {
      EXPECT_EQ(res.status, e.status) << describe(Sd, W, limits);
      EXPECT_LE((res.tensions_N - e.tensions_N).cwiseAbs().maxCoeff(), kIpoptVsExactTol_N)
          << "ipopt " << vec(res.tensions_N) << " (" << cddr::toString(res.status)
          << "), exact " << vec(e.tensions_N) << "\n" << describe(Sd, W, limits);
    }
  }
}

TEST(Allocators, TwoCables) {
  // Anchors up-left and up-right of X: S columns (-1, 1)/sqrt2, (1, 1)/sqrt2.
  StructureMatrix S(2, 2);
  S << -1, 1, 1, 1;
  S /= std::sqrt(2.0);
  const TensionLimits limits{1.0, kInf};
  for (const auto& alloc : {exact(limits), ipopt(limits)}) {
    // Lifting 10 N: T1 = T2 = 10/sqrt2 N, uniquely (S is invertible).
    const auto up = alloc->allocate(S, Vec2(0, 10));
    ASSERT_EQ(up.status, AllocationStatus::Optimal) << alloc->name();
    EXPECT_NEAR(up.tensions_N[0], 10 / std::sqrt(2.0), kIpoptVsExactTol_N) << alloc->name();
    EXPECT_NEAR(up.tensions_N[1], 10 / std::sqrt(2.0), kIpoptVsExactTol_N) << alloc->name();
    // Pushing down is impossible: closest is both at T_min.
    const auto down = alloc->allocate(S, Vec2(0, -10));
    ASSERT_EQ(down.status, AllocationStatus::Infeasible) << alloc->name();
    EXPECT_NEAR(down.tensions_N[0], 1.0, kIpoptVsExactTol_N) << alloc->name();
    EXPECT_NEAR(down.tensions_N[1], 1.0, kIpoptVsExactTol_N) << alloc->name();
  }
}

TEST(Allocators, ZeroColumnIsHeldAtMinimumTension) {
  // A zero column (the end effector on an anchor, or a slack model) cannot
  // contribute to S T; the least-norm choice for it is T_min.
  StructureMatrix S(2, 3);
  S << -1, 1, 0, 1, 1, 0;
  S.leftCols(2) /= std::sqrt(2.0);
  const TensionLimits limits{1.0, kInf};
  const auto res = exact(limits)->allocate(S, Vec2(0, 10));
  ASSERT_EQ(res.status, AllocationStatus::Optimal);
  EXPECT_NEAR(res.tensions_N[0], 10 / std::sqrt(2.0), kExactResidualTol_N);
  EXPECT_NEAR(res.tensions_N[1], 10 / std::sqrt(2.0), kExactResidualTol_N);
  EXPECT_EQ(res.tensions_N[2], 1.0);
}

TEST(Allocators, NonFiniteInputFailsCleanly) {
  const TensionLimits limits{1.0, kInf};
  StructureMatrix S = structureMatrix(paperTriangle(), Vec2::Zero());
  S(0, 1) = std::numeric_limits<double>::quiet_NaN();  // e.g. X exactly on an anchor
  for (const auto& alloc : {exact(limits), ipopt(limits)}) {
    const auto res = alloc->allocate(S, Vec2(0, 10));
    EXPECT_EQ(res.status, AllocationStatus::SolverFailed) << alloc->name();
    ASSERT_EQ(res.tensions_N.size(), 3);
    EXPECT_TRUE((res.tensions_N.array() == limits.min_N).all()) << vec(res.tensions_N);
    const StructureMatrix good = structureMatrix(paperTriangle(), Vec2::Zero());
    const auto bad_w = alloc->allocate(good, Vec2(kInf, 0));
    EXPECT_EQ(bad_w.status, AllocationStatus::SolverFailed) << alloc->name();
  }
}

TEST(ExactAllocator, FewerThanTwoCablesDoNotCrash) {
  // Outside the documented n >= 2, but must still return something sane.
  const TensionLimits limits{1.0, kInf};
  StructureMatrix S1(2, 1);
  S1 << 0, 1;
  const auto reach = exact(limits)->allocate(S1, Vec2(0, 5));
  EXPECT_EQ(reach.status, AllocationStatus::Optimal);
  EXPECT_NEAR(reach.tensions_N[0], 5.0, kExactResidualTol_N);
  const auto miss = exact(limits)->allocate(S1, Vec2(1, 5));
  EXPECT_EQ(miss.status, AllocationStatus::Infeasible);
  EXPECT_NEAR(miss.tensions_N[0], 5.0, kExactResidualTol_N);
  const StructureMatrix S0(2, 0);
  EXPECT_EQ(exact(limits)->allocate(S0, Vec2::Zero()).status, AllocationStatus::Optimal);
  EXPECT_EQ(exact(limits)->allocate(S0, Vec2(1, 0)).status, AllocationStatus::Infeasible);
}

TEST(IpoptAllocator, IterationLimitGivesSolverFailed) {
  const TensionLimits limits{1.0, kInf};
  IpoptSettings settings;
  settings.max_iterations = 1;
  settings.seed_from_exact = false;  // a cold start needs more than one iteration
  const auto alloc = cddr::makeIpoptAllocator(limits, settings);
  const StructureMatrix S = structureMatrix(paperTriangle(), Vec2(0.1, 0.1));
  const auto res = alloc->allocate(S, Vec2(-20, -15));
  EXPECT_EQ(res.status, AllocationStatus::SolverFailed);
  ASSERT_EQ(res.tensions_N.size(), 3);
  EXPECT_TRUE((res.tensions_N.array() >= limits.min_N).all()) << vec(res.tensions_N);
  EXPECT_NEAR(res.wrench_residual_N, (S * res.tensions_N - Vec2(-20, -15)).norm(), 1e-12);
}

// ------------------------------------------------------------ validation

void expectInvalid(const std::function<void()>& make, const std::string& fragment) {
  try {
    make();
    ADD_FAILURE() << "no exception; expected one mentioning \"" << fragment << "\"";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos)
        << "message \"" << e.what() << "\" does not contain \"" << fragment << "\"";
  }
}

TEST(Allocators, ConstructorsValidateLimitsAndSettings) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  using Maker = std::function<std::unique_ptr<TensionAllocator>(const TensionLimits&)>;
  for (const Maker& make : {Maker(exact), Maker(ipopt)}) {
    expectInvalid([&] { make({-1.0, kInf}); }, "allocator: min_tension = -1 N must be");
    expectInvalid([&] { make({nan, kInf}); }, "min_tension = nan");
    expectInvalid([&] { make({kInf, kInf}); }, "min_tension = inf");
    expectInvalid([&] { make({2.0, 0.5}); }, "max_tension = 0.5 N must be > min_tension = 2 N");
    expectInvalid([&] { make({2.0, 2.0}); }, "max_tension = 2 N");
    expectInvalid([&] { make({1.0, nan}); }, "max_tension = nan");
    EXPECT_NO_THROW(make({0.0, kInf}));
    EXPECT_NO_THROW(make({0.0, 1e-3}));
  }
  expectInvalid([] { cddr::makeIpoptAllocator({}, {0.0, 100}); }, "tolerance = 0");
  expectInvalid([nan] { cddr::makeIpoptAllocator({}, {nan, 100}); }, "tolerance = nan");
  expectInvalid([] { cddr::makeIpoptAllocator({}, {1e-8, 0}); }, "max_iterations = 0");
}

}  // namespace

namespace {

// IpoptSettings::seed_from_exact: Ipopt started at the exact optimum (on its
// central path) must confirm it, agree with exact, and stay a function of
// the input only (bitwise equal on repeated input after other calls).
TEST(IpoptAllocator, SeedFromExactAgreesAndIsHistoryFree) {
  IpoptSettings settings;
  settings.seed_from_exact = true;
  std::mt19937 rng(61);
  for (const int n : {3, 4, 5}) {
    const TensionLimits limits{1.0, 80.0};
    const auto ex = exact(limits);
    const auto ip = cddr::makeIpoptAllocator(limits, settings);
    const auto anchors = regularPolygon(n, 0.5);
    std::uniform_real_distribution<double> u(-0.15, 0.15), w(-30, 30);
    for (int c = 0; c < 100; ++c) {
      const StructureMatrix S = structureMatrix(anchors, Vec2(u(rng), u(rng)));
      const Vec2 W(w(rng), w(rng));
      const auto a = ex->allocate(S, W);
      const auto b = ip->allocate(S, W);
      if (a.status != AllocationStatus::Optimal) continue;
      ASSERT_EQ(b.status, AllocationStatus::Optimal) << describe(S, W, limits);
      EXPECT_LE((a.tensions_N - b.tensions_N).cwiseAbs().maxCoeff(), kIpoptVsExactTol_N)
          << describe(S, W, limits);
      EXPECT_LE(b.wrench_residual_N, kIpoptResidualTol_N) << describe(S, W, limits);
      const auto again = ip->allocate(S, W);
      EXPECT_EQ(b.tensions_N, again.tensions_N) << describe(S, W, limits);
    }
  }
}

// The paper's circle as the Simbody runs see it (and as
// tests/benchmarks/bench_allocator.cpp times it): the triangle and the
// square of side 1 m, X around the circle of radius 0.2165 m, wrenches of
// 10..40 N turning with it.
struct CircleProblem {
  StructureMatrix S;
  Vec2 W;
};
std::vector<CircleProblem> circleProblems(int n, int poses) {
  const std::vector<Vec2> anchors =
      n == 3 ? paperTriangle()
             : std::vector<Vec2>{Vec2(-0.5, -0.5), Vec2(0.5, -0.5), Vec2(0.5, 0.5), Vec2(-0.5, 0.5)};
  std::vector<CircleProblem> problems;
  for (int k = 0; k < poses; ++k) {
    const double phi = 2 * kPi * k / poses;
    const Vec2 radial(std::cos(phi), std::sin(phi)), tangent(-std::sin(phi), std::cos(phi));
    const double magnitude = 25 + 15 * std::sin(3 * phi);
    problems.push_back({structureMatrix(anchors, 0.2165 * radial),
                        magnitude * (0.8 * tangent - 0.6 * std::cos(5 * phi) * radial).normalized()});
  }
  return problems;
}

// Seeded, Ipopt must find its convergence test met at the seed itself
// (iteration 0): any iteration costs a MUMPS analysis, factorisation and
// solve, ~10x a converged check, and the paper runs allocate ~4400 times per
// simulated second. Cables that are free but within ~0.01-0.07 N of T_min
// used to need one iteration (their barrier multiplier mu/gap exceeded tol
// in the dual infeasibility; 7 of these 720 problems). Exact iteration
// count, no tolerance: it is a count.
TEST(IpoptAllocator, SeedFromExactIsConfirmedAtIterationZeroOnThePaperCircle) {
  IpoptSettings settings;
  settings.seed_from_exact = true;
  for (const TensionLimits limits : {TensionLimits{1.0, 150.0}, TensionLimits{1.0, kInf}}) {
    for (const int n : {3, 4}) {
      const auto ex = exact(limits);
      const auto ip = cddr::makeIpoptAllocator(limits, settings);
      int iterated = 0;
      double worst_N = 0;
      for (const auto& p : circleProblems(n, 360)) {
        const auto a = ex->allocate(p.S, p.W);
        const auto b = ip->allocate(p.S, p.W);
        ASSERT_EQ(a.status, AllocationStatus::Optimal) << describe(p.S, p.W, limits);
        ASSERT_EQ(b.status, AllocationStatus::Optimal) << describe(p.S, p.W, limits);
        if (b.iterations != 0) ++iterated;
        EXPECT_EQ(b.iterations, 0) << "expected 0 iterations, found " << b.iterations << "\n"
                                   << describe(p.S, p.W, limits) << "\nexact " << vec(a.tensions_N);
        worst_N = std::max(worst_N, (a.tensions_N - b.tensions_N).cwiseAbs().maxCoeff());
      }
      EXPECT_LE(worst_N, kIpoptVsExactTol_N);
      std::cout << "[ info     ] " << n << " cables, T_max " << limits.max_N << " N: " << iterated
                << " of 360 seeded solves iterated (expected 0); worst |T_ipopt - T_exact| = "
                << worst_N << " N (tolerance " << kIpoptVsExactTol_N << " N)\n";
    }
  }
}

/// A continued answer solves one R x R system (R = 2, 3) of well-conditioned
/// geometry: round-off ~1e-14 N at 40 N, times the conditioning of S_F
/// (~1e2 on these poses), with two orders of margin.
constexpr double kContinuedVsExactTol_N = 1e-10;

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

// allocate(S, W, near) (allocator.hpp): Ipopt continues near's active set
// where it certifies as the optimum, else solves. Along the paper's circle
// (360 poses, or 180 with T_max = 30 N, which some cables reach and some
// wrenches exceed; near = the previous pose's answer, as the integrator's step
// start is for its stages; measured 87-99 % continued), and with near taken
// from the opposite side of the circle (a wrong active set, which the
// certificate must refuse), every answer must be the exact optimum:
// continued ones to round-off (kContinuedVsExactTol_N), solved ones to
// Ipopt's kIpoptVsExactTol_N. The
// counts show both branches run: most neighbours share an active set
// (continued), and the circle crosses active-set changes, where the
// certificate must send the problem to Ipopt. The exact allocator ignores
// near: bit for bit its two-argument answer.
TEST(IpoptAllocator, ContinuesANearbyActiveSetOnlyWhereItIsTheOptimum) {
  for (const TensionLimits limits : {TensionLimits{1.0, kInf}, TensionLimits{1.0, 30.0}}) {
    int at_max = 0;  // continued answers with a cable at T_max
    for (const int n : {3, 4}) {
      const auto ex = exact(limits);
      const auto ip = cddr::makeIpoptAllocator(limits);
      // (Fewer poses with T_max: Ipopt takes ~10 ms on each infeasible one.)
      const auto problems = circleProblems(n, std::isfinite(limits.max_N) ? 180 : 360);
      std::vector<AllocationResult> answers;
      for (const auto& p : problems) answers.push_back(ip->allocate(p.S, p.W));
      for (const size_t offset : {size_t{1}, problems.size() / 2}) {
        const NearCounts c = checkNearAnswers(*ex, *ip, problems, answers, limits, offset);
        const int continued = c.continued, solved = c.solved;
        at_max += c.at_max;
        std::cout << "[ info     ] " << n << " cables, T_max " << limits.max_N << " N, near = pose k - " << offset
                  << ": " << continued << " continued (worst " << c.worst_continued_N << " N), " << solved
                  << " solved (worst " << c.worst_solved_N << " N), " << c.not_optimal << " not optimal\n";
        EXPECT_GE(solved, 1) << "no pose needed a solve: the certificate was never tested against a change";
        if (offset == 1) {
          EXPECT_GE(continued, 0.8 * (continued + solved))
              << "neighbouring poses share active sets: expected >= 80 % of " << continued + solved
              << " continued, found " << continued;
        }
      }
    }
    if (std::isfinite(limits.max_N)) {
      EXPECT_GE(at_max, 1) << "no continued answer had a cable at T_max";
    }
  }
  // A near answer that is not Optimal, or of another size, is no hint.
  const TensionLimits limits{1.0, kInf};
  const auto ip = cddr::makeIpoptAllocator(limits);
  const auto p = circleProblems(3, 8)[0];
  AllocationResult near = ip->allocate(p.S, p.W);
  near.status = AllocationStatus::Infeasible;
  EXPECT_FALSE(ip->allocate(p.S, p.W, near).continued);
  near.status = AllocationStatus::Optimal;
  near.tensions_N.conservativeResize(2);
  EXPECT_FALSE(ip->allocate(p.S, p.W, near).continued);
}

// Ipopt's algorithm objects are built on the first solve of a structure and
// reused for later solves of it (allocator_ipopt.cpp). Whatever came before,
// every answer must be the one a fresh allocator gives for that problem
// alone, bit for bit (status, iterations, tensions): feasible and infeasible
// wrenches, 3 and 4 cables, per-cable boxes with and without upper bounds
// and with a fixed cable (each a different structure), cold and seeded, and
// with an iteration limit that some solves hit.
TEST(IpoptAllocator, ReusedSolverAnswersAsAFreshOneBitForBit) {
  struct Case {
    int n;
    Vec2 X;
    Vec2 W;
    int box;  // 0: the limits; 1: per-cable, upper finite; 2: upper inf; 3: cable 0 fixed
  };
  std::mt19937 rng(97);
  std::uniform_real_distribution<double> inside(-0.15, 0.15), w(-40, 40), unit(0, 1);
  // Runs of six problems of one structure (the reuse path), then another
  // box, then the other n: 3 cables for the first half, 4 for the second.
  std::vector<Case> cases;
  const int count = scaledCases(48);
  for (int c = 0; c < count; ++c) {
    const bool outside = c % 5 == 4;  // infeasible: X outside the polygon
    const Vec2 X = outside ? Vec2(1.2 + unit(rng), 0.3 * unit(rng)) : Vec2(inside(rng), inside(rng));
    cases.push_back({c < count / 2 ? 3 : 4, X, Vec2(w(rng), w(rng)), (c / 6) % 4});
  }
  const TensionLimits limits{1.0, 60.0};
  auto solve = [&](const TensionAllocator& alloc, const Case& k) {
    const StructureMatrix S = structureMatrix(regularPolygon(k.n, 0.5), k.X);
    if (k.box == 0) return alloc.allocate(S, k.W);
    Eigen::VectorXd lo = Eigen::VectorXd::Constant(k.n, 1.0);
    Eigen::VectorXd hi = Eigen::VectorXd::Constant(k.n, k.box == 2 ? kInf : 45.0);
    if (k.box == 3) lo[0] = hi[0] = 5.0;
    return alloc.allocate(S, k.W, lo, hi);
  };
  for (const bool seeded : {false, true}) {
    for (const int max_iterations : {200, 8}) {
      IpoptSettings settings;
      settings.seed_from_exact = seeded;
      settings.max_iterations = max_iterations;
      const auto reused = cddr::makeIpoptAllocator(limits, settings);
      int count[3] = {0, 0, 0};  // Optimal, Infeasible, SolverFailed
      for (size_t c = 0; c < cases.size(); ++c) {
        const auto a = solve(*reused, cases[c]);
        const auto b = solve(*cddr::makeIpoptAllocator(limits, settings), cases[c]);
        ++count[static_cast<int>(a.status)];
        const std::string context = "case " + std::to_string(c) + (seeded ? ", seeded" : ", cold") +
                                    ", max_iter " + std::to_string(max_iterations);
        EXPECT_EQ(a.status, b.status) << context;
        EXPECT_EQ(a.iterations, b.iterations) << context;
        EXPECT_TRUE(a.tensions_N.size() == b.tensions_N.size() &&
                    (a.tensions_N.array() == b.tensions_N.array()).all())
            << context << ": reused " << vec(a.tensions_N) << ", fresh " << vec(b.tensions_N);
      }
      std::cout << "[ info     ] " << (seeded ? "seeded" : "cold") << ", max_iter " << max_iterations
                << ": " << count[0] << " optimal, " << count[1] << " infeasible, " << count[2]
                << " solver failed\n";
      // For the sequence to test anything, solves must end in different
      // ways: optimal and infeasible, or (at 8 iterations, where Ipopt's
      // infeasibility detection does not finish) optimal and at the limit.
      if (scaledCases(48) == 48) {
        EXPECT_GT(count[0], 0);
        EXPECT_GT(count[max_iterations == 8 ? 2 : 1], 0);
      }
    }
  }
}

// ------------------------------------------------- per-call, per-cable bounds
// allocate(S, W, lower, upper): the box of the dynamic allocation (motor
// torque limits mapped to tensions). Same tolerances as above.

/// KKT check with per-cable bounds when at least two cables are free (then
/// nu is fixed by the free set); otherwise only feasibility is checked and
/// the result is held to Ipopt by the caller.
::testing::AssertionResult satisfiesBoxKkt(const StructureMatrix& S, const Vec2& W, const Eigen::VectorXd& lo,
                                           const Eigen::VectorXd& hi, const AllocationResult& res) {
  const int n = static_cast<int>(S.cols());
  const Eigen::VectorXd& T = res.tensions_N;
  for (int i = 0; i < n; ++i)
    if (!(T[i] >= lo[i] && T[i] <= hi[i]))
      return ::testing::AssertionFailure() << "T_" << i << " = " << T[i] << " outside [" << lo[i] << ", " << hi[i] << "]";
  // The solver's own feasibility test is relative (1e-11 of |W| + sum |T_i|:
  // random boxes put tensions up to ~70 N, sums ~300 N); allow twice that.
  const double residual_tol = kExactResidualTol_N + 2e-11 * (W.norm() + T.cwiseAbs().sum());
  if ((S * T - W).norm() > residual_tol)
    return ::testing::AssertionFailure() << "||S T - W|| = " << (S * T - W).norm() << " > " << residual_tol;
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  Vec2 rhs = Vec2::Zero();
  int free_count = 0;
  for (int i = 0; i < n; ++i)
    if (T[i] > lo[i] + kActiveTol_N && T[i] < hi[i] - kActiveTol_N) {
      H += S.col(i) * S.col(i).transpose();
      rhs += T[i] * S.col(i);
      ++free_count;
    }
  if (free_count < 2 || std::abs(H.determinant()) < 1e-12) return ::testing::AssertionSuccess();
  const Vec2 nu = H.ldlt().solve(rhs);
  // nu = H^-1 (...) amplifies the round-off of T by cond(H); with random
  // boxes H of two nearly parallel free cables reaches cond ~1e2-1e3.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(H);
  const double cond = eig.eigenvalues()[1] / eig.eigenvalues()[0];
  const double tol = kKktTol_N * std::max(1.0, cond) * (1.0 + T.cwiseAbs().maxCoeff());
  for (int i = 0; i < n; ++i) {
    const double mu = T[i] - S.col(i).dot(nu);
    const bool at_min = T[i] <= lo[i] + kActiveTol_N, at_max = T[i] >= hi[i] - kActiveTol_N;
    if ((at_min && mu < -tol) || (at_max && mu > tol) || (!at_min && !at_max && std::abs(mu) > tol))
      return ::testing::AssertionFailure() << "KKT violated for cable " << i << ": mu = " << mu << ", tol " << tol
                                           << ", cond " << cond << ", T_i " << T[i] << " in [" << lo[i] << ", " << hi[i] << "]";
  }
  return ::testing::AssertionSuccess();
}

TEST(PerCableBounds, EqualToTheLimitsGiveTheTwoArgumentResultBitForBit) {
  const TensionLimits limits{1.0, 60.0};
  const auto ex = exact(limits);
  const auto ip = ipopt(limits);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.2, 0.2), w(-40, 40);
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(3, 1.0), hi = Eigen::VectorXd::Constant(3, 60.0);
  for (int c = 0; c < scaledCases(50); ++c) {
    const StructureMatrix S = structureMatrix(paperTriangle(), Vec2(u(rng), u(rng)));
    const Vec2 W(w(rng), w(rng));
    const auto a = ex->allocate(S, W), b = ex->allocate(S, W, lo, hi);
    EXPECT_EQ(a.status, b.status);
    EXPECT_TRUE((a.tensions_N.array() == b.tensions_N.array()).all()) << describe(S, W, limits);
    const auto c2 = ip->allocate(S, W), d = ip->allocate(S, W, lo, hi);
    EXPECT_EQ(c2.status, d.status);
    EXPECT_TRUE((c2.tensions_N.array() == d.tensions_N.array()).all()) << describe(S, W, limits);
  }
}

TEST(PerCableBounds, ExactIsOptimalAndIpoptAgrees) {
  // Random per-cable boxes (lower in [0, 10] N, width in [2, 60] N or
  // unbounded) at random positions in the square and the triangle.
  const auto ex = exact(TensionLimits{0.0, kInf});
  const auto ip = ipopt(TensionLimits{0.0, kInf});
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.15, 0.15), w(-40, 40), lo_d(0, 10), width(2, 60), coin(0, 1);
  int optimal = 0, infeasible = 0;
  for (int n : {3, 4, 5}) {
    const auto anchors = regularPolygon(n, 0.5);
    for (int c = 0; c < scaledCases(150); ++c) {
      const StructureMatrix S = structureMatrix(anchors, Vec2(u(rng), u(rng)));
      const Vec2 W(w(rng), w(rng));
      Eigen::VectorXd lo(n), hi(n);
      for (int i = 0; i < n; ++i) {
        lo[i] = lo_d(rng);
        hi[i] = coin(rng) < 0.3 ? kInf : lo[i] + width(rng);
      }
      const auto a = ex->allocate(S, W, lo, hi);
      const auto b = ip->allocate(S, W, lo, hi);
      for (int i = 0; i < n; ++i) {
        ASSERT_GE(a.tensions_N[i], lo[i]);
        ASSERT_LE(a.tensions_N[i], hi[i]);
        ASSERT_GE(b.tensions_N[i], lo[i]);
        ASSERT_LE(b.tensions_N[i], hi[i]);
      }
      if (a.status == AllocationStatus::Optimal) {
        ++optimal;
        EXPECT_TRUE(satisfiesBoxKkt(S, W, lo, hi, a));
        ASSERT_EQ(b.status, AllocationStatus::Optimal);
        EXPECT_LE((a.tensions_N - b.tensions_N).cwiseAbs().maxCoeff(), kIpoptVsExactTol_N);
      } else {
        ++infeasible;
        EXPECT_EQ(a.status, AllocationStatus::Infeasible);
        EXPECT_NE(b.status, AllocationStatus::Optimal);
        // Least-squares optimality of the closest feasible tensions.
        const Vec2 r = W - S * a.tensions_N;
        for (int i = 0; i < n; ++i) {
          const double g = S.col(i).dot(r);
          if (a.tensions_N[i] <= lo[i] + kActiveTol_N) EXPECT_LE(g, kKktTol_N * 10);
          else if (a.tensions_N[i] >= hi[i] - kActiveTol_N) EXPECT_GE(g, -kKktTol_N * 10);
          else EXPECT_NEAR(g, 0.0, kKktTol_N * 10);
        }
      }
    }
  }
  // Both kinds must occur often enough to test anything: at full scale
  // (450 draws) more than 50 optimal and 5 infeasible.
  const int draws = 3 * scaledCases(150);
  EXPECT_GT(optimal, draws / 9);
  EXPECT_GT(infeasible, draws / 90);
}

TEST(PerCableBounds, FixedCablesAndBadBounds) {
  const auto ex = exact(TensionLimits{1.0, kInf});
  const StructureMatrix S = structureMatrix(paperTriangle(), Vec2(0.02, -0.01));
  // Cable 0 fixed at 7 N (lower == upper): the others carry the rest.
  Eigen::VectorXd lo = Eigen::VectorXd::Constant(3, 1.0), hi = Eigen::VectorXd::Constant(3, kInf);
  lo[0] = hi[0] = 7.0;
  const Vec2 W(3.0, 2.0);
  const auto a = ex->allocate(S, W, lo, hi);
  ASSERT_EQ(a.status, AllocationStatus::Optimal);
  EXPECT_EQ(a.tensions_N[0], 7.0);
  EXPECT_LE((S * a.tensions_N - W).norm(), kExactResidualTol_N);
  lo[1] = 5;
  hi[1] = 4;  // empty box
  EXPECT_EQ(ex->allocate(S, W, lo, hi).status, AllocationStatus::SolverFailed);
  EXPECT_THROW(ex->allocate(S, W, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2)), std::invalid_argument);
}

}  // namespace

// ======================================================= rigid platform (3 rows)
// S is 3 x n: column i = (-u_i, (R b_i) x (-u_i)), the unit force of cable i
// on the platform and its moment about the platform's reference point X
// (u_i from anchor A_i to the attachment X + R b_i, b_i in the platform
// frame, R the rotation by theta); W = (Fx, Fy, M) in N, N, N m.
namespace {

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
Platform randomPlatform(int n, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Platform platform;
  for (int i = 0; i < n; ++i) {
    platform.anchors.push_back(cddr_test::onRectangle(2.0, 1.5, (i + unit(rng)) / n));
    platform.attachments.push_back(cddr_test::onRectangle(0.2, 0.1, unit(rng)));
  }
  return platform;
}

std::string describe3(const StructureMatrix3& S, const Vec3& W, const Eigen::VectorXd& lo,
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
BruteForce bruteForce(const StructureMatrix3& S, const Vec3& W, const Eigen::VectorXd& lo,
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
::testing::AssertionResult matchesBruteForce(const BruteForce& ref, const AllocationResult& res,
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

// ------------------------------------------------------------------ tests

/// Many random platforms (n = 4..7), poses and wrenches, four kinds of box:
/// the allocator's limits with finite or infinite T_max, and per-call
/// bounds (finite; or some upper = inf and some cables fixed). Wrenches are
/// reachable by construction (S T0, T0 in the box) or random (F up to 60 N,
/// M up to 6 N m: often unreachable). Exact, cold Ipopt and seeded Ipopt
/// are each held to the brute force.
TEST(PlatformAllocation, BothAllocatorsMatchBruteForceOnRandomPlatforms) {
  std::mt19937 rng(303);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double worst_exact = 0, worst_cold = 0, worst_seeded = 0;
  int reachable = 0, unreachable = 0;
  for (int n = 4; n <= 7; ++n) {
    const int cases = scaledCases(n <= 5 ? 60 : 24);
    for (int c = 0; c < cases; ++c) {
      const int box = c % 4;  // 0: limits, T_max finite; 1: limits, T_max inf; 2, 3: per call
      TensionLimits limits{1.0 + 4 * unit(rng), kInf};
      if (box == 0) limits.max_N = limits.min_N + 40 + 200 * unit(rng);
      Eigen::VectorXd lo = Eigen::VectorXd::Constant(n, limits.min_N);
      Eigen::VectorXd hi = Eigen::VectorXd::Constant(n, limits.max_N);
      if (box >= 2) {
        for (int i = 0; i < n; ++i) {
          lo[i] = 10 * unit(rng);
          hi[i] = box == 3 && unit(rng) < 0.4 ? kInf : lo[i] + 20 + 200 * unit(rng);
          if (box == 3 && unit(rng) < 0.1) hi[i] = lo[i];  // fixed cable
        }
      }
      const Platform platform = randomPlatform(n, rng);
      const Vec2 X(1.2 * (unit(rng) - 0.5), 0.9 * (unit(rng) - 0.5));
      const StructureMatrix3 S = platformStructure(platform, X, unit(rng) - 0.5);
      Vec3 W;
      if (c % 3 == 0) {
        Eigen::VectorXd T0(n);
        for (int i = 0; i < n; ++i) T0[i] = std::min(hi[i], lo[i] + 100 * unit(rng));
        W = S * T0;
      } else {
        const double angle = 2 * kPi * unit(rng);
        W << 60 * unit(rng) * Vec2(std::cos(angle), std::sin(angle)), 12 * (unit(rng) - 0.5);
      }
      const BruteForce ref = bruteForce(S, W, lo, hi);
      ASSERT_GT(ref.accepted, 0) << describe3(S, W, lo, hi);
      (ref.reachable ? reachable : unreachable) += 1;
      const std::string context = "n = " + std::to_string(n) + ", case " + std::to_string(c) + ", box " +
                                  std::to_string(box) + "\n" + describe3(S, W, lo, hi);
      IpoptSettings cold_settings, seeded_settings;
      cold_settings.seed_from_exact = false;
      seeded_settings.seed_from_exact = true;
      const auto ex = exact(limits);
      const auto cold = cddr::makeIpoptAllocator(limits, cold_settings);
      const auto seeded = cddr::makeIpoptAllocator(limits, seeded_settings);
      auto run = [&](const TensionAllocator& alloc) {
        return box >= 2 ? alloc.allocate(S, W, lo, hi) : alloc.allocate(S, W);
      };
      EXPECT_TRUE(matchesBruteForce(ref, run(*ex), S, W, lo, hi, false, ref.exactTolerance_N(), worst_exact))
          << "exact, " << context;
      EXPECT_TRUE(matchesBruteForce(ref, run(*cold), S, W, lo, hi, true, kIpoptVsExactTol_N, worst_cold))
          << "ipopt cold, " << context;
      EXPECT_TRUE(matchesBruteForce(ref, run(*seeded), S, W, lo, hi, true, kIpoptVsExactTol_N, worst_seeded))
          << "ipopt seeded, " << context;
    }
  }
  std::cout << "[ info     ] " << reachable << " reachable, " << unreachable
            << " unreachable wrenches; worst |T - T_brute|: exact " << worst_exact << " N (tolerance "
            << kBruteForceVsExactRelTol << " max(|T|, 1 N) + cond term), ipopt cold " << worst_cold << " N, seeded " << worst_seeded
            << " N (tolerance " << kIpoptVsExactTol_N << ")\n";
  // Both kinds must occur for the comparison to mean anything: more than 20
  // of each in the full run (109 and 59 there), scaled like the cases when
  // CDDR_TEST_CASES_SCALE shortens the run (the sanitizer build).
  const int eachKind = scaledCases(21);
  EXPECT_GE(reachable, eachKind);
  EXPECT_GE(unreachable, eachKind);
}


/// Relative difference max|a - b| / max(1 N, max|b|) of two tension vectors.
double relativeDifference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

/// All attachments at the platform's reference point: no cable has a moment
/// arm, the moment row of S is exactly zero and rank S = 2. A wrench
/// without moment is then the 2-row problem of the force rows (Optimal, the
/// same tensions); one with a moment is Infeasible, and since no tension
/// changes the moment, its closest feasible answer is still the 2-row answer
/// of the force rows, with the moment in the residual.
TEST(PlatformAllocation, ZeroMomentRowIsTheTwoRowProblem) {
  std::mt19937 rng(404);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int optimal = 0;
  for (int c = 0; c < scaledCases(120); ++c) {
    const int n = 3 + c % 5;
    Platform platform = randomPlatform(n, rng);
    for (Vec2& b : platform.attachments) b.setZero();
    const StructureMatrix3 S = platformStructure(platform, Vec2(0.8 * (unit(rng) - 0.5), 0.6 * (unit(rng) - 0.5)),
                                                 unit(rng));
    ASSERT_TRUE((S.row(2).array() == 0).all());
    const StructureMatrix S2 = S.topRows(2);
    const double angle = 2 * kPi * unit(rng);
    const Vec2 F = 50 * unit(rng) * Vec2(std::cos(angle), std::sin(angle));
    const double M = c % 2 == 0 ? 0.0 : 4 * (unit(rng) - 0.5);  // N m
    const Vec3 W(F.x(), F.y(), M);
    const TensionLimits limits{1.0, c % 3 == 0 ? kInf : 80.0};
    Eigen::VectorXd lo = Eigen::VectorXd::Constant(n, 2.0), hi = Eigen::VectorXd::Constant(n, 70.0);
    hi[0] = kInf;
    const std::string context = "case " + std::to_string(c) + "\n" + describe3(S, W, lo, hi);
    const std::unique_ptr<TensionAllocator> allocators[] = {exact(limits), ipopt(limits),
                                                            cddr::makeIpoptAllocator(limits)};
    for (int which = 0; which < 3; ++which) {
      const auto& alloc = allocators[which];
      const std::string who = which == 0 ? "exact" : (which == 1 ? "ipopt cold" : "ipopt seeded");
      for (const bool per_call : {false, true}) {
        const AllocationResult three = per_call ? alloc->allocate(S, W, lo, hi) : alloc->allocate(S, W);
        const AllocationResult two = per_call ? exact(limits)->allocate(S2, F, lo, hi) : exact(limits)->allocate(S2, F);
        if (two.status == AllocationStatus::Optimal && M == 0) ++optimal;
        EXPECT_NE(three.status, AllocationStatus::SolverFailed) << who << ", per call " << per_call << "\n" << context;
        const AllocationStatus expected = M == 0 ? two.status : AllocationStatus::Infeasible;
        if (alloc->name() == "ipopt" && expected == AllocationStatus::Infeasible) {
          EXPECT_NE(three.status, AllocationStatus::Optimal) << who << context;
        } else {
          EXPECT_EQ(three.status, expected) << who << ", per call " << per_call << "\n" << context;
        }
        const double tol = alloc->name() == "exact" ? kRankTwoRelTol : kIpoptVsExactTol_N;
        const double diff = alloc->name() == "exact" ? relativeDifference(three.tensions_N, two.tensions_N)
                                                     : (three.tensions_N - two.tensions_N).cwiseAbs().maxCoeff();
        EXPECT_LE(diff, tol) << who << ", per call " << per_call << ": expected (2-row) " << vec(two.tensions_N)
                             << ", found " << vec(three.tensions_N) << ", tolerance " << tol << "\n" << context;
        if (alloc->name() == "exact") {
          EXPECT_NEAR(three.wrench_residual_N, std::hypot(two.wrench_residual_N, M), kExactResidualTol_N)
              << context;
        }
      }
    }
  }
  EXPECT_GT(optimal, scaledCases(120) / 4) << "too few reachable force-row problems to test anything";
}

/// Rank 2 in a general direction: a zero-moment-row S turned by a random
/// rotation Q of R^3 (S' = Q S, W' = Q W) has the same lexicographic answer
/// (||S' T - W'|| = ||S T - W||), found through the eigenbasis of S S^T.
TEST(PlatformAllocation, RotatedRankTwoMatchesTheUnrotatedProblem) {
  std::mt19937 rng(505);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto ex = exact(TensionLimits{1.0, 90.0});
  int optimal = 0;
  for (int c = 0; c < scaledCases(80); ++c) {
    const int n = 3 + c % 5;
    Platform platform = randomPlatform(n, rng);
    for (Vec2& b : platform.attachments) b.setZero();
    const StructureMatrix3 S = platformStructure(platform, Vec2(0.8 * (unit(rng) - 0.5), 0.6 * (unit(rng) - 0.5)), 0.0);
    const Eigen::Matrix3d Q =
        Eigen::Quaterniond(Eigen::Vector4d(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5).normalized())
            .toRotationMatrix();
    const double angle = 2 * kPi * unit(rng);
    const Vec3 W(40 * unit(rng) * std::cos(angle), 40 * unit(rng) * std::sin(angle), c % 2 == 0 ? 0.0 : 3.0);
    const StructureMatrix3 S_turned = Q * S;
    const Vec3 W_turned = Q * W;
    const auto plain = ex->allocate(S, W);
    const auto turned = ex->allocate(S_turned, W_turned);
    if (plain.status == AllocationStatus::Optimal) ++optimal;
    EXPECT_EQ(turned.status, plain.status) << "case " << c << "\n" << describe3(S_turned, W_turned, {}, {});
    const double diff = relativeDifference(turned.tensions_N, plain.tensions_N);
    EXPECT_LE(diff, kRotatedRelTol) << "case " << c << ": expected " << vec(plain.tensions_N) << ", found "
                                    << vec(turned.tensions_N) << ", tolerance " << kRotatedRelTol;
    EXPECT_NEAR(turned.wrench_residual_N, plain.wrench_residual_N, kExactResidualTol_N);
  }
  EXPECT_GT(optimal, scaledCases(80) / 5);
}

/// Degenerate 3-row problems, each held to the brute force: collinear
/// cables (rank 1), two cables on the same line of action (duplicate
/// columns), a zero column, a fixed cable (lower == upper), three cables
/// (no redundancy: a unique T when S is invertible), and a box that is all
/// fixed cables. Wrenches reachable and not.
TEST(PlatformAllocation, DegenerateCasesMatchBruteForce) {
  struct Case {
    std::string what;
    StructureMatrix3 S;
    std::vector<Vec3> wrenches;
  };
  std::vector<Case> cases;
  {
    StructureMatrix3 S(3, 4);  // all along x, no moment arm: rank 1
    S << -1, 1, 1, -1, 0, 0, 0, 0, 0, 0, 0, 0;
    cases.push_back({"collinear (rank 1)", S, {Vec3(5, 0, 0), Vec3(0, 1, 0), Vec3(3, 0, 2)}});
  }
  {
    StructureMatrix3 S(3, 4);  // x cables with moment arms: rank 2, no y force
    S << -1, 1, -1, 1, 0, 0, 0, 0, 0.1, -0.1, -0.1, 0.1;
    cases.push_back({"parallel cables (rank 2)", S, {Vec3(2, 0, 0.5), Vec3(0, 3, 0), Vec3(-4, 0, -1)}});
  }
  std::mt19937 rng(606);
  const Platform square{{Vec2(-1, -0.75), Vec2(1, -0.75), Vec2(1, 0.75), Vec2(-1, 0.75)},
                        {Vec2(-0.1, -0.05), Vec2(0.1, -0.05), Vec2(0.1, 0.05), Vec2(-0.1, 0.05)}};
  {
    StructureMatrix3 S = platformStructure(square, Vec2(0.1, 0.05), 0.1);
    StructureMatrix3 S5(3, 5);
    S5 << S, S.col(1);  // cable 4 doubles cable 1
    cases.push_back({"duplicate column", S5, {Vec3(5, 20, 0.3), Vec3(-30, 5, -1), Vec3(0, -40, 0)}});
    StructureMatrix3 S0(3, 5);
    S0 << S, Vec3::Zero();  // a slack or degenerate cable
    cases.push_back({"zero column", S0, {Vec3(5, 20, 0.3), Vec3(0, 0, 8)}});
    cases.push_back({"three cables", S.leftCols(3), {Vec3(5, 20, 0.3), Vec3(-10, 10, 0), Vec3(0, -40, 0)}});
  }
  const TensionLimits limits{1.0, 60.0};
  const auto ex = exact(limits);
  const auto cold = ipopt(limits);
  double worst = 0, worst_ipopt = 0;
  for (const Case& k : cases) {
    const int n = static_cast<int>(k.S.cols());
    for (int box = 0; box < 3; ++box) {
      Eigen::VectorXd lo = Eigen::VectorXd::Constant(n, 1.0), hi = Eigen::VectorXd::Constant(n, 60.0);
      if (box == 1) hi.setConstant(kInf);
      if (box == 2) lo[0] = hi[0] = 6.0;  // cable 0 fixed
      for (const Vec3& W : k.wrenches) {
        const BruteForce ref = bruteForce(k.S, W, lo, hi);
        const std::string context = k.what + ", box " + std::to_string(box) + "\n" + describe3(k.S, W, lo, hi);
        const auto a = box == 0 ? ex->allocate(k.S, W) : ex->allocate(k.S, W, lo, hi);
        EXPECT_TRUE(matchesBruteForce(ref, a, k.S, W, lo, hi, false, ref.exactTolerance_N(), worst))
            << "exact, " << context;
        const auto b = box == 0 ? cold->allocate(k.S, W) : cold->allocate(k.S, W, lo, hi);
        EXPECT_TRUE(matchesBruteForce(ref, b, k.S, W, lo, hi, true, kIpoptVsExactTol_N, worst_ipopt) ||
                    b.status == AllocationStatus::SolverFailed)
            << "ipopt cold, " << context;
      }
    }
  }
  // Every cable fixed: T is the box, Optimal iff S T = W.
  const StructureMatrix3 S = platformStructure(square, Vec2::Zero(), 0.0);
  const Eigen::VectorXd fixed = Eigen::VectorXd::Constant(4, 10.0);
  const auto all_fixed = ex->allocate(S, S * fixed, fixed, fixed);
  EXPECT_EQ(all_fixed.status, AllocationStatus::Optimal);
  EXPECT_EQ(all_fixed.tensions_N, fixed);
  EXPECT_EQ(ex->allocate(S, S * fixed + Vec3(1, 0, 0), fixed, fixed).status, AllocationStatus::Infeasible);
  std::cout << "[ info     ] worst |T - T_brute| on degenerate cases: exact " << worst << " N, ipopt cold "
            << worst_ipopt << " N\n";
}

TEST(PlatformAllocation, NonFiniteInputFailsCleanly) {
  const TensionLimits limits{1.0, kInf};
  const Platform square{{Vec2(-1, -0.75), Vec2(1, -0.75), Vec2(1, 0.75), Vec2(-1, 0.75)},
                        {Vec2(-0.1, -0.05), Vec2(0.1, -0.05), Vec2(0.1, 0.05), Vec2(-0.1, 0.05)}};
  const StructureMatrix3 good = platformStructure(square, Vec2::Zero(), 0.0);
  StructureMatrix3 bad = good;
  bad(2, 1) = std::numeric_limits<double>::quiet_NaN();  // e.g. an attachment exactly on its anchor
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(4, 3.0), hi = Eigen::VectorXd::Constant(4, kInf);
  for (const auto& alloc : {exact(limits), ipopt(limits), cddr::makeIpoptAllocator(limits)}) {
    for (const auto& [S, W] : {std::pair{bad, Vec3(0, 10, 0)}, std::pair{good, Vec3(0, kInf, 0)},
                               std::pair{good, Vec3(0, 0, std::numeric_limits<double>::quiet_NaN())}}) {
      const auto res = alloc->allocate(S, W);
      EXPECT_EQ(res.status, AllocationStatus::SolverFailed) << alloc->name();
      ASSERT_EQ(res.tensions_N.size(), 4);
      EXPECT_TRUE((res.tensions_N.array() == limits.min_N).all()) << alloc->name() << vec(res.tensions_N);
      EXPECT_TRUE(std::isnan(res.wrench_residual_N)) << alloc->name();
      const auto boxed = alloc->allocate(S, W, lo, hi);
      EXPECT_EQ(boxed.status, AllocationStatus::SolverFailed) << alloc->name();
      EXPECT_TRUE((boxed.tensions_N.array() == 3.0).all()) << alloc->name() << vec(boxed.tensions_N);
    }
    // Unusable bounds (upper below lower) and wrong sizes, as for 2 rows.
    Eigen::VectorXd inverted = hi;
    inverted[2] = 2.0;
    EXPECT_EQ(alloc->allocate(good, Vec3(0, 10, 0), lo, inverted).status, AllocationStatus::SolverFailed);
    EXPECT_THROW(alloc->allocate(good, Vec3(0, 10, 0), Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(3)),
                 std::invalid_argument);
  }
}

/// The benchmark's paths (4- and 8-cable platforms, tests/allocator_platforms.hpp):
/// exact Optimal, Ipopt seeded and cold Optimal and agreeing with it. The
/// seeded start should be confirmed at the seed (iteration 0) as for 2 rows;
/// how often it is, is printed, not required (a count for information: the
/// 2-row requirement rests on the paper's cases).
TEST(PlatformAllocation, IpoptSeededAndColdAgreeWithExactAlongAPath) {
  const TensionLimits limits{1.0, 150.0};
  IpoptSettings cold_settings;
  cold_settings.seed_from_exact = false;
  for (const int n : {4, 8}) {
    const auto ex = exact(limits);
    const auto seeded = cddr::makeIpoptAllocator(limits);
    const auto cold = cddr::makeIpoptAllocator(limits, cold_settings);
    const auto path = cddr_test::platformPath(cddr_test::evenPlatform(n), scaledCases(120));
    int iterated = 0;
    double worst_seeded = 0, worst_cold = 0;
    for (size_t k = 0; k < path.size(); ++k) {
      const auto& p = path[k];
      const std::string context = "n = " + std::to_string(n) + ", pose " + std::to_string(k);
      const auto a = ex->allocate(p.S, p.W);
      ASSERT_EQ(a.status, AllocationStatus::Optimal) << context;
      ASSERT_LE(a.wrench_residual_N, kExactResidualTol_N) << context;
      for (const bool is_seeded : {true, false}) {
        const auto b = (is_seeded ? seeded : cold)->allocate(p.S, p.W);
        ASSERT_EQ(b.status, AllocationStatus::Optimal) << context << (is_seeded ? ", seeded" : ", cold");
        EXPECT_LE(b.wrench_residual_N, kIpoptResidualTol_N) << context;
        const double diff = (a.tensions_N - b.tensions_N).cwiseAbs().maxCoeff();
        EXPECT_LE(diff, kIpoptVsExactTol_N) << context << (is_seeded ? ", seeded" : ", cold") << ": exact "
                                            << vec(a.tensions_N) << ", ipopt " << vec(b.tensions_N);
        (is_seeded ? worst_seeded : worst_cold) = std::max(is_seeded ? worst_seeded : worst_cold, diff);
        if (is_seeded && b.iterations != 0) ++iterated;
      }
    }
    std::cout << "[ info     ] " << n << "-cable platform: " << iterated << " of " << path.size()
              << " seeded solves iterated; worst |T_ipopt - T_exact| seeded " << worst_seeded << " N, cold "
              << worst_cold << " N (tolerance " << kIpoptVsExactTol_N << " N)\n";
  }
}

// The 3-row problems of a platform: allocate(S, W, near) along a path, near
// = the previous pose's answer (as above) or the answer half the path away
// (a wrong active set, to be refused); every answer the exact optimum, to
// round-off when continued. And on a zero moment row (rank 2, S_F S_F^T
// singular): continued as the equivalent 2-row problem, whose answer it
// must be.
TEST(PlatformAllocation, IpoptContinuesANearbyActiveSetOnlyWhereItIsTheOptimum) {
  // T_max 40 N: every W of the path is reachable in [10, 40] N, and some
  // least-norm answers reach 40 N.
  const TensionLimits limits{1.0, 40.0};
  int at_max = 0;  // continued answers with a cable at T_max
  for (const int n : {4, 8}) {
    const auto ex = exact(limits);
    const auto ip = cddr::makeIpoptAllocator(limits);
    const auto path = cddr_test::platformPath(cddr_test::evenPlatform(n), 240);
    std::vector<AllocationResult> answers;
    for (const auto& p : path) answers.push_back(ip->allocate(p.S, p.W));
    for (const size_t offset : {size_t{1}, path.size() / 2}) {
      const NearCounts c = checkNearAnswers(*ex, *ip, path, answers, limits, offset);
      const int continued = c.continued, solved = c.solved;
      at_max += c.at_max;
      EXPECT_EQ(c.not_optimal, 0) << "every W of the path is reachable";
      std::cout << "[ info     ] " << n << "-cable platform path, near = pose k - " << offset << ": " << continued
                << " continued, " << solved << " solved\n";
      if (offset == 1) {
        EXPECT_GE(continued, 0.8 * path.size()) << "expected most of 240 neighbouring poses continued";
      } else {
        EXPECT_GE(solved, 1) << "a wrong active set was never refused";
      }
    }
    // Zero moment row: rank 2; continued as the 2-row problem (Q = the
    // force rows), whose exact answer it must be.
    TensionAllocator::StructureMatrix3 S = path[0].S;
    S.row(2).setZero();
    const Eigen::Vector3d W(path[0].W.x(), path[0].W.y(), 0.0);
    const auto flat = ip->allocate(S, W, ip->allocate(S, W));
    EXPECT_TRUE(flat.continued);
    const auto two = ex->allocate(StructureMatrix(S.topRows<2>()), Vec2(W.head<2>()));
    EXPECT_LE((flat.tensions_N - two.tensions_N).cwiseAbs().maxCoeff(), kContinuedVsExactTol_N)
        << "exact " << vec(two.tensions_N) << ", found " << vec(flat.tensions_N);
  }
  EXPECT_GE(at_max, 1) << "no continued answer had a cable at T_max";
}

/// Ipopt's applications are shared by the 2- and 3-row problems (the row
/// count is part of the structure key, allocator_ipopt.cpp). Whatever came
/// before, each answer must be the one a fresh allocator gives for that
/// problem alone, bit for bit: 2- and 3-row problems interleaved, with and
/// without per-call bounds, reachable and not, cold and seeded; and the
/// exact solver likewise.
TEST(PlatformAllocation, MixedRowCountsAnswerAsFreshAllocatorsBitForBit) {
  const TensionLimits limits{1.0, 60.0};
  std::mt19937 rng(707);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Platform platform = cddr_test::evenPlatform(4);
  struct Call {
    bool platform;
    bool boxed;
    StructureMatrix S2;
    StructureMatrix3 S3;
    Vec2 W2;
    Vec3 W3;
  };
  std::vector<Call> calls;
  for (int c = 0; c < scaledCases(24); ++c) {
    Call call{c % 3 != 0, c % 4 == 1, {}, {}, {}, {}};
    call.S2 = structureMatrix(paperTriangle(), Vec2(0.2 * (unit(rng) - 0.5), 0.2 * (unit(rng) - 0.5)));
    call.W2 = Vec2(60 * (unit(rng) - 0.5), 60 * (unit(rng) - 0.5));
    call.S3 = platformStructure(platform, Vec2(0.6 * (unit(rng) - 0.5), 0.4 * (unit(rng) - 0.5)), unit(rng) - 0.5);
    call.W3 = Vec3(40 * (unit(rng) - 0.5), 40 * (unit(rng) - 0.5), c % 5 == 0 ? 8.0 : 2 * (unit(rng) - 0.5));
    calls.push_back(call);
  }
  auto run = [&](const TensionAllocator& alloc, const Call& call) {
    const int n = call.platform ? 4 : 3;
    const Eigen::VectorXd lo = Eigen::VectorXd::Constant(n, 2.0), hi = Eigen::VectorXd::Constant(n, 45.0);
    if (call.platform) return call.boxed ? alloc.allocate(call.S3, call.W3, lo, hi) : alloc.allocate(call.S3, call.W3);
    return call.boxed ? alloc.allocate(call.S2, call.W2, lo, hi) : alloc.allocate(call.S2, call.W2);
  };
  using Maker = std::function<std::unique_ptr<TensionAllocator>()>;
  const Maker makers[] = {[&] { return exact(limits); }, [&] { return ipopt(limits); },
                          [&] { return cddr::makeIpoptAllocator(limits); }};
  for (const Maker& make : makers) {
    const auto reused = make();
    int count[3] = {0, 0, 0};
    for (size_t c = 0; c < calls.size(); ++c) {
      const auto a = run(*reused, calls[c]);
      const auto b = run(*make(), calls[c]);
      ++count[static_cast<int>(a.status)];
      const std::string context = reused->name() + ", call " + std::to_string(c) +
                                  (calls[c].platform ? " (3 rows)" : " (2 rows)");
      EXPECT_EQ(a.status, b.status) << context;
      EXPECT_EQ(a.iterations, b.iterations) << context;
      EXPECT_TRUE(a.tensions_N.size() == b.tensions_N.size() && (a.tensions_N.array() == b.tensions_N.array()).all())
          << context << ": reused " << vec(a.tensions_N) << ", fresh " << vec(b.tensions_N);
    }
    if (scaledCases(24) == 24) {
      EXPECT_GT(count[0], 0) << "no optimal call";
      EXPECT_GT(count[1], 0) << "no infeasible call";
    }
  }
}

/// Per-call bounds equal to the allocator's limits give the two-argument
/// result bit for bit, with 3 rows as with 2.
TEST(PlatformAllocation, PerCallBoundsEqualToTheLimitsGiveTheTwoArgumentResultBitForBit) {
  const TensionLimits limits{1.0, 80.0};
  std::mt19937 rng(808);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto ex = exact(limits);
  const auto ip = ipopt(limits);
  for (int c = 0; c < scaledCases(40); ++c) {
    const int n = 4 + c % 4;
    const StructureMatrix3 S = platformStructure(randomPlatform(n, rng), Vec2(0.6 * (unit(rng) - 0.5), 0.4 * (unit(rng) - 0.5)),
                                                 unit(rng) - 0.5);
    const Vec3 W(60 * (unit(rng) - 0.5), 60 * (unit(rng) - 0.5), 6 * (unit(rng) - 0.5));
    const Eigen::VectorXd lo = Eigen::VectorXd::Constant(n, 1.0), hi = Eigen::VectorXd::Constant(n, 80.0);
    for (const auto* alloc : {ex.get(), ip.get()}) {
      const auto a = alloc->allocate(S, W), b = alloc->allocate(S, W, lo, hi);
      EXPECT_EQ(a.status, b.status) << alloc->name() << ", case " << c;
      EXPECT_TRUE((a.tensions_N.array() == b.tensions_N.array()).all())
          << alloc->name() << ", case " << c << ": " << vec(a.tensions_N) << " vs " << vec(b.tensions_N);
    }
  }
}

/// 12 cables (a large platform robot) and 20 (beyond the fixed-capacity
/// storage of the Newton path: the heap-allocated instantiation), reachable
/// wrenches: exact Optimal with S T = W, and cold Ipopt (independent of it)
/// agrees.
TEST(PlatformAllocation, ManyCablesAgreeWithIpopt) {
  std::mt19937 rng(909);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const int n : {12, 20}) {
    const TensionLimits limits{1.0, n == 12 ? 100.0 : kInf};
    const auto ex = exact(limits);
    const auto ip = ipopt(limits);
    double worst = 0;
    for (int c = 0; c < scaledCases(30); ++c) {
      const StructureMatrix3 S = platformStructure(randomPlatform(n, rng), Vec2(0.6 * (unit(rng) - 0.5), 0.4 * (unit(rng) - 0.5)),
                                                   unit(rng) - 0.5);
      Eigen::VectorXd T0(n);
      for (int i = 0; i < n; ++i) T0[i] = 1.0 + 60 * unit(rng);
      const Vec3 W = S * T0;
      const auto a = ex->allocate(S, W);
      const auto b = ip->allocate(S, W);
      const std::string context = "n = " + std::to_string(n) + ", case " + std::to_string(c);
      ASSERT_EQ(a.status, AllocationStatus::Optimal) << context;
      EXPECT_LE(a.wrench_residual_N, kExactResidualTol_N) << context;
      ASSERT_EQ(b.status, AllocationStatus::Optimal) << context;
      const double diff = (a.tensions_N - b.tensions_N).cwiseAbs().maxCoeff();
      worst = std::max(worst, diff);
      EXPECT_LE(diff, kIpoptVsExactTol_N) << context << ": exact " << vec(a.tensions_N) << ", ipopt " << vec(b.tensions_N);
    }
    std::cout << "[ info     ] " << n << " cables: worst |T_ipopt - T_exact| = " << worst << " N (tolerance "
              << kIpoptVsExactTol_N << " N)\n";
  }
}
}  // namespace
