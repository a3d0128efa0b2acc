// The run-output contract: the files of a run folder and the columns of
// timeseries.csv, defined once. The runner writes them (outputs.cpp); the
// renderer, the report and the tests read them through these names, never
// through names of their own.
//
// timeseries.csv: one row per output sample, comma-separated, a header line
// of column names. Scalar columns first, then one group per cable (numbered
// from 1), then the allocation flags. Units are in the names.
//
// summary.json: the run's figures (Summary below); its numbers are listed
// once, with their units and meanings, in summaryNumbers().
#pragma once

#include <limits>
#include <string>
#include <utility>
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
/// The run's manifest: {"kind": "run", "files": [...]}, the outputs the run
/// wrote (runner/out_folder.hpp); only these are ever removed by a later run.
inline const std::string kRunManifest = ".cddr-run.json";
/// The lock of a folder's writer (flock), holding "<pid> <host>" while held.
inline const std::string kLockFile = ".cddr.lock";

/// Every file and folder a `cddr run` may write into its output folder. A
/// new run into the same folder removes those of them that the earlier run's
/// manifest lists, so that nothing of it survives beside the new one.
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
  // A platform's orientation (only in the files of a platform's run, after
  // the scalar columns above).
  Theta, Thetad,   ///< theta_rad, thetad_radps: true orientation and its rate
  ThetaR, ThetadR, ///< thetar_rad, thetadr_radps: reference theta_R at the row's time
  ETheta,          ///< etheta_rad: theta_R - theta at the row's time
  FVm,             ///< fvm_Nm (fvm_Nm2 under the torque reading): moment entry of F_V
  Moment,          ///< moment_Nm: the moment asked of the allocator (third row of S T)
  ThetaHat,        ///< thetahat_rad: the controller's estimate theta^
  CtrlETheta,      ///< ctrl_etheta_rad: the controller's error theta_R - theta^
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

/// The columns of a run with `cables` cables, in file order; `platform`
/// adds the orientation columns.
std::vector<ColumnRef> layout(int cables, bool platform = false);
/// Their names, the header line's cells.
std::vector<std::string> header(int cables, bool torque_reading, bool platform = false);

/// What a column holds, in a few words (units are in the name).
std::string columnMeaning(Column c);
std::string columnMeaning(CableColumn c);

/// The reference of timeseries.csv and summary.json as markdown tables
/// (columns with cable i written as <i>; the numbers of summary.json with
/// unit and meaning), for the README.
std::string columnsTable();
std::string summaryTable();
/// `text` with the tables between `<!-- timeseries.csv -->` and `<!-- /timeseries.csv -->`
/// and between `<!-- summary.json -->` and `<!-- /summary.json -->` replaced by
/// columnsTable() and summaryTable(); throws std::runtime_error when a block is missing.
std::string withOutputTables(const std::string& text);

/// Reading a header back: the number of cables (the t<i>_N columns) and
/// whether F_V is in N m. Throws std::runtime_error naming the first column
/// of the contract that is missing.
struct HeaderInfo {
  int cables = 0;
  bool torque_reading = false;
  bool platform = false;  ///< the orientation columns are there (theta_rad)
};
HeaderInfo checkHeader(const std::vector<std::string>& names);

// ---------------------------------------------------------------- summary.json

/// One entry of summary.json's cable_events.
struct SummaryEvent {
  double t_s = 0;
  int cable = 0;                 ///< 1-based
  std::string kind;              ///< "slack" or "taut"
  double impact_speed_mps = 0;   ///< closing speed taken up at re-tightening ("taut")
};

/// The drivetrain figures of one motor and its pulley in summary.json's
/// `motors` list (sizing a motor, a drum and a cable): over the run's samples,
/// with tau_i the motor torque applied, betad_i the plant's pulley rate and
/// t_i the plant's tension.
struct MotorFigures {
  double peak_torque_Nm = 0;         ///< max |tau_i|
  double rms_torque_Nm = 0;          ///< sqrt(mean tau_i^2): the motor's thermal load
  double peak_power_W = 0;           ///< max |tau_i betad_i|, mechanical power at the shaft
  double mean_power_W = 0;           ///< mean tau_i betad_i (net; < 0: the motor absorbs energy)
  double peak_speed_radps = 0;       ///< max |betad_i|
  double peak_cable_speed_mps = 0;   ///< max |r_i betad_i|: the cable's speed on its drum
  double peak_tension_rate_Nps = 0;  ///< max |t_i(t_k) - t_i(t_k-1)| / (t_k - t_k-1) between samples
};

/// One figure of MotorFigures: its key in `motors`, unit, meaning, member,
/// and the key of its largest value over the motors among summary.json's
/// numbers (summaryNumbers()).
struct MotorNumber {
  std::string key, unit, meaning;
  double MotorFigures::*member = nullptr;
  std::string max_key;
};
/// The figures of MotorFigures in file order.
const std::vector<MotorNumber>& motorNumbers();

