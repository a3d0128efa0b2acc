// What a simulated plant produces, common to the Simbody model and the
// paper's reduced model, so that one controller can drive either and the
// runner can write either.
#pragma once

#include "cddr/controller.hpp"

#include <functional>
#include <string>
#include <vector>

namespace cddr {

/// One row of the time series, taken at a sample time.
struct PlantSample {
  double t_s = 0;
  Vec2 X = Vec2::Zero();   ///< true end-effector position, m
  Vec2 Xd = Vec2::Zero();  ///< true end-effector velocity, m/s
  double theta_rad = 0;     ///< platform orientation theta, rad (0 for the point mass)
  double thetad_radps = 0;  ///< its rate, rad/s
  VecN beta_rad;           ///< pulley angles
  VecN betad_radps;        ///< pulley rates
  VecN tension_N;          ///< the plant's cable tensions: Simbody constraint
                           ///< multipliers, or eq. (4) in the reduced model
  std::vector<int> slack;  ///< 1 where cable i is slack (Simbody), else 0
  Reference ref;           ///< X_R, Xd_R, Xdd_R at t_s (zero without a controller)
  ControlOutput control;   ///< what the controller applied at t: under sampled
                           ///< control the output held from the last tick, whose
                           ///< own reference (control.ref, at control.t_s) is older
};

enum class CableEventKind { Slack, Taut };

/// A cable going slack, or tightening again (with a plastic impact).
struct CableEvent {
  double t_s = 0;
  int cable = 0;                 ///< 0-based
  CableEventKind kind = CableEventKind::Slack;
  double impact_speed_mps = 0;   ///< closing speed taken up at re-tightening
};

/// The timing of a run (the same in every plant): samples at k / sample_hz
/// and always at duration_s; under sampled control (rate_hz > 0) the held
/// torques change only at the ticks j / rate_hz, and a tick at a sample's
/// instant is applied before the sample. Sampling never changes the physics:
/// the plants may step past a sample and interpolate back to it.
struct SimulationOptions {
  double duration_s = 1.0;
  double sample_hz = 1000.0;   ///< rows per second (the last row is at duration_s)
  double accuracy = 1e-6;      ///< integrator relative accuracy (README, "Integrators": the
                               ///< cheapest under 1e-6 m of a tight reference on the paper's cases)
  Vec2 initial_position_m = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
                               ///< NaN: start on the reference X_R(0), at rest
  double initial_theta_rad = std::numeric_limits<double>::quiet_NaN();
                               ///< a platform's theta(0), rad; NaN: theta_R(0)
  /// Called after each sample; return false to stop the run early
  /// (the result then says so).
  std::function<bool(const PlantSample&)> on_sample;
  /// Keep every row in SimulationResult::samples. A caller that streams the
  /// rows from on_sample sets it false, so memory does not grow with the run.
  bool keep_samples = true;

  // The failure policy, the same in every plant: the run ends, keeping the
  // rows so far (the failing one included), when
  //   * a row holds NaN or infinity (failure_kind "non_finite");
  //   * more than this many consecutive rows have an allocation that is not
  //     Optimal ("allocator_infeasible"; 0 = never);
  int max_consecutive_allocator_failures = 100;
  //   * the controller's forward kinematics of a platform failed
  //     (ControlOutput::estimate: not converged or singular; "forward_kinematics");
  //   * stop_outside and a row's end effector is outside the anchors' polygon
  //     ("left_workspace");
  bool stop_outside = false;
  //   * on_sample returns false ("stopped");
  //   * should_stop returns true ("stopped"): asked between the plant's
  //     integrator steps and between the run's instants, so a run stops
  //     within one step of being asked, with a last row at the last step
  //     reached (off the sample grid when it fell between samples). It must
  //     be cheap (an atomic flag set by a signal handler, say);
  std::function<bool()> should_stop;
  //   * more than this many integrator steps between two instants of the
  //     run (samples, control ticks): a stuck or exploding integration
  //     ("integrator", naming the bound and the stretch; 0 = no bound).
  long max_steps_per_interval = 1000000;
};

struct SimulationResult {
  std::vector<PlantSample> samples;
  std::vector<CableEvent> events;
  bool completed = false;      ///< reached duration_s
  std::string failure;         ///< why not, when !completed
  /// A word for the failure, for scripts: "integrator" (the plant gave up),
  /// "non_finite" (NaN or infinity in a row), "allocator_infeasible" (too
  /// many consecutive allocations not Optimal), "left_workspace" (stop_outside),
  /// "stopped" (on_sample said stop), "forward_kinematics" (a platform's pose
  /// estimate failed); "" when completed.
  std::string failure_kind;
  double failure_time_s = 0;   ///< time of the row (or of the plant) where it failed
  long control_evaluations = 0;
  /// Of those, the allocations that continued the integrator step's anchor
  /// without a solve (SimbodyPlantOptions / ReducedPlantOptions::
  /// anchor_allocations; else 0).
  long continued_allocations = 0;
  /// The integrator's work: steps taken, and evaluations
  /// of the equations of motion (Simbody: realizations through Acceleration
  /// asked for by its integrator, not counting the samples'; the reduced
  /// plant: right-hand sides of eq. (11')).
  long integrator_steps = 0;
  long integrator_evaluations = 0;
};

class Plant {
 public:
  virtual ~Plant() = default;
  virtual SimulationResult simulate(const SimulationOptions& options) const = 0;
  virtual std::string name() const = 0;
};

}  // namespace cddr
