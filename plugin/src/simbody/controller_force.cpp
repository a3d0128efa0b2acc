// The controller force element; see cddr/simbody/controller_force.hpp.
#include "cddr/simbody/controller_force.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>

namespace cddr::simbody {

using SimTK::MobilizerUIndex;
using SimTK::Stage;
using SimTK::State;

class ControllerForce::Impl final : public SimTK::Force::Custom::Implementation {
 public:
  Impl(SimTK::GeneralForceSubsystem& forces, std::shared_ptr<const CartesianController> controller,
       Encoders encoders, const CableSet* cables)
      : m_forces(forces), m_controller(std::move(controller)), m_encoders(std::move(encoders)) {
    if (cables) m_cables = *cables;
  }

  void realizeTopology(State& s) const override {
    m_heldIndex = m_forces.allocateDiscreteVariable(s, Stage::Dynamics, new SimTK::Value<ControlOutput>());
    m_outputIndex = m_forces.allocateLazyCacheEntry(s, Stage::Velocity, new SimTK::Value<ControlOutput>());
  }
  void calcForce(const State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    const VecN& tau = output(s).tau_Nm;
    if (tau.size() != m_encoders.getNumEncoders())
      throw std::logic_error("controller force: no held output at t = " + std::to_string(s.getTime()) +
                             " s; call ControllerForce::initializeHeld on the initial state");
    for (int i = 0; i < m_encoders.getNumEncoders(); ++i)
      m_encoders.getPulley(i).applyOneMobilityForce(s, MobilizerUIndex(0), tau[i], mobilityForces);
  }
  SimTK::Real calcPotentialEnergy(const State&) const override { return 0; }
  bool dependsOnlyOnPositions() const override { return false; }

  const CartesianController& controller() const { return *m_controller; }
  bool sampled() const { return m_controller->params().rate_hz > 0; }

  const ControlOutput& held(const State& s) const {
    return SimTK::Value<ControlOutput>::downcast(m_forces.getDiscreteVariable(s, m_heldIndex)).get();
  }
  ControlOutput& updHeld(State& s) const {
    return SimTK::Value<ControlOutput>::updDowncast(m_forces.updDiscreteVariable(s, m_heldIndex)).upd();
  }
  // The controller reads only the encoders: pulley angles and rates.
  ControlOutput evaluate(const State& s, const ControlOutput* previous, const AllocationResult* near = nullptr) const {
    ++m_evaluations;
    ControlOutput out =
        m_controller->compute(s.getTime(), m_encoders.getAngles(s), m_encoders.getRates(s), previous, near);
    if (out.allocation_continued) ++m_continued;
    return out;
  }
  // Continuous control: the output at this state (time, angles, rates),
  // computed once and kept in the State's cache until the state changes, so
  // the force and a sample of one state share one evaluation. The anchor
  // (beginStep), if any, is offered to the allocation. Only beginStep sets
  // it: an evaluation's answer then depends on its own state and the step's
  // start alone, never on which other states (samples) were evaluated, so
  // the output rate cannot change a logged value (a solve where the active
  // set changed inside the step does not become the anchor: it costs a few
  // more solves, measured 4 % on the paper's 3-cable torque case).
  const ControlOutput& continuousOutput(const State& s) const {
    auto& cached = SimTK::Value<ControlOutput>::updDowncast(m_forces.updCacheEntry(s, m_outputIndex));
    if (!m_forces.isCacheValueRealized(s, m_outputIndex)) {
      cached.upd() = evaluate(s, nullptr, m_anchor ? &*m_anchor : nullptr);
      m_forces.markCacheValueRealized(s, m_outputIndex);
    }
    return cached.get();
  }
  // The anchor of the step that starts at s: the allocation of its output
  // with a full solve (the cached one if it had one, else a new evaluation).
  void beginStep(const State& s) const {
    if (sampled() || !m_controller->usesNear()) return;
    m_forces.getMultibodySystem().realize(s, Stage::Velocity);
    if (m_forces.isCacheValueRealized(s, m_outputIndex)) {
      const ControlOutput& cached =
          SimTK::Value<ControlOutput>::downcast(m_forces.getCacheEntry(s, m_outputIndex)).get();
      if (!cached.allocation_continued) {
        m_anchor = allocationOf(cached);
        return;
      }
    }
    m_anchor = allocationOf(evaluate(s, nullptr));
  }
  const ControlOutput& output(const State& s) const { return sampled() ? held(s) : continuousOutput(s); }