/// summary.json. A peak is the largest absolute value over the run's samples,
/// the error is e = X_R(t) - X(t) at each sample's own time with X the true
/// end-effector position, tensions are the plant's.
struct Summary {
  std::string scenario;          ///< the scenario's name
  std::string plant;             ///< simulation.model
  std::string integrator;        ///< the plant's integrator, `auto` resolved (runner::integratorName)
  bool completed = false;
  std::string failure;           ///< what stopped the run, when !completed
  /// A word for the failure, for scripts: "integrator" (the plant gave up),
  /// "non_finite" (NaN or infinity in the state or the commands),
  /// "allocator_infeasible" (too many consecutive samples not Optimal),
  /// "interrupted" (SIGINT, SIGTERM or SIGHUP), "stopped" (the caller said
  /// stop), "left_workspace" (simulation.stop_outside and the end effector
  /// left the anchors' polygon), "forward_kinematics" (a platform's pose
  /// estimate did not converge or was singular), "exception" (an error
  /// thrown during the run), "output" (an output could not be written: a
  /// full disk, a file size limit; timeseries.csv ends on its last whole
  /// row); "" when completed.
  std::string failure_kind;
  double failure_time_s = 0;     ///< simulated time of the failure: the failing row's, or the plant's
                                 ///< when the plant itself gave up
  /// "" when the run was not rendered or rendering succeeded; else
  /// "failed: <why>", or "interrupted by SIGINT" (SIGTERM, SIGHUP) when a
  /// stop signal ended it (the simulation's results stand).
  std::string rendering;
  double end_time_s = 0;         ///< time of the last sample, s (duration_s in summary.json)
  double peak_error_x_m = 0, peak_error_y_m = 0, peak_error_m = 0, t_peak_s = 0;
  double rms_error_m = 0, final_error_m = 0;
  /// A platform's orientation error theta_R - theta (0 for the point mass), rad.
  double peak_error_theta_rad = 0, rms_error_theta_rad = 0, final_error_theta_rad = 0;
  double min_tension_N = 0, max_tension_N = 0;        ///< plant tensions
  double min_cmd_tension_N = 0, max_cmd_tension_N = 0;///< allocator's tensions
  double min_torque_Nm = 0, max_torque_Nm = 0;
  int slack_events = 0;          ///< taut -> slack transitions, and cables slack at t = 0
  double slack_time_s = 0;       ///< summed over cables
  /// Time the end effector spent outside the anchors' polygon (sum of the
  /// sample intervals that start outside), s, and its largest distance beyond
  /// an edge, m (0 when it never left).
  double outside_time_s = 0, max_outside_m = 0;
  int allocator_failures = 0;    ///< samples whose allocation was not Optimal
  int saturated_samples = 0;     ///< samples where a motor torque hit a limit
  /// Dynamic allocation: samples whose commanded acceleration the limits
  /// could not deliver (the closest one was; shortfall > 1e-9 m/s^2), and
  /// the largest shortfall.
  int limited_samples = 0;
  double max_acceleration_shortfall_mps2 = 0;
  long control_evaluations = 0;
  long continued_allocations = 0;   ///< of those, allocations without a solve (the step's anchor continued)
  long integrator_steps = 0;        ///< the plant integrator's steps
  long integrator_evaluations = 0;  ///< its evaluations of the equations of motion
  /// Drivetrain figures, motor i at motors[i]; and each figure's largest value
  /// over the motors (motorNumbers() names the pairs).
  std::vector<MotorFigures> motors;
  double motor_peak_torque_Nm = 0, motor_rms_torque_Nm = 0, motor_peak_power_W = 0, motor_mean_power_W = 0;
  double peak_pulley_speed_radps = 0, peak_cable_speed_mps = 0, peak_tension_rate_Nps = 0;
  std::vector<SummaryEvent> cable_events;
  /// The pre-flight check of the reference (cddr/preflight.hpp): "ok",
  /// "failed", or "interrupted" (a stop signal ended it before every sample
  /// was checked; none failed); "" when it was not run. The first failure as text ("wrench
  /// at t = 0.123 s, X_R = (0.1, 0.2) m"), the fraction of its samples that
  /// fail any condition, the first failing time (NaN when ok), and the
  /// failing stretches [t0, t1] in s (every condition), for the plots.
  std::string preflight;
  std::string preflight_failure;
  double preflight_failed_fraction = 0;
  double preflight_first_failure_s = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::pair<double, double>> preflight_intervals;
  double wall_time_s = 0, realtime_factor = 0;  ///< simulated s per wall s
};

/// One number of summary.json: its key, unit, meaning and member.
struct SummaryNumber {
  std::string key, unit, meaning;
  double Summary::*real = nullptr;  ///< one of the three is set
  int Summary::*count = nullptr;
  long Summary::*large = nullptr;
  double value(const Summary& s) const;
};

/// The numbers of summary.json in file order (failure_time_s, written only
/// for a failed run, is not among them).
const std::vector<SummaryNumber>& summaryNumbers();
/// The number of `key`; throws std::logic_error for a key that is not one.
const SummaryNumber& summaryNumber(const std::string& key);

/// summary.json's text. Everything but wall_time_s and realtime_factor (last)
/// is a function of the run, so repeated runs give the same text up to them.
std::string summaryJson(const Summary& s);
/// Reads summary.json's text back; throws std::runtime_error naming `origin`
/// and the key on bad JSON, a missing key or a value of the wrong type. The
/// pre-flight keys are the exception: a summary.json without `preflight`
/// (as older versions wrote it) reads as preflight "" (not
/// run) with the other pre-flight fields at their defaults; with it, all of
/// them are required.
Summary parseSummary(const std::string& json_text, const std::string& origin);
Summary loadSummary(const std::string& path);

}  // namespace cddr::runfiles
