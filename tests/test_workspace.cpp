// Wrench-feasible ("statics") workspace of the regular planar CDDRs of the
// companion paper (Williams and Gallina, 2001), decided by the exact allocator.
#include "cddr/workspace.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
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
  const Mat2N S = robot.structureMatrix(X);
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

}  // namespace
}  // namespace cddr
