// Wrench-feasible workspace map of a scenario's robot (issue "Beyond the
// paper", companion paper's statics workspace): a grid over the base
// polygon, each point feasible when every force of the set, on top of the
// static load -m g - F_ext, can be produced with tensions in
// [allocator.min_tension, allocator.max_tension].
#pragma once

#include "scenario.hpp"

#include <string>

namespace cddr::runner {

struct WorkspaceRequest {
  double force_N = 10.0;  ///< magnitude of each force of the set, N (> 0)
  int directions = 8;     ///< forces at 2 pi k / directions from +x (>= 1)
  int grid = 101;         ///< grid points per axis over the anchors' bounding box (2..2001)
};

struct WorkspaceMapResult {
  int inside = 0;          ///< grid points strictly inside the base polygon
  int feasible = 0;        ///< of those, points where every force is feasible
  double fraction = 0;     ///< feasible / inside
  std::string csv_path;    ///< DIR/workspace.csv
};

/// Compute the map with the exact allocator and write DIR/workspace.csv
/// (x_m, y_m, inside, feasible, forces_feasible; row-major, x fastest).
/// Throws std::invalid_argument on a bad request (naming the option).
WorkspaceMapResult writeWorkspaceMap(const scenario::Scenario& s, const WorkspaceRequest& request,
                                     const std::string& dir);

}  // namespace cddr::runner
