// workspace_summary.json, the output contract of `cddr workspace` (beside
// DIR/workspace*.csv): the map's request and figures, written by the
// program and read by the renderer, which draws the maps from it.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace cddr::runfiles {

inline const std::string kWorkspaceSummary = "workspace_summary.json";

struct WorkspaceFile {
  std::string scenario;                       ///< the scenario's name
  std::vector<std::array<double, 2>> anchors_m;  ///< the base polygon, A_i
  bool platform = false;                      ///< a platform's maps (wrenches {F; +-M}, orientation range)
  // ---- the request
  double force_N = 0;                         ///< |F| of each test force
  int directions = 0;                         ///< F at 2 pi k / directions
  int grid = 0;                               ///< points per axis
  double moment_Nm = 0, theta_deg = 0, theta_max_deg = 0, theta_step_deg = 0;  ///< a platform's
  int wrenches = 0, bisections = 0;           ///< a platform's test set size, the range's refinement
  std::array<double, 3> static_load{};        ///< the load always held: -m g - F_ext (and 0 moment), N
  /// The motor torque limit the maps honour, N m (+inf: none), and the
  /// tension it leaves each cable at rest, tau_max / r_i (N; empty: none).
  double tau_max_Nm = std::numeric_limits<double>::infinity();
  std::vector<double> torque_ceilings_N;
  /// The scenario's reference path, sampled (m; drawn over the maps).
  std::vector<std::array<double, 2>> path_m;
  /// One map: the point mass's one (tensions "bounded"), or a platform's
  /// "bounded" (the scenario's limits) and "unbounded" (T >= T_min).
  struct Map {
    std::string tensions;                     ///< "bounded" or "unbounded"
    double min_tension_N = 0;
    double max_tension_N = std::numeric_limits<double>::infinity();
    int inside = 0, pose_inside = 0, feasible = 0;
    double fraction = 0;                      ///< feasible / inside
    // A platform's orientation range.
    int range_defined = 0, range_at_max = 0;
    double range_mean_deg = 0, range_median_deg = 0, range_max_deg = 0;
    std::string csv;                          ///< its CSV, beside the summary
    /// No upper bound on any cable (T_max and tau_max infinite): the map is
    /// then wrench closure only (every force is feasible where the cables
    /// positively span the plane), whatever the force's size.
    bool closure_only = false;
  };
  std::vector<Map> maps;
};

std::string workspaceJson(const WorkspaceFile& w);
/// Throws std::runtime_error naming the file and the key.
WorkspaceFile loadWorkspace(const std::string& path);

}  // namespace cddr::runfiles
