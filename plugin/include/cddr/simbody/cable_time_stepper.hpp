// A fixed-step time stepper for a Simbody model whose rigid cables are a
// CableSet with CableSetOptions::method = RigidCableMethod::TimeStepping:
// the second method for rigid cables (README, "The slack model"; the first
// is the event-driven one of an error-controlled Simbody integrator).
//
// One step of h from (t, q, u), with the applied forces f at the step's
// start (gravity, dampers, friction, motor torques, elastic cables):
//   u* = u + h M^-1 (f - C)                       free velocity (C: Coriolis and gyroscopic)
//   P >= 0,  w = g / h - G (u* - M^-1 G^T P) >= 0,  P^T w = 0
//                                                 the cables' impulses (CableSet::solveStepImpulses)
//   u+ = u* - M^-1 G^T P,   q+ = q + h N(q) u+,   t+ = t + h
// (semi-implicit Euler with Stewart and Trinkle's velocity-level
// complementarity step, Anitescu and Potra's linearized gap g). A tension is
// its impulse over the step, T = P / h >= 0, so it never pulls negative, and
// the step always advances: there is nothing to localize and nothing to
// refuse. Its error is O(h) (first order); at a re-tightening the impulse is
// the plastic impact.
//
// The model may have no constraints of its own besides the cable set's
// (they are disabled: the impulses replace them) and no auxiliary
// continuous states z.
#pragma once

#include "cddr/simbody/cable_set.hpp"

#include <Simbody.h>

#include <vector>

namespace cddr::simbody {

class CableTimeStepper {
 public:
  /// `cables` must use RigidCableMethod::TimeStepping (or be elastic: then
  /// the steps are plain semi-implicit Euler). Throws std::invalid_argument
  /// otherwise.
  CableTimeStepper(const SimTK::MultibodySystem& system, const CableSet& cables);

  /// Starts from a copy of `s` (its cable constraints are disabled). Throws
  /// std::invalid_argument when the model has other enabled constraints or
  /// z states.
  void initialize(const SimTK::State& s);
  /// The tensions of a first step of h > 0 from the start, as the start
  /// state's own (without events): what a sample at the start shows, and
  /// the cables then already pulling log no tightening at the first step.
  void primeTensions(double h);
  /// One step of h > 0 from getState().
  void step(double h);
  /// One step to t_end > getTime(), which the step ends on exactly.
  void stepTo(double t_end);

  /// The state at the last step's end (realized through Stage::Velocity).
  const SimTK::State& getState() const { return m_state; }
  /// The same, to change its discrete variables (a held torque) between
  /// steps.
  SimTK::State& updState() { return m_state; }
  double getTime() const { return m_state.getTime(); }
  /// The last step's generalized velocity N u+ (q changes linearly within a
  /// step: q(t_n + s) = q_n + s qdot), and its start.
  const SimTK::Vector& getStepQDot() const { return m_qdot; }
  const SimTK::Vector& getStepStartQ() const { return m_q0; }
  double getStepStartTime() const { return m_t0; }
  long getNumSteps() const { return m_steps; }

 private:
  std::vector<double> advance(SimTK::State& s, double t_end, SimTK::Vector& qdot) const;

  const SimTK::MultibodySystem* m_system;
  CableSet m_cables;
  SimTK::State m_state;
  SimTK::Vector m_qdot, m_q0;
  double m_t0 = 0;
  long m_steps = 0;
};

}  // namespace cddr::simbody
