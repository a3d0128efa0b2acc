// Wrench-feasible ("statics") workspace of the regular planar CDDRs of the
// companion paper (Williams and Gallina, 2001), decided by the exact allocator.
#include "cddr/workspace.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace cddr {
namespace {

Robot regular(int n, double side) {
  RobotParams p;
  p.anchors_m = regularPolygonAnchors(n, side);
  p.pulleys.assign(n, Pulley{0.05, 0.0008, 0.01});
  return Robot(p);
}

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Workspace, WholeBasePolygonIsInTheStaticsWorkspaceWithUnboundedTensions) {
  // Companion paper's claim: with T_max = inf every point strictly inside a
  // regular base polygon can resist any force. Checked on a 61 x 61 grid for
  // 8 directions of 10 N and of 1e4 N, for the paper's triangle (L_B = 1 m)
  // and square (L_B = 0.658 m). Margin 1e-6 m from the edges: on an edge the
  // cables are collinear and the outward force is not producible.
  for (auto [n, side] : {std::pair{3, 1.0}, std::pair{4, 0.658}}) {
    const Robot robot = regular(n, side);
    auto alloc = makeExactAllocator(TensionLimits{1.0, kInf});
    for (double F : {10.0, 1e4}) {
      WorkspaceGridParams gp;
      gp.nx = gp.ny = 61;
      gp.margin_m = 1e-6;
      gp.forces_N = forceDirections(8, F);
      const WorkspaceGrid g = wrenchFeasibleWorkspace(robot, *alloc, gp);
      std::printf("[ metrics  ] n = %d, F = %g N, T_max = inf: %d / %d inside points feasible\n", n, F,
                  g.num_feasible, g.num_inside);
      EXPECT_GT(g.num_inside, 500);
      EXPECT_EQ(g.num_feasible, g.num_inside);
    }
    // Just outside an edge no cable can pull outwards.
    const auto& A = robot.params().anchors_m;
    const Vec2 mid = 0.5 * (A[0] + A[1]);
    const Vec2 outward = (mid - Vec2::Zero()).normalized();
    EXPECT_FALSE(wrenchFeasible(robot, *alloc, mid + 1e-3 * outward, {10.0 * outward}));
  }
}

TEST(Workspace, FiniteTmaxShrinksTheFeasibleRegion) {
  // With T_max finite the region shrinks towards the centre and grows
  // monotonically with T_max (the tension box only gets larger); the
  // centroid stays feasible (there |F| = 10 N needs at most ~2 |F| / 1.5 + 1 N
  // ~ 14.3 N in a triangle, so T_max = 20 N suffices) and points near a
  // vertex do not.
  const Robot robot = regular(3, 1.0);
  WorkspaceGridParams gp;
  gp.nx = gp.ny = 61;
  gp.margin_m = 1e-6;
  gp.forces_N = forceDirections(8, 10.0);
  double previous = -1;
  for (double tmax : {20.0, 40.0, 80.0, 160.0, 1e6}) {
    auto alloc = makeExactAllocator(TensionLimits{1.0, tmax});
    const WorkspaceGrid g = wrenchFeasibleWorkspace(robot, *alloc, gp);
    std::printf("[ metrics  ] n = 3, F = 10 N, T_max = %g N: feasible fraction %.4f (%d / %d)\n", tmax,
                g.feasibleFraction(), g.num_feasible, g.num_inside);
    EXPECT_GE(g.feasibleFraction(), previous);
    if (tmax < 1e5) {
      EXPECT_LT(g.feasibleFraction(), 1.0);
    }
    previous = g.feasibleFraction();
    EXPECT_TRUE(wrenchFeasible(robot, *alloc, Vec2::Zero(), gp.forces_N));
    // Every feasible grid point has all 8 forces feasible.
    for (size_t k = 0; k < g.points_m.size(); ++k)
      if (g.feasible[k]) {
        ASSERT_EQ(g.forces_feasible[k], 8);
      }
  }
  auto tight = makeExactAllocator(TensionLimits{1.0, 20.0});
  const Vec2 nearVertex = 0.95 * robot.params().anchors_m[0];
  EXPECT_FALSE(wrenchFeasible(robot, *tight, nearVertex, gp.forces_N));
}

