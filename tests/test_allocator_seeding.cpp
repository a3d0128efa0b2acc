// Ipopt seeded from the exact optimum and continued along a path, reused
// solvers, and per-call, per-cable bounds.

#include "allocator_test_support.hpp"

namespace {

using namespace allocator_test;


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
// are the hard case (7 of these 720 problems): a seed whose barrier
// multiplier mu/gap exceeds tol in the dual infeasibility costs one
// iteration there. Exact iteration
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
