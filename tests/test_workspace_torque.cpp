// The workspace under motor torque limits: each cable's tension at rest is
// bounded by tau_max / r_i (eq. 4 with beta_dot = beta_ddot = 0), applied
// through an allocator with per-cable ceilings (withTensionCeilings).
#include "cddr/workspace.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <memory>

namespace cddr {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A square robot of side 1 m with the pulley radii `r` (m), 3 kg under
/// gravity (a vertical robot: the weight is always held).
Robot verticalSquare(const std::vector<double>& r) {
  RobotParams p;
  p.anchors_m = regularPolygonAnchors(4, 1.0);
  for (double ri : r) p.pulleys.push_back(Pulley{ri, 0.0008, 0.01});
  p.mass_kg = 3.0;
  p.gravity_mps2 = Vec2(0, -9.81);
  return Robot(p);
}

TEST(TorqueCeilings, AreTauMaxOverEachRadius) {
  const Robot robot = verticalSquare({0.05, 0.04, 0.05, 0.025});
  const Eigen::VectorXd c = torqueTensionCeilings(robot, 2.0);
  const double expected[] = {40, 50, 40, 80};  // N = 2 N m / r_i
  ASSERT_EQ(c.size(), 4);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(c[i], expected[i], 1e-12) << "cable " << i + 1;
  EXPECT_TRUE(std::isinf(torqueTensionCeilings(robot, kInf)[0]));
  EXPECT_THROW(torqueTensionCeilings(robot, 0.0), std::invalid_argument);
  EXPECT_THROW(torqueTensionCeilings(robot, std::nan("")), std::invalid_argument);
}

TEST(TorqueCeilings, EqualCeilingsGiveTheMapOfTheSameTensionLimit) {
  // Equal radii: the ceilings tau_max / r are one number, so the map with
  // them and T_max = inf must be the map with T_max = tau_max / r, point for
  // point (the exact allocator answers both; no tolerance: a verdict).
  const Robot robot = verticalSquare({0.05, 0.05, 0.05, 0.05});
  WorkspaceGridParams p;
  p.nx = p.ny = 41;
  p.forces_N = forceDirections(8, 10.0);
  p.static_load_N = staticLoad(robot);
  const auto boxed = makeExactAllocator(TensionLimits{1.0, 30.0});
  const auto ceiled = withTensionCeilings(makeExactAllocator(TensionLimits{1.0, kInf}), torqueTensionCeilings(robot, 1.5));
  const WorkspaceGrid a = wrenchFeasibleWorkspace(robot, *boxed, p);
  const WorkspaceGrid b = wrenchFeasibleWorkspace(robot, *ceiled, p);
  ASSERT_GT(a.num_feasible, 0);
  ASSERT_LT(a.num_feasible, a.num_inside) << "premise: the 30 N limit must cut the map";
  EXPECT_EQ(a.feasible, b.feasible);
  EXPECT_EQ(a.num_feasible, b.num_feasible);
}

TEST(TorqueCeilings, ASmallerDrumHoldsMoreTensionAndTheMapGrowsOnItsSide) {
  // Cable 3 (anchor (0.5, 0.5)) on a drum of half the radius may pull twice
  // the tension under the same torque: no point feasible with equal drums
  // may become infeasible, and some must become feasible.
  const Robot equal = verticalSquare({0.05, 0.05, 0.05, 0.05});
  const Robot small3 = verticalSquare({0.05, 0.05, 0.025, 0.05});
  WorkspaceGridParams p;
  p.nx = p.ny = 41;
  p.forces_N = forceDirections(8, 10.0);
  p.static_load_N = staticLoad(equal);
  auto mapOf = [&](const Robot& r) {
    return wrenchFeasibleWorkspace(
        r, *withTensionCeilings(makeExactAllocator(TensionLimits{1.0, kInf}), torqueTensionCeilings(r, 1.5)), p);
  };
  const WorkspaceGrid a = mapOf(equal), b = mapOf(small3);
  int lost = 0, gained = 0;
  for (std::size_t k = 0; k < a.feasible.size(); ++k) {
    lost += a.feasible[k] && !b.feasible[k];
    gained += !a.feasible[k] && b.feasible[k];
  }
  EXPECT_EQ(lost, 0) << "a larger ceiling on one cable never removes a point";
  EXPECT_GT(gained, 0) << "expected the smaller drum to add points; equal drums: " << a.num_feasible
                       << ", smaller drum 3: " << b.num_feasible;
}

TEST(TorqueCeilings, ACeilingBelowTheMinimumTensionLeavesNothingFeasible) {
  const Robot robot = verticalSquare({0.05, 0.05, 0.05, 0.05});
  WorkspaceGridParams p;
  p.nx = p.ny = 21;
  p.forces_N = forceDirections(4, 1.0);
  // tau_max / r = 0.5 N below T_min = 1 N: no tension fits any cable.
  const auto a = withTensionCeilings(makeExactAllocator(TensionLimits{1.0, kInf}), torqueTensionCeilings(robot, 0.025));
  const WorkspaceGrid g = wrenchFeasibleWorkspace(robot, *a, p);
  EXPECT_GT(g.num_inside, 0);
  EXPECT_EQ(g.num_feasible, 0);
}

TEST(TorqueCeilings, AWrongCableCountIsRefusedByName) {
  const Robot robot = verticalSquare({0.05, 0.05, 0.05, 0.05});
  const auto a = withTensionCeilings(makeExactAllocator(TensionLimits{}), Eigen::VectorXd::Constant(3, 10.0));
  const Eigen::Matrix<double, 2, Eigen::Dynamic> S = robot.structureMatrix(robot.pose(Vec2::Zero())).topRows<2>();
  try {
    a->allocate(S, Eigen::Vector2d(0, 10));
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("4 cables, but 3 ceilings"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cddr