  Stage tick(State& s) const {
    m_forces.getMultibodySystem().realize(s, Stage::Velocity);
    ControlOutput next = evaluate(s, &held(s));
    updHeld(s) = std::move(next);
    return m_cables && m_cables->resolveIfPushing(s) ? Stage::Instance : Stage::Dynamics;
  }
  void initialize(State& s) const {
    m_forces.getMultibodySystem().realize(s, Stage::Velocity);
    updHeld(s) = evaluate(s, nullptr);
  }
  long evaluations() const { return m_evaluations; }
  long continued() const { return m_continued; }

 private:
  SimTK::GeneralForceSubsystem& m_forces;
  std::shared_ptr<const CartesianController> m_controller;
  Encoders m_encoders;
  std::optional<CableSet> m_cables;
  mutable SimTK::DiscreteVariableIndex m_heldIndex;  // set once in realizeTopology
  mutable SimTK::CacheEntryIndex m_outputIndex;      // set once in realizeTopology
  mutable long m_evaluations = 0;                     // a counter for reports, not state
  mutable long m_continued = 0;                       // of those, allocations continued (ditto)
  // The last beginStep's allocation: a hint for the allocations of the
  // step's stages, not part of the State. A continued allocation is the optimum
  // (to round-off), a solved one is Ipopt's (to its tolerance): the hint
  // decides which, so it moves the physics by no more than that tolerance.
  mutable std::optional<AllocationResult> m_anchor;
};

namespace {

// The sample-and-hold ticks t_j = j / rate_hz, j >= 1 (the output at t = 0
// is initializeHeld's), for a SimTK::TimeStepper.
class ControlTicks final : public SimTK::ScheduledEventHandler {
 public:
  ControlTicks(const ControllerForce& force, double rate_hz) : m_force(force), m_rate(rate_hz) {}
  SimTK::Real getNextEventTime(const State& s, bool includeCurrentTime) const override {
    const double t = s.getTime();
    double j = std::max(1.0, std::floor(t * m_rate));
    while (j / m_rate < t || (!includeCurrentTime && j / m_rate == t)) j += 1;
    return j / m_rate;
  }
  void handleEvent(State& s, SimTK::Real, bool&) const override { m_force.updateHeld(s); }

 private:
  ControllerForce m_force;  // a handle to the element
  double m_rate;
};

}  // namespace

namespace {
std::shared_ptr<const CartesianController> checked(std::shared_ptr<const CartesianController> controller,
                                                   const Encoders& encoders) {
  if (!controller) throw std::invalid_argument("controller force: a controller is required");
  if (controller->robot().numCables() != encoders.getNumEncoders())
    throw std::invalid_argument("controller force: the controller's robot has " +
                                std::to_string(controller->robot().numCables()) + " cables but there are " +
                                std::to_string(encoders.getNumEncoders()) + " encoders");
  return controller;
}
}  // namespace

ControllerForce::ControllerForce(SimTK::MultibodySystem& system, SimTK::GeneralForceSubsystem& forces,
                                 std::shared_ptr<const CartesianController> controller, const Encoders& encoders,
                                 const CableSet* cables)
    : SimTK::Force::Custom(forces, new Impl(forces, checked(std::move(controller), encoders), encoders, cables)) {
  if (isSampled()) system.addEventHandler(new ControlTicks(*this, getController().params().rate_hz));
}

const ControllerForce::Impl& ControllerForce::impl() const {
  return dynamic_cast<const Impl&>(getImplementation());
}
const CartesianController& ControllerForce::getController() const { return impl().controller(); }
bool ControllerForce::isSampled() const { return impl().sampled(); }
const ControlOutput& ControllerForce::getOutput(const State& s) const { return impl().output(s); }
const VecN& ControllerForce::getTorques(const State& s) const { return impl().output(s).tau_Nm; }
SimTK::Stage ControllerForce::updateHeld(State& s) const { return impl().tick(s); }
void ControllerForce::initializeHeld(State& s) const { impl().initialize(s); }
void ControllerForce::copyHeld(const State& from, State& to) const { impl().updHeld(to) = impl().held(from); }
ControlOutput ControllerForce::evaluate(const State& s, const ControlOutput* previous) const {
  return impl().evaluate(s, previous);
}
long ControllerForce::getNumEvaluations() const { return impl().evaluations(); }
long ControllerForce::getNumContinuedAllocations() const { return impl().continued(); }
void ControllerForce::beginStep(const State& s) const { impl().beginStep(s); }

}  // namespace cddr::simbody
