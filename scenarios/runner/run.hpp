// The runner: wires a Scenario to the plugin library, runs it, and
// summarises the result. Knows nothing of rendering.
#pragma once

#include "run_files.hpp"
#include "scenario.hpp"

#include <cddr/plant.hpp>

#include <cstdio>
#include <functional>
#include <memory>
#include <string>

namespace cddr::runner {

/// The figures of summary.json. A peak is the largest absolute value over the
/// run's samples (output.sample_hz), the error is e = X_R(t) - X(t) at each
/// sample's own time t with X the true end-effector position, tensions are
/// the plant's.
struct Summary {
  double peak_error_x_m = 0, peak_error_y_m = 0, peak_error_m = 0, t_peak_s = 0;
  double rms_error_m = 0, final_error_m = 0;
  double min_tension_N = 0, max_tension_N = 0;        ///< plant tensions
  double min_cmd_tension_N = 0, max_cmd_tension_N = 0;///< allocator's tensions
  double min_torque_Nm = 0, max_torque_Nm = 0;
  int slack_events = 0;          ///< taut -> slack transitions, and cables slack at t = 0
  double slack_time_s = 0;       ///< summed over cables
  int allocator_failures = 0;    ///< samples whose allocation was not Optimal
  int saturated_samples = 0;     ///< samples where a motor torque hit a limit
  /// Dynamic allocation: samples whose commanded acceleration the limits
  /// could not deliver (the closest one was; shortfall > 1e-9 m/s^2), and
  /// the largest shortfall.
  int limited_samples = 0;
  double max_acceleration_shortfall_mps2 = 0;
  /// Time the end effector spent outside the anchors' polygon (sum of the
  /// sample intervals that start outside), s, and its largest distance beyond
  /// an edge, m (0 when it never left).
  double outside_time_s = 0, max_outside_m = 0;
  double end_time_s = 0;         ///< time of the last sample, s (duration_s in summary.json)
  double wall_time_s = 0, realtime_factor = 0;  ///< simulated s per wall s
  bool completed = false;
  std::string failure;           ///< what stopped the run, when !completed
  /// A word for the failure, for scripts: "integrator" (the plant gave up),
  /// "non_finite" (NaN or infinity in the state or the commands),
  /// "allocator_infeasible" (too many consecutive samples not Optimal),
  /// "interrupted" (SIGINT/SIGTERM), "stopped" (the caller's on_sample said
  /// stop), "left_workspace" (simulation.stop_outside and the end effector
  /// left the anchors' polygon), "exception" (an error thrown during the
  /// run); "" when completed.
  std::string failure_kind;
  double failure_time_s = 0;     ///< simulated time of the failure (the last sample's)
  long control_evaluations = 0;
  /// "" when the run was not rendered or rendering succeeded; else
  /// "failed: <why>" (the simulation's results stand).
  std::string rendering;
};

/// The summary built one row at a time, so that a run need not keep its rows.
class SummaryAccumulator {
 public:
  explicit SummaryAccumulator(const scenario::Scenario& s);
  void add(const PlantSample& row);
  /// The summary of the rows added, with the run's events and status.
  Summary finish(const SimulationResult& r, double wall_time_s) const;
  /// Signed distance of the last row's X inside the anchors' polygon, m (< 0 outside).
  double lastInsideDistance() const { return m_lastInside; }

 private:
  Summary m_sum;
  std::vector<Vec2> m_polygon;
  double m_sumSq = 0;
  long m_rows = 0;
  double m_firstT = 0, m_lastT = 0, m_lastInside = 0;
  Vec2 m_lastError = Vec2::Zero();
  std::vector<int> m_lastSlack;
  double m_slackTimeFromFlags = 0;
  int m_slackEventsFromFlags = 0;
};

/// A run stops (failure_kind "allocator_infeasible") once more than this many
/// consecutive samples have an allocation that is not Optimal.
constexpr int kMaxConsecutiveAllocatorFailures = 100;

struct RunOutput {
  scenario::Scenario scenario;
  SimulationResult result;  ///< samples empty when the run streamed them (RunOptions)
  Summary summary;
};

/// A run's output folder, written as the run goes: timeseries.csv row by row
/// (so memory does not grow with the run), then summary.json and
/// scenario.yaml. Each file is written under a temporary name and renamed
/// when complete.
class RunWriter {
 public:
  /// Prepares `dir` before anything is simulated: created if needed; it must
  /// be a folder (not a file) that can be written. The outputs an earlier
  /// run left there (runfiles::runOutputs()) are removed, other files are
  /// kept. Throws std::runtime_error naming the folder and the problem.
  RunWriter(const std::string& dir, const scenario::Scenario& s);
  ~RunWriter();
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;
  void add(const PlantSample& row);
  /// Closes timeseries.csv and writes summary.json and scenario.yaml.
  /// Returns the paths written.
  std::vector<std::string> finish(const RunOutput& run);
  const std::string& dir() const { return m_dir; }

 private:
  std::string m_dir, m_csvPart;
  std::FILE* m_csv = nullptr;
  bool m_torque = false;
  std::vector<runfiles::ColumnRef> m_layout;
  std::string m_line;
};

/// Rewrites DIR/summary.json (after rendering, to record its outcome).
void writeSummary(const std::string& dir, const RunOutput& run);

/// Bytes that timeseries.csv of this scenario will take, estimated from its
/// row count and column count (about 14 bytes a value).
double estimatedCsvBytes(const scenario::Scenario& s);

struct RunOptions {
  /// Sees every row as it is made; returning false stops the run (failure_kind "stopped").
  std::function<bool(const PlantSample&)> on_sample;
  /// When given, every row goes to it as it is made (RunWriter::add) and
  /// RunOutput::result.samples stays empty; the caller then calls finish().
  RunWriter* writer = nullptr;
};

/// Build the robot, trajectory, allocator, controller and plant of a scenario.
/// Throws std::invalid_argument from the library's constructors.
std::shared_ptr<const CartesianController> makeController(const scenario::Scenario& s);
std::unique_ptr<Plant> makePlant(const scenario::Scenario& s,
                                 std::shared_ptr<const CartesianController> controller);

/// Run a scenario (see RunOptions). The run also stops, keeping the samples
/// so far, on a non-finite sample, on more than
/// kMaxConsecutiveAllocatorFailures consecutive non-Optimal allocations, when
/// the end effector leaves the anchors' polygon under simulation.stop_outside,
/// and on an exception thrown while simulating. Throws std::invalid_argument
/// only when the robot, controller or plant cannot be built.
RunOutput runScenario(const scenario::Scenario& s, const RunOptions& options);
/// The same, keeping every row in memory.
RunOutput runScenario(const scenario::Scenario& s,
                      std::function<bool(const PlantSample&)> on_sample = {});

/// The summary of a run that kept its rows (SummaryAccumulator over them).
Summary summarize(const scenario::Scenario& s, const SimulationResult& r, double wall_time_s);

/// Write the outputs of a run that kept its rows into `dir` (RunWriter).
std::vector<std::string> writeOutputs(const std::string& dir, const RunOutput& run);

/// summary.json text (for tests and the report).
std::string summaryJson(const RunOutput& run);

}  // namespace cddr::runner
