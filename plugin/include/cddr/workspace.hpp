// Wrench-feasible workspace of a planar CDDR (companion paper, Williams and
// Gallina 2001: "statics workspace"): the set of positions X at which every
// force of a given set can be produced by the cables, S(X) T = F with
// T_min <= T_i <= T_max. Decided with a TensionAllocator (the exact one is
// exact: Optimal = feasible, Infeasible = not). Data only; writing images or
// tables is the runner's job.
#pragma once

#include "cddr/allocator.hpp"
#include "cddr/robot.hpp"

#include <vector>

namespace cddr {

/// `count` forces of magnitude `magnitude_N`, directions 2 pi k / count from +x
/// (count = 4: +-x, +-y; count = 8 adds the diagonals).
std::vector<Vec2> forceDirections(int count, double magnitude_N);

struct WorkspaceGridParams {
  int nx = 101;                ///< grid points along x (>= 2), over the anchors' bounding box
  int ny = 101;                ///< grid points along y (>= 2)
  double margin_m = 1e-9;      ///< points closer than this to an edge count as outside
  std::vector<Vec2> forces_N;  ///< the force set F that the cables must produce (N)
  /// The constant load the cables must hold on top of each force, N: for a
  /// robot with weight and an environment force, -m g - F_ext. Every test
  /// wrench is forces_N[k] + static_load_N.
  Vec2 static_load_N = Vec2::Zero();
};

struct WorkspaceGrid {
  Vec2 min_m = Vec2::Zero();   ///< lower-left grid point
  Vec2 max_m = Vec2::Zero();   ///< upper-right grid point
  int nx = 0, ny = 0;
  /// Row-major, index j * nx + i for x = min.x + i dx, y = min.y + j dy.
  std::vector<Vec2> points_m;
  std::vector<char> inside;        ///< strictly inside the anchor polygon (margin)
  std::vector<char> feasible;      ///< inside and every force Optimal
  std::vector<int> forces_feasible;///< how many of the forces are Optimal (0 outside)
  int num_inside = 0;
  int num_feasible = 0;
  /// num_feasible / num_inside (0 when no point is inside).
  double feasibleFraction() const { return num_inside > 0 ? double(num_feasible) / num_inside : 0.0; }
  int index(int i, int j) const { return j * nx + i; }
};

/// True when every force in `forces_N`, plus `static_load_N`, is produced at
/// X within the allocator's limits.
bool wrenchFeasible(const Robot& robot, const TensionAllocator& allocator, const Vec2& X,
                    const std::vector<Vec2>& forces_N, const Vec2& static_load_N = Vec2::Zero());

/// The static load of a robot: what the cables must add to hold its weight
/// and the environment's force, -(m g + F_ext) = -Robot::knownForce(), N.
Vec2 staticLoad(const Robot& robot);

/// Throws std::invalid_argument on nx, ny < 2 or an empty force set.
WorkspaceGrid wrenchFeasibleWorkspace(const Robot& robot, const TensionAllocator& allocator,
                                      const WorkspaceGridParams& params);

}  // namespace cddr