/// Independent statics for a 3-cable robot: S T = W has the solutions
/// T = S^+ W + lambda n with n spanning the null space of S (all components
/// of one sign inside the triangle). W is feasible when some lambda puts every
/// T_i in [T_min, T_max]: an interval intersection, no allocator involved.
bool threeCableStaticsFeasible(const Robot& robot, const Vec2& X, const Vec2& W, double Tmin, double Tmax) {
  const Mat2N S = robot.structureMatrix(robot.pose(X));
  const VecN Tp = S.transpose() * (S * S.transpose()).inverse() * W;
  const Eigen::Vector3d n = Eigen::Vector3d(S.col(0).x(), S.col(1).x(), S.col(2).x())
                                .cross(Eigen::Vector3d(S.col(0).y(), S.col(1).y(), S.col(2).y()));
  double lo = -kInf, hi = kInf;
  for (int i = 0; i < 3; ++i) {
    const double a = (Tmin - Tp[i]) / n[i], b = (Tmax - Tp[i]) / n[i];
    lo = std::max(lo, std::min(a, b));
    hi = std::min(hi, std::max(a, b));
  }
  return lo <= hi;
}

TEST(Workspace, TheWeightShrinksTheWorkspaceOfAVerticalRobot) {
  // A vertical triangle (g = -9.81 m/s^2 along y), 10 N in 8 directions on
  // top of the weight, T in [1, 60] N. A heavier mass needs more tension
  // everywhere, so the feasible region shrinks; at a few points the verdict
  // is the independent statics one (threeCableStaticsFeasible).
  const auto alloc = makeExactAllocator(TensionLimits{1.0, 60.0});
  double previous = 2.0;
  int infeasibleChecks = 0, checks = 0;
  for (double mass : {0.0, 2.0, 4.0}) {
    RobotParams p;
    p.anchors_m = regularPolygonAnchors(3, 1.0);
    p.pulleys.assign(3, Pulley{0.05, 0.0008, 0.01});
    p.mass_kg = mass > 0 ? mass : 1.0;
    p.gravity_mps2 = mass > 0 ? Vec2(0, -9.81) : Vec2::Zero();
    const Robot robot(p);
    WorkspaceGridParams gp;
    gp.nx = gp.ny = 41;
    gp.forces_N = forceDirections(8, 10.0);
    gp.static_load_N = staticLoad(robot);
    EXPECT_EQ(gp.static_load_N, Vec2(0, mass > 0 ? 9.81 * mass : 0.0));
    const WorkspaceGrid g = wrenchFeasibleWorkspace(robot, *alloc, gp);
    std::printf("[ metrics  ] m g = %.2f N: %.1f %% of the triangle feasible\n", 9.81 * mass,
                100 * g.feasibleFraction());
    EXPECT_LT(g.feasibleFraction(), previous) << "mass " << mass << " kg";
    previous = g.feasibleFraction();
    for (const Vec2& X : {Vec2(0, 0), Vec2(0.1, -0.1), Vec2(0, 0.45), Vec2(-0.38, -0.22), Vec2(0, -0.27), Vec2(0.3, -0.25)}) {
      bool expected = true;
      for (const Vec2& F : gp.forces_N)
        expected = expected && threeCableStaticsFeasible(robot, X, F + gp.static_load_N, 1.0, 60.0);
      EXPECT_EQ(wrenchFeasible(robot, *alloc, X, gp.forces_N, gp.static_load_N), expected)
          << "mass " << mass << " kg at X = " << X.transpose();
      ++checks;
      if (!expected) ++infeasibleChecks;
    }
  }
  EXPECT_LT(previous, 0.9) << "premise: the heaviest mass must leave part of the triangle";
  EXPECT_GT(infeasibleChecks, 0) << "premise: some checked points must be infeasible";
  EXPECT_LT(infeasibleChecks, checks) << "premise: some checked points must be feasible";
}

TEST(Workspace, RejectsBadGrids) {
  const Robot robot = regular(3, 1.0);
  auto alloc = makeExactAllocator(TensionLimits{});
  WorkspaceGridParams gp;
  EXPECT_THROW(wrenchFeasibleWorkspace(robot, *alloc, gp), std::invalid_argument);  // no forces
  gp.forces_N = forceDirections(4, 1.0);
  gp.nx = 1;
  EXPECT_THROW(wrenchFeasibleWorkspace(robot, *alloc, gp), std::invalid_argument);
}


