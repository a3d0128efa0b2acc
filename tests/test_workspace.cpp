// Wrench-feasible ("statics") workspace of the regular planar CDDRs of the
// companion paper (Williams and Gallina, 2001), decided by the exact allocator.
#include "cddr/workspace.hpp"

#include <gtest/gtest.h>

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
