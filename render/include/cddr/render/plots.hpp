// PNG plots of the paper's figures from a run's timeseries.csv, drawn by
// gnuplot (pngcairo) run as a subprocess on a generated script and data file.
#pragma once

#include "cddr/render/timeseries.hpp"

#include <array>
#include <string>
#include <vector>

namespace cddr::runfiles { struct SceneFile; }

namespace cddr::render {

struct PlotOptions {
  int width_px = 900, height_px = 500;
  std::string gnuplot = "gnuplot";   ///< executable (PATH lookup)
};

/// Write DIR/plots/*.png for one run, plus plots.gp and plots.dat that
/// reproduce them (`cd DIR/plots && gnuplot plots.gp`):
///   reference_position.png      x_R, y_R vs t                  (Fig. 7a)
///   reference_acceleration.png  xdd_R, ydd_R                   (Fig. 7b)
///   tracking_error.png          e_x, e_y in mm, slack shaded   (Figs. 8, 9a, 10, 11a)
///   virtual_force.png           F_Vx, F_Vy                     (Figs. 9b, 11b)
///   cable_tensions.png          t_i actual, commanded dashed   (Figs. 9c, 11c)
///   motor_torques.png           tau_i                          (Figs. 9d, 11d)
///   path.png                    X and X_R in the plane         (Figs. 5, 6),
///                               with trajectory.points marked for the
///                               `waypoints` and `lines` types
///   reference_limits.png        only for the types timed from the limits
///                               (`lines`; `waypoints` without times):
///                               |V_R| (vxr, vyr columns), |Xdd_R| (xrdd,
///                               yrdd columns) and the jerk as the finite
///                               difference of Xdd_R between rows, each
///                               against trajectory.max_speed,
///                               max_acceleration, max_jerk (s_curve only)
/// and, for a rigid platform's run (the orientation columns), beyond the paper:
///   orientation.png             theta and theta_R in degrees
///   orientation_error.png       e_theta = theta_R - theta in degrees, slack shaded
///   moment.png                  the moment row of F_V (fvm_Nm; fvm_Nm2 on its
///                               own axis under the torque reading) and the
///                               moment asked of the allocator (moment_Nm)
/// Returns the PNG paths in that order. With `summary` saying the pre-flight
/// check failed (preflight "failed"), its preflight_intervals are shaded in
/// every plot over time. Throws std::runtime_error if gnuplot fails (with its
/// stderr) or a PNG is missing afterwards.
std::vector<std::string> writeRunPlots(const std::string& plots_dir,
                                       const runfiles::SceneFile& scene,
                                       const TimeSeries& series,
                                       const RunSummary* summary = nullptr,
                                       const PlotOptions& options = {});

/// A quantity plotted from several runs on one plot.
enum class OverlayQuantity {
  ErrorX_mm,        ///< e_x (Figs. 8-11a, solid)
  ErrorY_mm,        ///< e_y (Figs. 8-11a, dash)
  ErrorNorm_mm,     ///< |e|
  MinTension_N,     ///< min_i t_i: dips below zero (Figs. 9c, 11c)
  MinTorque_Nm,     ///< min_i tau_i: stays positive (Figs. 9d, 11d)
};

struct OverlayRun {
  std::string label;        ///< legend entry
  const TimeSeries* series = nullptr;
};

/// One PNG with `quantity` vs t for every run (consistent colours by order).
void writeOverlayPlot(const std::string& png_path, OverlayQuantity quantity,
                      const std::vector<OverlayRun>& runs, const std::string& title,
                      const PlotOptions& options = {});

/// The maps of `cddr workspace` in DIR, from its workspace_summary.json
/// (runfiles::WorkspaceFile) and CSVs. The point mass: DIR/workspace.png,
/// feasible points green, inside but infeasible red, the base polygon
/// outlined. A platform, per map ("bounded", "unbounded"):
/// DIR/workspace_<tensions>.png (the feasible region at theta) and
/// DIR/orientation_range_<tensions>.png (the range in degrees, with a colour
/// bar). Returns the PNG paths in that order; throws std::runtime_error if a
/// file is missing or gnuplot (Debian package gnuplot-nox) fails.
std::vector<std::string> writeWorkspacePlots(const std::string& dir, const PlotOptions& options = {});

}  // namespace cddr::render