// ------------------------------------------------------------ rigid platform

/// A 0.3 m x 0.2 m platform (mass 2 kg, I_G = 0.05 kg m^2) in a 2 m x 1.5 m
/// frame: 4 cables in the parallel pattern (each frame corner to the near
/// corner of the platform, scenarios/platform/rectangle_parallel.yaml) or
/// crossed (to the far corner); or 8 cables, two from each frame corner to
/// the middles of the platform's two edges on that side. Horizontal unless
/// `gravity`.
constexpr double kFrameW = 1.0, kFrameH = 0.75, kPlatW = 0.15, kPlatH = 0.1;
enum class Pattern { Parallel, Crossed, EightCables };
Robot rectangle(Pattern pattern, bool gravity = false) {
  RobotParams p;
  const double W = kFrameW, H = kFrameH, w = kPlatW, h = kPlatH;
  std::vector<Vec2> attachments;
  switch (pattern) {
    case Pattern::Parallel:
      p.anchors_m = {{-W, -H}, {W, -H}, {W, H}, {-W, H}};
      attachments = {{-w, -h}, {w, -h}, {w, h}, {-w, h}};
      break;
    case Pattern::Crossed:
      p.anchors_m = {{-W, -H}, {W, -H}, {W, H}, {-W, H}};
      attachments = {{w, h}, {-w, h}, {-w, -h}, {w, -h}};
      break;
    case Pattern::EightCables:
      p.anchors_m = {{-W, -H + 0.01}, {-W + 0.01, -H}, {W - 0.01, -H}, {W, -H + 0.01},
                     {W, H - 0.01},   {W - 0.01, H},   {-W + 0.01, H}, {-W, H - 0.01}};
      attachments = {{-w, 0}, {0, -h}, {0, -h}, {w, 0}, {w, 0}, {0, h}, {0, h}, {-w, 0}};
      break;
  }
  p.platform = PlatformParams{0.05, attachments};
  p.pulleys.assign(p.anchors_m.size(), Pulley{0.05, 0.0008, 0.01});
  p.mass_kg = 2.0;
  if (gravity) p.gravity_mps2 = Vec2(0, -9.81);
  return Robot(p);
}
const char* name(Pattern p) {
  return p == Pattern::Parallel ? "parallel" : p == Pattern::Crossed ? "crossed" : "8 cables";
}

/// The 3 x n structure matrix built here from the geometry alone (not
/// Robot::structureMatrix): column i is the unit pull d_i from the
/// attachment P_i = X + R(theta) b_i towards the anchor A_i and its moment
/// (R b_i) x d_i about X.
Eigen::Matrix<double, 3, Eigen::Dynamic> structureByHand(const Robot& robot, const Vec2& X, double theta) {
  const auto& A = robot.params().anchors_m;
  const auto& b = robot.params().platform->attachments_m;
  Eigen::Matrix<double, 3, Eigen::Dynamic> S(3, A.size());
  for (size_t i = 0; i < A.size(); ++i) {
    const Vec2 Rb = Eigen::Rotation2Dd(theta) * b[i];
    const Vec2 d = (A[i] - X - Rb).normalized();
    S.col(i) << d, Rb.x() * d.y() - Rb.y() * d.x();
  }
  return S;
}

/// Wrench closure, criterion 1 (any n): the columns s_i of S positively span
/// R^3 iff rank S = 3 and no c != 0 has c . s_i <= 0 for every i. The cone
/// C = {c : c . s_i <= 0 for all i} is polyhedral; if C != {0} and rank S = 3,
/// C contains no line (a line would be orthogonal to every s_i), so it is
/// generated by its extreme rays, and an extreme ray of a cone in R^3 lies on
/// two linearly independent planes c . s_i = 0, c . s_j = 0: c = +-(s_i x s_j).
/// Hence closure iff rank 3 and, for every pair with s_i x s_j != 0 and both
/// signs, max_k c . s_k > 0 over the other k. Returns that smallest max
/// (with c and every s_k normalised): > 0 closure, <= 0 not; its size is the
/// distance from the boundary of the closure set. -1 when rank S < 3.
double closureMarginByPairs(const Eigen::Matrix<double, 3, Eigen::Dynamic>& S) {
  const int n = static_cast<int>(S.cols());
  Eigen::Matrix<double, 3, Eigen::Dynamic> U = S;
  for (int k = 0; k < n; ++k) U.col(k).normalize();
  if (Eigen::JacobiSVD<Eigen::MatrixXd>(U).singularValues()(2) < 1e-9) return -1;
  double margin = kInf;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) {
      const Eigen::Vector3d c = U.col(i).cross(U.col(j));
      if (c.norm() < 1e-9) continue;  // parallel columns: no plane of their own
      for (double sign : {1.0, -1.0}) {
        double best = -kInf;
        for (int k = 0; k < n; ++k)
          if (k != i && k != j) best = std::max(best, sign * c.normalized().dot(U.col(k)));
        margin = std::min(margin, best);
      }
    }
  return margin;
}

