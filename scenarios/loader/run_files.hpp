// The run-output contract: the files of a run folder and the columns of
// timeseries.csv, defined once. The runner writes them (outputs.cpp); the
// renderer, the report and the tests read them through these names, never
// through names of their own.
//
// timeseries.csv: one row per output sample, comma-separated, a header line
// of column names. Scalar columns first, then one group per cable (numbered
// from 1), then the allocation flags. Units are in the names.
#pragma once

#include <string>
#include <vector>

namespace cddr::runfiles {

// ---------------------------------------------------------------- the folder
inline const std::string kTimeSeries = "timeseries.csv";
inline const std::string kSummary = "summary.json";
inline const std::string kScenario = "scenario.yaml";
inline const std::string kVideo = "video.mp4";
inline const std::string kReport = "report.html";
inline const std::string kPlots = "plots";    ///< folder: PNG plots, plots.gp, plots.dat
inline const std::string kFrames = "frames";  ///< folder: PNG frames (--frames)

/// Every file and folder a `cddr run` may write into its output folder. A
/// new run into the same folder removes all of them first, so that nothing
/// of an earlier run survives beside the new one.
std::vector<std::string> runOutputs();

// ------------------------------------------------------ timeseries.csv columns

/// One value per row.
enum class Column {
  Time,            ///< t_s: sample time, s
  X, Y,            ///< x_m, y_m: true end-effector position X, m
  Vx, Vy,          ///< vx_mps, vy_mps: true velocity, m/s
  XR, YR,          ///< xr_m, yr_m: reference X_R at the row's time, m
  VxR, VyR,        ///< vxr_mps, vyr_mps: reference velocity, m/s
  Ex, Ey,          ///< ex_m, ey_m: tracking error e = X_R - X at the row's time, m
  XRdd, YRdd,      ///< xrdd_mps2, yrdd_mps2: reference acceleration, m/s^2
  FVx, FVy,        ///< fvx_N, fvy_N (fvx_Nm, fvy_Nm under the torque reading): virtual input F_V
  // The controller output the plant applies at this row: under sampled
  // control the one held from the last tick, at the tick's time.
  CtrlTime,        ///< ctrl_t_s: time of the reading the output was computed from, s
  XHat, YHat,      ///< xhat_m, yhat_m: the controller's estimate X^ (forward kinematics), m
  CtrlXR, CtrlYR,  ///< ctrl_xr_m, ctrl_yr_m: the reference the controller used, m
  CtrlEx, CtrlEy,  ///< ctrl_ex_m, ctrl_ey_m: the controller's error X_R - X^, m
  AllocOk,         ///< alloc_ok: 1 when the allocation was Optimal
  Saturated,       ///< saturated: 1 when a motor torque sits at a limit
  AccelShortfall,  ///< accel_shortfall_mps2: dynamic allocation at its limits,
                   ///< |delivered - commanded acceleration|, m/s^2
};

/// One value per cable and row.
enum class CableColumn {
  TensionCmd,  ///< tcmd<i>_N: allocated tension, N
  Tension,     ///< t<i>_N: the plant's tension, N
  Torque,      ///< tau<i>_Nm: motor torque, N m
  Angle,       ///< beta<i>_rad: pulley angle, rad
  Rate,        ///< betad<i>_radps: pulley rate, rad/s
  Slack,       ///< slack<i>: 1 when cable i is slack
};

/// One column of the file: a scalar column, or a cable column of one cable.
struct ColumnRef {
  bool per_cable = false;
  Column column = Column::Time;
  CableColumn cable_column = CableColumn::Tension;
  int cable = 0;  ///< 1-based, when per_cable
};

/// `torque_reading`: controller.virtual_input is `torque` (F_V in N m).
std::string columnName(Column c, bool torque_reading = false);
std::string columnName(CableColumn c, int cable_1based);
std::string columnName(const ColumnRef& c, bool torque_reading = false);

/// The columns of a run with `cables` cables, in file order.
std::vector<ColumnRef> layout(int cables);
/// Their names, the header line's cells.
std::vector<std::string> header(int cables, bool torque_reading);

/// Reading a header back: the number of cables (the t<i>_N columns) and
/// whether F_V is in N m. Throws std::runtime_error naming the first column
/// of the contract that is missing.
struct HeaderInfo {
  int cables = 0;
  bool torque_reading = false;
};
HeaderInfo checkHeader(const std::vector<std::string>& names);

}  // namespace cddr::runfiles
