// The event-driven stepping loop; see cddr/simbody/cable_event_stepper.hpp.
#include "cddr/simbody/cable_event_stepper.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cddr::simbody {

using SimTK::Stage;
using SimTK::State;

CableEventStepper::CableEventStepper(const SimTK::System& system, SimTK::Integrator& integ, const CableSet& cables)
    : m_system(&system), m_integ(&integ), m_cables(cables) {
  integ.setReturnEveryInternalStep(true);
}

void CableEventStepper::initialize(const State& s) {
  m_integ->initialize(s);
  m_triggered = m_crossing = false;
  m_suspect = std::numeric_limits<double>::infinity();
  ++m_interval;
}

void CableEventStepper::reinitialize(Stage lowest) {
  m_integ->reinitialize(lowest, false);
  ++m_interval;  // the tensions may have jumped
}

bool CableEventStepper::handlePendingEvent() {
  if (m_crossing) {
    m_crossing = false;
    m_cables.resolve(m_integ->updAdvancedState());
    reinitialize(Stage::Instance);
    return true;
  }
  if (!m_triggered) return false;
  m_triggered = false;
  SimTK::HandleEventsOptions options(m_integ->getConstraintToleranceInUse());
  SimTK::HandleEventsResults results;
  m_system->handleEvents(m_integ->updAdvancedState(), SimTK::Event::Cause::Triggered,
                                    m_integ->getTriggeredEvents(), options, results);
  m_integ->reinitialize(results.getLowestModifiedStage(),
                        results.getExitStatus() == SimTK::HandleEventsResults::ShouldTerminate);
  ++m_interval;
  return true;
}

void CableEventStepper::step(double tMax) {
  handlePendingEvent();
  const State& s = m_integ->getAdvancedState();
  m_system->realize(s, Stage::Acceleration);
  m_start.t = s.getTime();
  m_start.y = s.getY();
  m_start.ydot = s.getYDot();
  m_cables.watchEvaluations();
  double limit = std::min(tMax, m_start.t + crossingStepLimit());
  if (m_suspect > m_start.t) limit = std::min(limit, m_suspect);
  const auto status = m_integ->stepTo(tMax, limit);
  if (status == SimTK::Integrator::EndOfSimulation)
    throw std::runtime_error(m_integ->getTerminationReasonString(m_integ->getTerminationReason()));
  if (status == SimTK::Integrator::StartOfContinuousInterval) return;  // no step: time did not move
  if (status == SimTK::Integrator::ReachedEventTrigger) m_triggered = true;
  checkEvaluations();
}

// Step control for the witnesses (the header's second check). Infinity
// when no witness falls.
double CableEventStepper::crossingStepLimit() {
  const State& s = m_integ->getAdvancedState();
  const int n = m_cables.getNumCables();
  const double t = s.getTime();
  m_witnessLast.swap(m_witnessNow);
  m_witnessNow.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) m_witnessNow[static_cast<size_t>(i)] = m_cables.getWitness(s, i);
  double limit = std::numeric_limits<double>::infinity();
  if (m_witnessInterval == m_interval && m_witnessT < t && m_witnessLast.size() == m_witnessNow.size())
    for (size_t i = 0; i < m_witnessNow.size(); ++i) {
      const double w0 = m_witnessLast[i], w1 = m_witnessNow[i];
      if (w1 > 0 && w1 < w0 && std::isfinite(w0)) limit = std::min(limit, 2 * w1 * (t - m_witnessT) / (w0 - w1));
    }
  m_witnessT = t;
  m_witnessInterval = m_interval;
  return limit;
}

// The header's first check: the earliest evaluation inside the step with a
// witness below zero, confirmed on the step's interpolant.
void CableEventStepper::checkEvaluations() {
  const double seen = m_cables.getFirstInconsistentEvaluation();
  m_cables.watchEvaluations();  // the checks below are not the integrator's
  const double end = m_integ->getAdvancedTime();
  if (m_suspect <= end) m_suspect = std::numeric_limits<double>::infinity();  // reached: its step end was seen
  // Beyond the step: a rejected trial step evaluated there. The next steps
  // end on it, where the step-end witnesses see it.
  if (seen > end && std::isfinite(seen)) m_suspect = std::min(m_suspect, seen);
  if (!(seen > m_start.t && seen < end)) return;
  m_inside = m_integ->getAdvancedState();
  interpolateOnly(seen, m_inside);
  if (m_cables.getLowestWitness(m_inside) < 0) cutAtCrossing(seen);
}

bool CableEventStepper::interpolate(double t, State& out) {
  interpolateOnly(t, out);
  if (m_cables.getLowestWitness(out) >= 0) return true;
  cutAtCrossing(t);
  return false;
}

void CableEventStepper::interpolateOnly(double t, State& out) const {
  const State& advanced = m_integ->getAdvancedState();
  const double t0 = m_start.t, t1 = advanced.getTime(), h = t1 - t0, d = (t - t0) / h;
  const double cy1 = d * d * (3 - 2 * d), cy0 = 1 - cy1;
  const double hdd1 = h * d * (d - 1), cf1 = hdd1 * d, cf0 = cf1 - hdd1;
  out.updY() = cy0 * m_start.y + cy1 * advanced.getY() + cf0 * m_start.ydot + cf1 * advanced.getYDot();
  out.updTime() = t;
  const SimTK::System& system = *m_system;
  SimTK::ProjectOptions project(m_integ->getConstraintToleranceInUse());
  project.setOption(SimTK::ProjectOptions::LocalOnly);
  SimTK::ProjectResults results;
  SimTK::Vector noErrorEstimate;
  system.realize(out, Stage::Time);
  system.prescribeQ(out);
  system.realize(out, Stage::Position);
  system.projectQ(out, noErrorEstimate, project, results);
  system.prescribeU(out);
  system.realize(out, Stage::Velocity);
  results.clear();
  system.projectU(out, noErrorEstimate, project, results);
  system.realize(out, Stage::Acceleration);
}

// A cable is inconsistent at tBad on the step's interpolant and consistent
// at its start: the lowest witness's crossing is localized by the Illinois
// method on the interpolant, and the advanced state replaced by the state
// just past it, where the event is handled next (as for a trigger Simbody
// found). A Simbody trigger later in the step is dropped: the new steps find
// it again.
void CableEventStepper::cutAtCrossing(double tBad) {
  m_inside = m_integ->getAdvancedState();
  auto witness = [&](double t) {
    interpolateOnly(t, m_inside);
    return m_cables.getLowestWitness(m_inside);
  };
  double tLo = m_start.t, tHi = tBad;
  double wLo = witness(tLo), wHi = witness(tHi);
  const double window = std::max(1e-14, 1e-15 * std::abs(tHi));
  int side = 0;
  while (tHi - tLo > window) {
    double t = (tLo * wHi - tHi * wLo) / (wHi - wLo);
    if (!(t > tLo && t < tHi)) t = 0.5 * (tLo + tHi);
    const double w = witness(t);
    if (w < 0) {
      tHi = t, wHi = w;
      if (side == -1) wLo *= 0.5;
      side = -1;
    } else {
      tLo = t, wLo = w;
      if (side == 1) wHi *= 0.5;
      side = 1;
    }
  }
  interpolateOnly(tHi, m_inside);
  m_integ->updAdvancedState() = m_inside;
  m_system->realize(m_integ->getAdvancedState(), Stage::Acceleration);  // a copy keeps only Instance
  m_triggered = false;
  m_crossing = true;
}

}  // namespace cddr::simbody