/// Wrench closure, criterion 2 (n = 4 only): the null space of the 3 x 4 S
/// is spanned by the signed 3 x 3 minors, N_i = (-1)^i det(S without column
/// i) (Cramer; N = 0 iff rank S < 3). Closure iff every N_i has the same
/// strict sign (then T = lambda N > 0 balances, and any wrench W is S T for
/// T = S^+ W + lambda N with lambda large). Returns min_i sign N_i / max |N_i|
/// (> 0 closure; -1 for rank < 3).
double closureMarginByNullVector(const Eigen::Matrix<double, 3, Eigen::Dynamic>& S) {
  Eigen::Vector4d N;
  for (int i = 0; i < 4; ++i) {
    Eigen::Matrix3d minor;
    for (int c = 0, k = 0; c < 4; ++c)
      if (c != i) minor.col(k++) = S.col(c);
    N[i] = (i % 2 ? -1.0 : 1.0) * minor.determinant();
  }
  const double scale = N.cwiseAbs().maxCoeff();
  if (scale < 1e-12) return -1;
  const double s = N[0] > 0 ? 1.0 : -1.0;
  return (s * N).minCoeff() / scale;
}

TEST(PlatformWorkspace, UnboundedTensionsAreFeasibleExactlyWhereTheCablesPositivelySpanTheWrenches) {
  // With T in [T_min, inf) every wrench is feasible at a pose iff the
  // columns of S positively span R^3 (wrench closure). The map tests K
  // wrenches {F_k; +-M} (8 directions, so their hull holds the origin in its
  // interior) with no static load: if all K are feasible, they lie in the
  // cone of S, which then holds a set that positively spans R^3, so the cone
  // is R^3; the converse is the closure argument above. So the allocator's
  // verdict must be the closure verdict, computed here twice without any
  // allocator (closureMarginByPairs, closureMarginByNullVector for n = 4) on
  // an S built from the geometry. Poses within 1e-6 of the closure boundary
  // (relative margin) are skipped: there the needed tensions grow without
  // bound and round-off decides; they must be rare.
  constexpr double kBoundaryMargin = 1e-6;
  const auto unbounded = makeExactAllocator(TensionLimits{5.0, kInf});
  const auto wrenches = testWrenches(forceDirections(8, 10.0), 0.5);
  ASSERT_EQ(wrenches.size(), 16u);
  for (Pattern pattern : {Pattern::Parallel, Pattern::Crossed, Pattern::EightCables}) {
    const Robot robot = rectangle(pattern);
    int closure = 0, open = 0, skipped = 0, compared = 0;
    for (double x = -0.8; x <= 0.8 + 1e-9; x += 0.08)
      for (double y = -0.6; y <= 0.6 + 1e-9; y += 0.075)
        for (double theta_deg = -40; theta_deg <= 40; theta_deg += 2.5) {
          const Vec2 X(x, y);
          const double theta = theta_deg * M_PI / 180;
          if (!poseInside(robot, X, theta, 1e-6)) continue;
          const auto S = structureByHand(robot, X, theta);
          const double margin = closureMarginByPairs(S);
          if (robot.numCables() == 4) {
            const double byNull = closureMarginByNullVector(S);
            if (std::abs(byNull) > kBoundaryMargin && std::abs(margin) > kBoundaryMargin) {
              ASSERT_EQ(byNull > 0, margin > 0) << name(pattern) << " at X = " << X.transpose() << ", theta = "
                                                << theta_deg << " deg: null-vector margin " << byNull
                                                << ", pair margin " << margin;
            }
          }
          if (std::abs(margin) <= kBoundaryMargin) {
            ++skipped;
            continue;
          }
          const bool expected = margin > 0;
          const bool found = platformPoseFeasible(robot, *unbounded, X, theta, wrenches, Wrench::Zero());
          ++compared;
          (expected ? closure : open)++;
          ASSERT_EQ(found, expected) << name(pattern) << " at X = " << X.transpose() << ", theta = " << theta_deg
                                     << " deg: closure margin " << margin << " (expected "
                                     << (expected ? "feasible" : "infeasible") << ")";
        }
    std::printf("[ metrics  ] %s: %d poses compared, %d in wrench closure, %d not, %d skipped at the boundary\n",
                name(pattern), compared, closure, open, skipped);
    // Premises: both verdicts occur (the 4-cable patterns are in closure
    // at ~4 % of these poses, the 8-cable one at all but ~1 %).
    EXPECT_GT(closure, 50) << name(pattern) << ": premise, closure poses exist";
    EXPECT_GT(open, 50) << name(pattern) << ": premise, poses without closure exist";
    EXPECT_LT(skipped, compared / 100 + 1) << name(pattern) << ": boundary poses must be rare";
  }
}

