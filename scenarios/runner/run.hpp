// The runner: wires a Scenario to the plugin library, runs it, and
// summarises the result. Knows nothing of rendering.
#pragma once

#include "scenario.hpp"

#include <cddr/plant.hpp>

#include <functional>
#include <memory>
#include <string>

namespace cddr::runner {

/// The figures of summary.json. A peak is the largest absolute value over the
/// run's samples (output.sample_hz), the error is e = X_R - X with X the true
/// end-effector position, tensions are the plant's.
struct Summary {
  double peak_error_x_m = 0, peak_error_y_m = 0, peak_error_m = 0, t_peak_s = 0;
  double rms_error_m = 0, final_error_m = 0;
  double min_tension_N = 0, max_tension_N = 0;        ///< plant tensions
  double min_cmd_tension_N = 0, max_cmd_tension_N = 0;///< allocator's tensions
  double min_torque_Nm = 0, max_torque_Nm = 0;
  int slack_events = 0;          ///< taut -> slack transitions
  double slack_time_s = 0;       ///< summed over cables
  int allocator_failures = 0;    ///< samples whose allocation was not Optimal
  int saturated_samples = 0;     ///< samples where a motor torque hit a limit
  /// Dynamic allocation: samples whose commanded acceleration the limits
  /// could not deliver (the closest one was; shortfall > 1e-9 m/s^2), and
  /// the largest shortfall.
  int limited_samples = 0;
  double max_acceleration_shortfall_mps2 = 0;
  double wall_time_s = 0, realtime_factor = 0;  ///< simulated s per wall s
  bool completed = false;
  std::string failure;           ///< what stopped the run, when !completed
  /// A word for the failure, for scripts: "integrator" (the plant gave up),
  /// "non_finite" (NaN or infinity in the state or the commands),
  /// "allocator_infeasible" (too many consecutive samples not Optimal),
  /// "interrupted" (SIGINT/SIGTERM), "stopped" (the caller's on_sample said
  /// stop), "exception" (an error thrown during the run); "" when completed.
  std::string failure_kind;
  double failure_time_s = 0;     ///< simulated time of the failure (the last sample's)
  long control_evaluations = 0;
};

/// A run stops (failure_kind "allocator_infeasible") once more than this many
/// consecutive samples have an allocation that is not Optimal.
constexpr int kMaxConsecutiveAllocatorFailures = 100;

struct RunOutput {
  scenario::Scenario scenario;
  SimulationResult result;
  Summary summary;
};

/// Build the robot, trajectory, allocator, controller and plant of a scenario.
/// Throws std::invalid_argument from the library's constructors.
std::shared_ptr<const CartesianController> makeController(const scenario::Scenario& s);
std::unique_ptr<Plant> makePlant(const scenario::Scenario& s,
                                 std::shared_ptr<const CartesianController> controller);

/// Run a scenario. `on_sample` (may be empty) sees every row as it is made;
/// returning false stops the run (failure_kind "stopped"). The run also stops,
/// keeping the samples so far, on a non-finite sample, on more than
/// kMaxConsecutiveAllocatorFailures consecutive non-Optimal allocations, and
/// on an exception thrown while simulating. Throws std::invalid_argument only
/// when the robot, controller or plant cannot be built.
RunOutput runScenario(const scenario::Scenario& s,
                      std::function<bool(const PlantSample&)> on_sample = {});

Summary summarize(const scenario::Scenario& s, const SimulationResult& r, double wall_time_s);

/// Write timeseries.csv, summary.json and scenario.yaml into `dir` (created
/// if needed). Each file is written under a temporary name and renamed when
/// complete. Returns the paths written.
std::vector<std::string> writeOutputs(const std::string& dir, const RunOutput& run);

/// summary.json text (for tests and the report).
std::string summaryJson(const RunOutput& run);

}  // namespace cddr::runner
