// The point mass's allocators (2 rows): the exact solver against the KKT
// conditions, Ipopt against the exact solver, infeasible and degenerate
// wrenches, and the constructors' validation.

#include "allocator_test_support.hpp"

namespace {

using namespace allocator_test;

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
