// The fixed-step complementarity stepper; see cddr/simbody/cable_time_stepper.hpp.
#include "cddr/simbody/cable_time_stepper.hpp"

#include "../format.hpp"

#include <stdexcept>
#include <string>
#include <vector>

namespace cddr::simbody {

using SimTK::Stage;
using SimTK::State;
using SimTK::Vector;

CableTimeStepper::CableTimeStepper(const SimTK::MultibodySystem& system, const CableSet& cables)
    : m_system(&system), m_cables(cables) {
  if (cables.getOptions().cable.model == CableModel::Rigid &&
      cables.getOptions().method != RigidCableMethod::TimeStepping)
    throw std::invalid_argument("cable time stepper: the cable set's rigid cables must use "
                                "RigidCableMethod::TimeStepping (their constraints are the event-driven method's)");
}

void CableTimeStepper::initialize(const State& s) {
  m_state = s;
  const SimTK::SimbodyMatterSubsystem& matter = m_system->getMatterSubsystem();
  for (SimTK::ConstraintIndex c(0); c < matter.getNumConstraints(); ++c)
    if (!matter.getConstraint(c).isDisabled(m_state)) matter.getConstraint(c).disable(m_state);
  m_system->realize(m_state, Stage::Velocity);
  if (m_state.getNZ() > 0)
    throw std::invalid_argument("cable time stepper: the model has " + std::to_string(m_state.getNZ()) +
                                " auxiliary states z, which it does not step");
  m_q0 = m_state.getQ();
  m_qdot = m_state.getQDot();
  m_t0 = m_state.getTime();
  m_steps = 0;
}

void CableTimeStepper::primeTensions(double h) {
  if (!(h > 0))
    throw std::invalid_argument("cable time stepper: prime with h = " + detail::formatValue(h) + " s: h must be > 0");
  State trial = m_state;
  Vector qdot;
  const std::vector<double> T = advance(trial, trial.getTime() + h, qdot);
  m_cables.recordStep(m_state, T, {}, m_state.getTime());
  m_system->realize(m_state, Stage::Velocity);
}

void CableTimeStepper::step(double h) { stepTo(m_state.getTime() + h); }

void CableTimeStepper::stepTo(double t_end) {
  const double h = t_end - m_state.getTime();
  if (!(h > 0))
    throw std::invalid_argument("cable time stepper: step to t = " + detail::formatValue(t_end) + " s from t = " +
                                detail::formatValue(m_state.getTime()) + " s: h must be > 0");
  State& s = m_state;
  m_system->realize(s, Stage::Dynamics);
  const int n = m_cables.getNumCables();
  std::vector<double> closing(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) closing[static_cast<size_t>(i)] = m_cables.getPathRate(s, i);
  m_q0 = s.getQ();
  m_t0 = s.getTime();
  const std::vector<double> T = advance(s, t_end, m_qdot);
  m_cables.recordStep(s, T, closing, m_t0);
  m_system->realize(s, Stage::Velocity);
  ++m_steps;
}

// One step of `s` to t_end (the header's equations): q, u and t of `s`
// advanced, N u+ into `qdot`; returns the tensions P / h, N. The cable
// set's record of the step is the caller's.
std::vector<double> CableTimeStepper::advance(State& s, double t_end, Vector& qdot) const {
  const double h = t_end - s.getTime();
  const SimTK::SimbodyMatterSubsystem& matter = m_system->getMatterSubsystem();
  m_system->realize(s, Stage::Dynamics);
  // Free acceleration under the applied forces at the step's start.
  Vector udot;
  SimTK::Vector_<SimTK::SpatialVec> A_GB;
  matter.calcAccelerationIgnoringConstraints(s, m_system->getMobilityForces(s, Stage::Dynamics),
                                             m_system->getRigidBodyForces(s, Stage::Dynamics), udot, A_GB);
  Vector u = s.getU() + h * udot;
  const std::vector<double> P = m_cables.solveStepImpulses(s, u, h);
  matter.multiplyByN(s, false, u, qdot);
  std::vector<double> T(P.size());
  for (size_t i = 0; i < P.size(); ++i) T[i] = P[i] / h;
  const Vector q0 = s.getQ();
  s.updQ() = q0 + h * qdot;
  s.updU() = u;
  s.updTime() = t_end;
  return T;
}

}  // namespace cddr::simbody
