// Wrench-feasible workspace map of a scenario's robot (issue "Beyond the
// paper", companion paper's statics workspace): a grid over the base
// polygon, each point feasible when every force of the set, on top of the
// static load -m g - F_ext, can be produced with tensions in
// [allocator.min_tension, allocator.max_tension].
//
// For a rigid platform (robot.platform with attachments off its centre;
// cddr/workspace.hpp, "rigid platform") the test set is the wrenches
// {F_k; +-M} and two maps are made, each twice: once with the scenario's
// tension limits [min_tension, max_tension] ("bounded") and once with
// T >= min_tension only ("unbounded", the wrench-closure workspace):
//   * the feasible region at one orientation theta (--theta), and
//   * the orientation range at each point: the largest r such that every
//     theta in [-r, r] is feasible, searched up to --theta-max in steps of
//     --theta-step and refined by bisection.
#pragma once

#include "workspace_file.hpp"

#include "scenario.hpp"

#include <optional>
#include <string>
#include <vector>

namespace cddr::runner {

/// Defaults of the platform options.
constexpr double kDefaultTestMoment_Nm = 0.2;
constexpr double kDefaultThetaMax_deg = 90.0;
constexpr double kDefaultThetaStep_deg = 1.0;
/// Halvings of the step that refine each side's boundary (1 / 128 of it).
constexpr int kOrientationBisections = 7;

struct WorkspaceRequest {
  double force_N = 10.0;  ///< magnitude of each force of the set, N (> 0)
  int directions = 8;     ///< forces at 2 pi k / directions from +x (>= 1)
  int grid = 101;         ///< grid points per axis over the anchors' bounding box (2..2001)
  // A platform's options; given for a point mass (or a platform whose
  // attachments all sit at its centre) they are refused. Unset: the default.
  std::optional<double> theta_deg;       ///< --theta: orientation of the feasible map, deg, in [-180, 180] (0)
  std::optional<double> moment_Nm;       ///< --moment: M of the test wrenches {F_k; +-M}, N m, >= 0 (0.2)
  std::optional<double> theta_max_deg;   ///< --theta-max: bound of the orientation search, deg, (0, 180] (90)
  std::optional<double> theta_step_deg;  ///< --theta-step: its grid step, deg, (0, theta-max] (1)
};

/// One platform map (at theta and the orientation range) for one tension case.
struct PlatformMapFigures {
  std::string tensions;       ///< "bounded" (the scenario's limits) or "unbounded" (T >= T_min)
  double min_tension_N = 0;
  double max_tension_N = 0;   ///< inf for "unbounded"
  int inside = 0;             ///< grid points with X inside the base polygon
  int pose_inside = 0;        ///< of those, the platform inside the frame at theta
  int feasible = 0;           ///< of those, every test wrench feasible at theta
  double fraction = 0;        ///< feasible / inside
  int range_defined = 0;      ///< inside points feasible at theta = 0 (their range is defined)
  double range_mean_deg = 0;  ///< mean of the symmetric range over those points, deg (0 if none)
  double range_median_deg = 0;
  double range_max_deg = 0;   ///< the largest symmetric range on the grid, deg
  int range_at_max = 0;       ///< points feasible over the whole search [-theta_max, theta_max]
  std::string csv_path;       ///< DIR/workspace_<tensions>.csv
};

struct WorkspaceMapResult {
  int inside = 0;          ///< grid points strictly inside the base polygon
  int feasible = 0;        ///< of those, points where every force is feasible
  double fraction = 0;     ///< feasible / inside
  std::string csv_path;    ///< DIR/workspace.csv
  std::string summary_path;  ///< DIR/workspace_summary.json
  // A platform's maps (platform = true; the fields above are then the
  // first map's, at theta).
  bool platform = false;
  double force_N = 0;
  int directions = 0;
  double theta_deg = 0, moment_Nm = 0, theta_max_deg = 0, theta_step_deg = 0;
  int wrenches = 0;                       ///< K, the size of the test set
  std::vector<PlatformMapFigures> maps;   ///< "bounded" (when max_tension or tau_max is finite), then "unbounded"
  /// What DIR/workspace_summary.json holds (the torque ceilings, whether a
  /// map is wrench closure only, the path drawn over the maps).
  runfiles::WorkspaceFile written;
};

/// Compute the map with the exact allocator and write DIR/workspace.csv
/// (x_m, y_m, inside, feasible, forces_feasible; row-major, x fastest).
/// For a platform, DIR/workspace_bounded.csv and DIR/workspace_unbounded.csv
/// (x_m, y_m, inside, pose_inside, feasible, wrenches_feasible at theta;
/// range_deg, range_pos_deg, range_neg_deg: the orientation range, -1 where
/// theta = 0 is infeasible) instead; and DIR/workspace_summary.json
/// (runfiles::WorkspaceFile), which the renderer draws the maps from.
/// Throws std::invalid_argument on a bad request (naming the option).
WorkspaceMapResult writeWorkspaceMap(const scenario::Model& model, const WorkspaceRequest& request,
                                     const std::string& dir);

}  // namespace cddr::runner