TEST(PlatformWorkspace, TheUnboundedMapIsTheClosureMapAtEveryGridPoint) {
  // The same verdict through platformWorkspace (the grid code, not only the
  // pose function): on a 31 x 31 grid at theta = 2 deg, feasible must be
  // closure wherever the pose is inside and off the boundary. (At 10 deg
  // neither 4-cable pattern is in closure anywhere on the grid.)
  const auto unbounded = makeExactAllocator(TensionLimits{5.0, kInf});
  for (Pattern pattern : {Pattern::Parallel, Pattern::Crossed}) {
    const Robot robot = rectangle(pattern);
    PlatformWorkspaceParams p;
    p.nx = p.ny = 31;
    p.wrenches = testWrenches(forceDirections(8, 10.0), 0.5);
    p.theta_rad = 2 * M_PI / 180;
    p.orientation_range = false;
    const PlatformWorkspaceGrid g = platformWorkspace(robot, *unbounded, p);
    int agree = 0, feasible = 0;
    for (size_t k = 0; k < g.at_theta.points_m.size(); ++k) {
      if (!g.pose_inside[k]) {
        EXPECT_FALSE(g.at_theta.feasible[k]);
        continue;
      }
      const double margin = closureMarginByPairs(structureByHand(robot, g.at_theta.points_m[k], p.theta_rad));
      if (std::abs(margin) <= 1e-6) continue;
      EXPECT_EQ(bool(g.at_theta.feasible[k]), margin > 0)
          << name(pattern) << " at X = " << g.at_theta.points_m[k].transpose() << ": closure margin " << margin;
      ++agree;
      feasible += g.at_theta.feasible[k];
    }
    std::printf("[ metrics  ] %s at 2 deg: %d grid poses compared, %d feasible\n", name(pattern), agree, feasible);
    EXPECT_GT(agree, 300);
    EXPECT_GT(feasible, 0);
    EXPECT_LT(feasible, agree);
  }
}

/// The centre's moment arm of the parallel pattern at theta = 0: cable 1 from
/// b_1 = (-w, -h) towards A_1 = (-W, -H), h_1 = |b_1 x d_1|.
double centreMomentArm_m() {
  const Vec2 b(-kPlatW, -kPlatH), A(-kFrameW, -kFrameH);
  const Vec2 d = (A - b).normalized();
  return std::abs(b.x() * d.y() - b.y() * d.x());
}

