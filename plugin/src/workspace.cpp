#include "cddr/workspace.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cddr {

std::vector<Vec2> forceDirections(int count, double magnitude_N) {
  if (count < 1) throw std::invalid_argument("workspace: force count = " + std::to_string(count) + " must be >= 1");
  std::vector<Vec2> forces;
  for (int k = 0; k < count; ++k) {
    const double angle = 2.0 * M_PI * k / count;
    forces.emplace_back(magnitude_N * std::cos(angle), magnitude_N * std::sin(angle));
  }
  return forces;
}

namespace {
int countFeasible(const Robot& robot, const TensionAllocator& allocator, const Vec2& X,
                  const std::vector<Vec2>& forces, const Vec2& load) {
  const Mat2N S = robot.structureMatrix(X);
  int ok = 0;
  for (const Vec2& F : forces)
    if (allocator.allocate(S, F + load).status == AllocationStatus::Optimal) ++ok;
  return ok;
}
}  // namespace

Vec2 staticLoad(const Robot& robot) { return -robot.knownForce(); }

bool wrenchFeasible(const Robot& robot, const TensionAllocator& allocator, const Vec2& X,
                    const std::vector<Vec2>& forces_N, const Vec2& static_load_N) {
  return countFeasible(robot, allocator, X, forces_N, static_load_N) == static_cast<int>(forces_N.size());
}

WorkspaceGrid wrenchFeasibleWorkspace(const Robot& robot, const TensionAllocator& allocator,
                                      const WorkspaceGridParams& params) {
  if (params.nx < 2 || params.ny < 2)
    throw std::invalid_argument("workspace: grid " + std::to_string(params.nx) + " x " +
                                std::to_string(params.ny) + " needs at least 2 x 2 points");
  if (params.forces_N.empty()) throw std::invalid_argument("workspace: the force set is empty");
  WorkspaceGrid grid;
  grid.nx = params.nx;
  grid.ny = params.ny;
  const auto& A = robot.params().anchors_m;
  grid.min_m = grid.max_m = A[0];
  for (const Vec2& a : A) {
    grid.min_m = grid.min_m.cwiseMin(a);
    grid.max_m = grid.max_m.cwiseMax(a);
  }
  const Vec2 step((grid.max_m.x() - grid.min_m.x()) / (grid.nx - 1),
                  (grid.max_m.y() - grid.min_m.y()) / (grid.ny - 1));
  const int total = grid.nx * grid.ny;
  grid.points_m.resize(total);
  grid.inside.assign(total, 0);
  grid.feasible.assign(total, 0);
  grid.forces_feasible.assign(total, 0);
  const int nf = static_cast<int>(params.forces_N.size());
  for (int j = 0; j < grid.ny; ++j) {
    for (int i = 0; i < grid.nx; ++i) {
      const int k = grid.index(i, j);
      const Vec2 X = grid.min_m + Vec2(i * step.x(), j * step.y());
      grid.points_m[k] = X;
      if (!robot.isInside(X, params.margin_m)) continue;
      grid.inside[k] = 1;
      ++grid.num_inside;
      grid.forces_feasible[k] = countFeasible(robot, allocator, X, params.forces_N, params.static_load_N);
      if (grid.forces_feasible[k] == nf) {
        grid.feasible[k] = 1;
        ++grid.num_feasible;
      }
    }
  }
  return grid;
}

}  // namespace cddr
