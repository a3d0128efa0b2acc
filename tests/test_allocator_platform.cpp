// The rigid platform's allocation (3 rows): S is 3 x n, column i =
// (-u_i, (R b_i) x (-u_i)), W = (Fx, Fy, M) in N, N, N m. Both allocators
// are held to an independent brute force over active sets.

#include "allocator_platform_support.hpp"

namespace {

using namespace allocator_test;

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