TEST(PlatformWorkspace, TheMomentAtTheCentreOfTheParallelPatternIsTwiceTheArmTimesTheTensionSpan) {
  // At X = 0, theta = 0 of the symmetric parallel pattern opposite cables
  // pull along opposite directions (d_3 = -d_1, d_4 = -d_2), so zero force
  // needs T_1 = T_3 and T_2 = T_4 (d_1, d_2 independent); the arms are
  // +h, -h, +h, -h (mirror images), so the moment is M = 2 h (T_1 - T_2) and
  // the largest is M* = 2 h (T_max - T_min) = 1.285 N m for T in [5, 60] N.
  // A pure moment 0.1 % inside M* must be feasible and 0.1 % outside not,
  // for both signs (0.1 %: far above the allocator's round-off, 1e-12).
  const Robot robot = rectangle(Pattern::Parallel);
  const double Tmin = 5, Tmax = 60;
  const auto box = makeExactAllocator(TensionLimits{Tmin, Tmax});
  const double Mstar = 2 * centreMomentArm_m() * (Tmax - Tmin);
  std::printf("[ metrics  ] moment arm %.6f m, M* = %.6f N m\n", centreMomentArm_m(), Mstar);
  EXPECT_NEAR(Mstar, 1.28499, 1e-5);  // 2 * 0.0125 / hypot(0.85, 0.65) * 55 = 1.284991, by hand
  for (double sign : {1.0, -1.0}) {
    EXPECT_TRUE(platformPoseFeasible(robot, *box, Vec2::Zero(), 0.0, {Wrench(0, 0, sign * 0.999 * Mstar)},
                                     Wrench::Zero()))
        << "M = " << sign * 0.999 * Mstar << " N m, M* = " << Mstar;
    EXPECT_FALSE(platformPoseFeasible(robot, *box, Vec2::Zero(), 0.0, {Wrench(0, 0, sign * 1.001 * Mstar)},
                                      Wrench::Zero()))
        << "M = " << sign * 1.001 * Mstar << " N m, M* = " << Mstar;
  }
}

TEST(PlatformWorkspace, TheUnboundedOrientationRangeAtTheCentreIsWhereAMomentArmChangesSign) {
  // At X = 0 of either symmetric pattern the platform stays point-symmetric
  // as it turns, so cables 1 and 3 (2 and 4) pull along opposite lines and
  // T = (a, b, a, b) is the null space of the force rows; the moment rows
  // then ask a m_1 + b m_2 = 0 with a, b > 0: closure iff the arms m_1, m_2
  // have opposite strict signs. An arm is zero when its cable's line passes
  // through the centre, R(theta) b_i parallel to A_i: at
  // theta* = atan(H / W) - atan(h / w) = 36.870 - 33.690 = 3.180 deg (cable 1
  // for +theta, cable 2 for -theta, by the mirror). So with unbounded
  // tensions the orientation range at the centre is theta*, for both
  // patterns (crossed: R b_i antiparallel to A_i, the same angles), whatever
  // the test set (M > 0, so it positively spans R^3).
  // The search returns a theta it found feasible, so the range cannot pass
  // theta* (+ round-off, 1e-9 rad); it falls short by at most one bisection
  // interval, step / 2^bisections, plus the allocator's reach: close to
  // theta* the needed tensions grow like 1 / (theta* - theta) (measured: 5.5e4 N
  // at 1e-5 rad, 1.7e6 N at 1e-6 rad, where it stops with SolverFailed),
  // so a theta within kReach_rad = 1e-5 rad of theta* may be refused.
  const double thetaStar = std::atan(kFrameH / kFrameW) - std::atan(kPlatH / kPlatW);
  constexpr double kReach_rad = 1e-5, kRoundoff_rad = 1e-9;
  const auto unbounded = makeExactAllocator(TensionLimits{5.0, kInf});
  OrientationSearch search;
  search.step_rad = 1 * M_PI / 180;
  search.bisections = 10;
  const double below = search.step_rad / (1 << search.bisections) + kReach_rad;
  for (Pattern pattern : {Pattern::Parallel, Pattern::Crossed})
    for (double M : {0.0, 0.5, 5.0}) {
      const Robot robot = rectangle(pattern);
      const OrientationRange r = orientationRange(robot, *unbounded, Vec2::Zero(),
                                                  testWrenches(forceDirections(8, 10.0), M), Wrench::Zero(), search);
      ASSERT_TRUE(r.feasible_at_zero) << name(pattern);
      std::printf("[ metrics  ] %s, M = %g N m: range +%.6f / -%.6f deg, theta* = %.6f deg\n", name(pattern), M,
                  r.positive_rad * 180 / M_PI, r.negative_rad * 180 / M_PI, thetaStar * 180 / M_PI);
      for (double side : {r.positive_rad, r.negative_rad}) {
        EXPECT_GE(side, thetaStar - below) << name(pattern) << ", M = " << M << ": theta* = " << thetaStar;
        // M = 0: the test set is the forces alone, whose hull lies in the
        // plane M = 0, so closure is sufficient but not needed: a lower
        // bound only.
        if (M > 0) {
          EXPECT_LE(side, thetaStar + kRoundoff_rad) << name(pattern) << ", M = " << M;
        }
      }
    }
}

