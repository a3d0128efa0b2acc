// The pre-flight check: before a run, the reference is sampled every
// step_s (1 ms) and each sample is checked against what the robot can do.
//   inside   (a) X_R lies inside the anchors' polygon (the frame);
//   wrench   (b) the wrench the controller asks of the cables with zero
//                tracking error (the feedforward of eq. 14, minus m g and
//                F_ext under gravity compensation; m Xdd_R - m g - F_ext
//                under dynamic allocation) has tensions in
//                [min_tension, max_tension]: the allocation is Optimal;
//   torque   (c) where motor torque limits are set, the torques for it are
//                within them (static allocation: no clipping; dynamic: the
//                law's acceleration is delivered, no shortfall).
// The controller is evaluated at the reference state itself (pulley angles
// and rates of X_R, Xd_R by eq. 7-8, ideal encoders), so the check uses the
// same allocation problem the run will, solved by the exact allocator
// (whatever the run's allocator: feasibility is the problem's, not the
// solver's).
#pragma once

#include "cddr/controller.hpp"

#include <functional>
#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace cddr {

struct PreflightCondition {
  explicit PreflightCondition(std::string condition = "") : name(std::move(condition)) {}
  std::string name;           ///< "inside", "wrench" or "torque"
  bool checked = true;        ///< false: not applicable (torque without limits)
  long failed_samples = 0;
  double first_failure_s = std::numeric_limits<double>::quiet_NaN();  ///< s
  Vec2 first_failure_point = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());  ///< X_R there, m
  /// Failing stretches [first, last failing sample time], s.
  std::vector<std::pair<double, double>> intervals;
};

struct PreflightReport {
  double step_s = 1e-3;
  long samples = 0;
  PreflightCondition inside{"inside"}, wrench{"wrench"}, torque{"torque"};
  long failed_samples = 0;   ///< samples that fail any condition
  /// should_stop ended the check early: `samples` were checked of the run.
  bool interrupted = false;
  bool ok() const { return failed_samples == 0; }
  double failedFraction() const { return samples > 0 ? static_cast<double>(failed_samples) / samples : 0.0; }
  /// The first failing condition by time (nullptr when ok()).
  const PreflightCondition* firstFailure() const;
  /// The stretches where any condition fails, merged, s (for plots).
  std::vector<std::pair<double, double>> failingStretches() const;
};

/// Samples t = k step_s for k = 0 .. floor(duration_s / step_s), and
/// duration_s. `should_stop` (when given) is asked at every sample; true ends
/// the check there (report.interrupted). Throws std::invalid_argument when
/// duration_s or step_s is not > 0.
PreflightReport preflight(const CartesianController& controller, double duration_s, double step_s = 1e-3,
                          const std::function<bool()>& should_stop = {});

/// Visits the reference of `trajectory` in time order at the pre-flight's
/// sample times (t = k step_s for k = 0 .. floor(duration_s / step_s), and
/// duration_s), and, where X_R moves further than max_move_m from one of
/// them to the next, at evenly spaced times between them so that no two
/// visits are further apart than that (judged by the two samples' distance;
/// at most 1000 between two samples). `visit(t_s, ref)` returns false to
/// stop. With max_move_m infinite it visits the pre-flight's samples alone.
/// Throws std::invalid_argument when duration_s or step_s is not > 0 or
/// max_move_m is not > 0.
void visitReference(const Trajectory& trajectory, double duration_s, double step_s, double max_move_m,
                    const std::function<bool(double t_s, const Reference& ref)>& visit);

}  // namespace cddr
