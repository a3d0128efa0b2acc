// cddr's controller as a Simbody force element: the motor torques tau (N m)
// that a CartesianController computes (eq. 14, then the static or dynamic
// allocation) applied to the pulley pins.
//
// The element reads only what a real controller reads: the Encoders (the
// pulley angles and rates); the controller then estimates the end effector
// by forward kinematics from the encoder lengths (L = L0 - R beta). It never
// reads the true end-effector state.
//   * Continuous control (rate_hz = 0): the torques at each State, computed
//     once per State (a lazy cache entry at Stage::Velocity).
//   * Sample-and-hold (rate_hz > 0): the output is a discrete State
//     variable, changed only at the control ticks t_j = j / rate_hz by
//     updateHeld(). The element registers a scheduled event handler at those
//     ticks with the System, so a SimTK::TimeStepper runs it on its own; the
//     cddr plants call updateHeld() from their run clock instead (same
//     instants). After each update the cable set is re-resolved if a taut
//     cable would now push (a torque step its witnesses cannot see).
#pragma once

#include "cddr/controller.hpp"
#include "cddr/simbody/cable_set.hpp"
#include "cddr/simbody/pulleys.hpp"

#include <Simbody.h>

#include <memory>

namespace cddr::simbody {

class ControllerForce : public SimTK::Force::Custom {
 public:
  /// Torque i goes to encoders.getPulley(i). `cables` (may be null): the set
  /// to re-resolve after a held-torque update. Throws std::invalid_argument
  /// when the controller is null or its robot's cable count differs from the
  /// encoders'.
  ControllerForce(SimTK::MultibodySystem& system, SimTK::GeneralForceSubsystem& forces,
                  std::shared_ptr<const CartesianController> controller, const Encoders& encoders,
                  const CableSet* cables = nullptr);
  ControllerForce() = default;

  const CartesianController& getController() const;
  bool isSampled() const;  ///< rate_hz > 0
  /// What the motors apply at `s` (Stage::Velocity): the held output under
  /// sample-and-hold, else the output at this State.
  const ControlOutput& getOutput(const SimTK::State& s) const;
  /// getOutput(s).tau_Nm, N m.
  const VecN& getTorques(const SimTK::State& s) const;
  /// Sample-and-hold: a control tick at s's time. Evaluates the controller
  /// from the encoders (with the previous held output, for differenced
  /// rates) and holds the result; then re-resolves the cables if needed.
  /// Returns the lowest Stage it changed (Stage::Dynamics, or Stage::Instance
  /// when the taut set changed), for Integrator::reinitialize.
  SimTK::Stage updateHeld(SimTK::State& s) const;
  /// Sample-and-hold: the first held output, at s's time (call on the
  /// initial State before the integrator starts).
  void initializeHeld(SimTK::State& s) const;
  /// Sample-and-hold: gives `to` the held output of `from` (invalidating
  /// `to` from Stage::Dynamics), for a State that follows another one (an
  /// interpolated sample's) across a tick without a copy of the whole State.
  void copyHeld(const SimTK::State& from, SimTK::State& to) const;
  /// One evaluation of the controller at `s`, not stored (Stage::Velocity).
  ControlOutput evaluate(const SimTK::State& s, const ControlOutput* previous = nullptr) const;
  /// Controller evaluations so far, for reports (not part of the State).
  long getNumEvaluations() const;
  /// Continuous control: `s` starts an integrator step. Evaluates the
  /// controller there with a full allocation and keeps that output as the
  /// step's anchor: the outputs of later States (the step's stages, samples
  /// inside it) offer it to the allocator (CartesianController::compute's
  /// `near`), which for Ipopt skips the solve wherever the anchor's active
  /// set still certifies as optimal. The answers are the same to the
  /// allocator's tolerance; without calls to this, every output is a full
  /// allocation. Costs one evaluation per call unless s's output was itself
  /// a full allocation; does nothing under sample-and-hold or where
  /// CartesianController::usesNear() is false (the exact allocator, dynamic
  /// allocation).
  void beginStep(const SimTK::State& s) const;
  /// Of getNumEvaluations(), those whose allocation continued the anchor's
  /// active set without a solve.
  long getNumContinuedAllocations() const;

  class Impl;

 private:
  const Impl& impl() const;
};

}  // namespace cddr::simbody