TEST(PlatformWorkspace, SymmetricRobotsGiveMirrorSymmetricMaps) {
  // The frame and platform are symmetric about both axes. Mirroring x maps
  // the pose (x, y, theta) to (-x, y, -theta) and the test set {F_k; +-M}
  // (8 directions, symmetric) onto itself, so feasible(x, y) at theta = 0 is
  // feasible(-x, y), and the range's positive side at (x, y) is the negative
  // side at (-x, y); likewise for y when the robot is horizontal. Vertical
  // (gravity along -y) keeps the x mirror only. Flags must match exactly and
  // the ranges to one bisection interval (step / 2^bisections: a theta
  // evaluated at the boundary may go either way by round-off). The grid is
  // odd and symmetric, so mirrored points are grid points (to 1e-15 m).
  for (Pattern pattern : {Pattern::Parallel, Pattern::Crossed})
    for (bool gravity : {false, true}) {
      const Robot robot = rectangle(pattern, gravity);
      const auto box = makeExactAllocator(TensionLimits{5.0, 60.0});
      PlatformWorkspaceParams p;
      p.nx = 21;
      p.ny = 17;
      p.wrenches = testWrenches(forceDirections(8, 5.0), 0.1);
      p.static_load = staticWrench(robot);
      p.search.theta_max_rad = 45 * M_PI / 180;
      p.search.step_rad = 1.5 * M_PI / 180;
      p.search.bisections = 6;
      const double tol = p.search.step_rad / (1 << p.search.bisections);
      const PlatformWorkspaceGrid g = platformWorkspace(robot, *box, p);
      const WorkspaceGrid& at = g.at_theta;
      int feasible = 0, ranges = 0;
      for (int j = 0; j < at.ny; ++j)
        for (int i = 0; i < at.nx; ++i) {
          const int k = at.index(i, j);
          const int mx = at.index(at.nx - 1 - i, j), my = at.index(i, at.ny - 1 - j);
          ASSERT_NEAR(at.points_m[mx].x(), -at.points_m[k].x(), 1e-15);
          feasible += at.feasible[k];
          ranges += g.range[k].feasible_at_zero;
          EXPECT_EQ(at.feasible[k], at.feasible[mx]) << name(pattern) << " x mirror at " << at.points_m[k].transpose();
          EXPECT_EQ(at.forces_feasible[k], at.forces_feasible[mx]) << name(pattern) << " at " << at.points_m[k].transpose();
          EXPECT_NEAR(g.range[k].positive_rad, g.range[mx].negative_rad, tol)
              << name(pattern) << (gravity ? " vertical" : " horizontal") << " x mirror at " << at.points_m[k].transpose();
          EXPECT_NEAR(g.range[k].negative_rad, g.range[mx].positive_rad, tol)
              << name(pattern) << " x mirror at " << at.points_m[k].transpose();
          if (!gravity) {
            EXPECT_EQ(at.feasible[k], at.feasible[my]) << name(pattern) << " y mirror at " << at.points_m[k].transpose();
            EXPECT_NEAR(g.range[k].positive_rad, g.range[my].negative_rad, tol)
                << name(pattern) << " y mirror at " << at.points_m[k].transpose();
          }
        }
      std::printf("[ metrics  ] %s %s: %d of %d inside feasible at 0, %d ranges\n", name(pattern),
                  gravity ? "vertical" : "horizontal", feasible, at.num_inside, ranges);
      EXPECT_GT(feasible, 0) << "premise: part of the map is feasible";
      EXPECT_LT(feasible, at.num_inside) << "premise: part of the map is not";
    }
}

