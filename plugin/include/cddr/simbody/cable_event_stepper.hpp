// Simbody's error-controlled integrators stepping a model whose rigid cables
// are a CableSet (RigidCableMethod::EventDriven): one internal step at a
// time, with the cable events handled as SimTK::TimeStepper handles
// Simbody's triggers, plus the checks inside each step that Simbody's
// step-end witnesses lack (README, "The slack model"):
//   * every evaluation of the step (the integrator's stages and error
//     checks) is watched (CableSet::watchEvaluations): a witness below zero
//     there, confirmed on the step's interpolant, is an event inside the
//     step, localized on the interpolant (Illinois method, to ~1e-14 s);
//   * an evaluation beyond the accepted step's end (a rejected trial step's
//     stage) with a witness below zero: the next steps end on its time, so
//     that a step-end witness sees the dip a trial step ran into;
//   * step control: a step may not reach beyond twice the time at which a
//     falling witness would reach zero, extrapolated from the last two step
//     ends, so that a crossing that keeps its trend ends a step on its far
//     side, where Simbody's witness sees it;
//   * an interpolated state (an output sample) is one more look inside the
//     step: a witness below zero there cuts the step back to the crossing.
// The step is then cut back to the crossing (the advanced state replaced by
// the state just past it) and the event handled there before the next step.
// The cable set's tensions are so never negative beyond 5e-10 N at a step's
// end, at a watched evaluation or at an interpolated state.
#pragma once

#include "cddr/simbody/cable_set.hpp"

#include <Simbody.h>

#include <limits>
#include <vector>

namespace cddr::simbody {

class CableEventStepper {
 public:
  /// `integ` steps `system`, whose rigid cables are `cables` (all three
  /// outlive this); it is set to return after every internal step.
  CableEventStepper(const SimTK::System& system, SimTK::Integrator& integ, const CableSet& cables);

  /// integ.initialize(s); call cables.resolve(s) on s first.
  void initialize(const SimTK::State& s);
  /// Handles an event found in the last step, if any: Simbody's triggers
  /// (the cable set's handlers) or a crossing the checks found. Returns
  /// whether there was one.
  bool handlePendingEvent();
  /// One internal step from getState() (a pending event handled first),
  /// never beyond tMax. Throws std::runtime_error when the integrator ends
  /// the simulation.
  void step(double tMax);
  /// The state at t of the last step [getStepStartTime(), getTime()] into
  /// `out` (its discrete variables are the caller's: a copy of getState()
  /// made since the last event or change), realized through Acceleration:
  /// Simbody's own interpolation (cubic Hermite in y, then the kinematics
  /// projected locally). Returns false when a cable is inconsistent there:
  /// the step has then been cut back to the crossing before t, and the
  /// caller steps again before asking for t.
  bool interpolate(double t, SimTK::State& out);
  /// The integrator's advanced state: the end of the last step (with an
  /// event pending, the state just past it, not yet handled).
  const SimTK::State& getState() const { return m_integ->getAdvancedState(); }
  /// The same, to change a discrete variable between steps (a held torque);
  /// then call reinitialize() with the lowest stage changed.
  SimTK::State& updState() { return m_integ->updAdvancedState(); }
  void reinitialize(SimTK::Stage lowest);
  double getTime() const { return m_integ->getAdvancedTime(); }
  double getStepStartTime() const { return m_start.t; }

 private:
  double crossingStepLimit();
  void checkEvaluations();
  void cutAtCrossing(double tBad);
  void interpolateOnly(double t, SimTK::State& out) const;

  const SimTK::System* m_system;
  SimTK::Integrator* m_integ;
  CableSet m_cables;
  struct {
    double t = 0;
    SimTK::Vector y, ydot;
  } m_start;                     // the last step's start
  bool m_triggered = false;      // Simbody localized a trigger at the advanced state
  bool m_crossing = false;       // the checks cut the step back to a crossing
  // The earliest time beyond the last step's end at which an evaluation (a
  // rejected trial step's) found a witness below zero; the next steps end
  // on it (infinity: none).
  double m_suspect = std::numeric_limits<double>::infinity();
  SimTK::State m_inside;         // an interpolated state for the checks
  // crossingStepLimit()'s witnesses at the last two step ends, the later
  // one's time, and the continuous interval they belong to (counted up at
  // every event and reinitialize()).
  std::vector<double> m_witnessNow, m_witnessLast;
  double m_witnessT = 0;
  long m_interval = 0, m_witnessInterval = -1;
};

}  // namespace cddr::simbody