TEST(PlatformWorkspace, ALargerTensionBoxNeverShrinksTheMaps) {
  // Every tension vector of [5, 30] N is in [5, 60] N and in [5, inf): the
  // feasible set and the orientation range can only grow with T_max, point
  // by point (to one bisection interval of the range).
  const Robot robot = rectangle(Pattern::Crossed, true);
  PlatformWorkspaceParams p;
  p.nx = p.ny = 15;
  p.wrenches = testWrenches(forceDirections(8, 5.0), 0.1);
  p.static_load = staticWrench(robot);
  p.search.step_rad = 2 * M_PI / 180;
  p.search.bisections = 5;
  const double tol = p.search.step_rad / (1 << p.search.bisections);
  std::vector<PlatformWorkspaceGrid> maps;
  for (double Tmax : {30.0, 60.0, kInf}) maps.push_back(platformWorkspace(robot, *makeExactAllocator({5.0, Tmax}), p));
  for (size_t m = 1; m < maps.size(); ++m) {
    EXPECT_GE(maps[m].at_theta.num_feasible, maps[m - 1].at_theta.num_feasible);
    for (size_t k = 0; k < maps[m].range.size(); ++k) {
      EXPECT_GE(maps[m].at_theta.feasible[k], maps[m - 1].at_theta.feasible[k]) << maps[m].at_theta.points_m[k].transpose();
      EXPECT_GE(maps[m].range[k].symmetric_rad(), maps[m - 1].range[k].symmetric_rad() - tol)
          << maps[m].at_theta.points_m[k].transpose();
    }
  }
  EXPECT_LT(maps[0].at_theta.num_feasible, maps[2].at_theta.num_feasible) << "premise: the box matters here";
}

TEST(PlatformWorkspace, RejectsBadRequests) {
  const Robot robot = rectangle(Pattern::Parallel);
  const auto alloc = makeExactAllocator(TensionLimits{5.0, 60.0});
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("(no exception)");
  };
  EXPECT_NE(message([] { testWrenches({}, 1.0); }).find("force set is empty"), std::string::npos);
  EXPECT_NE(message([] { testWrenches({Vec2(1, 0)}, -1.0); }).find("test moment = -1"), std::string::npos);
  EXPECT_NE(message([] { testWrenches({Vec2(1, 0)}, std::nan("")); }).find("test moment"), std::string::npos);
  const std::vector<Wrench> W = testWrenches({Vec2(1, 0)}, 0.1);
  OrientationSearch s;
  s.step_rad = 0;
  EXPECT_NE(message([&] { orientationRange(robot, *alloc, Vec2::Zero(), W, Wrench::Zero(), s); }).find("step = 0"),
            std::string::npos);
  s = OrientationSearch{};
  s.theta_max_rad = 4;
  EXPECT_NE(message([&] { orientationRange(robot, *alloc, Vec2::Zero(), W, Wrench::Zero(), s); }).find("theta_max"),
            std::string::npos);
  s = OrientationSearch{};
  s.bisections = -1;
  EXPECT_NE(message([&] { orientationRange(robot, *alloc, Vec2::Zero(), W, Wrench::Zero(), s); }).find("bisections"),
            std::string::npos);
  PlatformWorkspaceParams p;
  EXPECT_NE(message([&] { platformWorkspace(robot, *alloc, p); }).find("wrench set is empty"), std::string::npos);
  p.wrenches = W;
  p.nx = 1;
  EXPECT_NE(message([&] { platformWorkspace(robot, *alloc, p); }).find("grid 1 x 101"), std::string::npos);
  // A point mass has no moment row: the platform maps refuse it.
  p.nx = 5;
  try {
    platformWorkspace(regular(3, 1.0), *alloc, p);
    ADD_FAILURE() << "a point mass: expected std::logic_error";
  } catch (const std::invalid_argument& e) {
    ADD_FAILURE() << "a point mass: expected std::logic_error, not a bad argument: " << e.what();
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("platform"), std::string::npos) << e.what();
  }
}

TEST(PlatformWorkspace, TheTestWrenchesAreEachForceWithBothMoments) {
  const auto W = testWrenches(forceDirections(4, 2.0), 0.3);
  ASSERT_EQ(W.size(), 8u);
  for (int k = 0; k < 4; ++k) {
    EXPECT_NEAR(W[2 * k].head<2>().norm(), 2.0, 1e-15);
    EXPECT_EQ(W[2 * k].head<2>(), W[2 * k + 1].head<2>());
    EXPECT_EQ(W[2 * k].z(), 0.3);
    EXPECT_EQ(W[2 * k + 1].z(), -0.3);
  }
  EXPECT_EQ(testWrenches(forceDirections(4, 2.0), 0.0).size(), 4u);
  const Robot vertical = rectangle(Pattern::Parallel, true);
  EXPECT_EQ(staticWrench(vertical), Wrench(0, 2.0 * 9.81, 0));
}

}  // namespace
}  // namespace cddr
