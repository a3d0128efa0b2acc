// The unilateral cable set; see cddr/simbody/cable_set.hpp for the model.
// The constraint of a rigid cable, the force element of the set, the event
// witnesses and the handle; the complementarity problems are in
// cable_switching.cpp.
//
// This file deliberately does not say `using namespace SimTK`: Simbody's
// catch-all comparison operator templates then capture Eigen expressions.
#include "cable_set_impl.hpp"

#include "../format.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cddr::simbody {
namespace {

// A tangent exit's pin axis is +-z when its z component is within this of
// 1: the round-off of a rotation matrix built from angles (~1e-16).
constexpr double kAxisTolerance = 1e-12;

// ------------------------------------------------------------ rigid cable
// The rigid cable while taut: perr = |p - A| + r beta - L0 = 0 (holonomic;
// tangent exit: L(p) in place of |p - A|). Its multiplier is the tension:
// Simbody applies -G^T lambda, so the station is pulled by -lambda u towards
// the exit point and the pulley feels -r lambda.
//
// The pulley enters as a constrained *body*, not a constrained mobilizer: its
// Pin on Ground turns about the fixed axis a (unit, in Ground), so
// beta' = a . w and the generalized force r lambda is the body torque
// r lambda a. Same G, same multipliers, but Simbody then needs no q-to-u
// force conversions (N^-T) and no qdot = N u products in every evaluation of
// the multipliers, which in this Simbody build cost more than the rest of
// the constraint.
class RigidCableConstraint final : public SimTK::Constraint::Custom::Implementation {
 public:
  RigidCableConstraint(SimTK::SimbodyMatterSubsystem& matter, const Cable& c, int index, const Vec3& axis_G)
      : Implementation(matter, 1, 0, 0), m_exit(exitOf(c)), m_index(index), m_pulleyMobod(c.pulley),
        m_anchor(c.anchor_G), m_station(c.station_B), m_axis(axis_G), m_r(c.radius_m), m_L0(c.length_m),
        m_atOrigin(c.station_B == Vec3(0)) {
    // The anchor and the pin axis are in Ground, so the constraint's
    // ancestor frame A must be Ground: the outmost body on the inboard paths
    // of its constrained bodies. For the pulley (a Pin on Ground, addCable
    // requires it) and a body that is not mounted on that pulley it is
    // Ground already, with two constrained bodies (each evaluation gathers
    // two, not three); a body on the pulley itself would make A the pulley,
    // so there Ground is made a constrained body too.
    if (mountedOn(c.body, c.pulley)) addConstrainedBody(matter.Ground());
    m_body = addConstrainedBody(c.body);
    m_pulley = addConstrainedBody(c.pulley);
  }
  // Whether `pulley` is on the inboard path of `body`.
  static bool mountedOn(const MobilizedBody& body, const MobilizedBody& pulley) {
    for (MobilizedBody b = body; !b.isGround(); b = b.getParentMobilizedBody())
      if (b.isSameMobilizedBody(pulley)) return true;
    return false;
  }
  Implementation* clone() const override { return new RigidCableConstraint(*this); }

  // The station p (in Ground, m), its velocity and acceleration. A station
  // at the body origin (cddr's point mass) takes the origin's own values:
  // the same numbers without the rotations, which the multiplier solve
  // evaluates many times per step.
  Vec3 p(const SimTK::Array_<SimTK::Transform, SimTK::ConstrainedBodyIndex>& X_AB) const {
    return m_atOrigin ? getBodyOriginLocation(X_AB, m_body) : findStationLocation(X_AB, m_body, m_station);
  }
  Vec3 p(const State& s) const {
    return m_atOrigin ? getBodyOriginLocationFromState(s, m_body) : findStationLocationFromState(s, m_body, m_station);
  }
  Vec3 v(const State& s) const {
    return m_atOrigin ? getBodyOriginVelocityFromState(s, m_body) : findStationVelocityFromState(s, m_body, m_station);
  }
  Vec3 v(const State& s, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& V_AB) const {
    return m_atOrigin ? getBodyOriginVelocity(V_AB, m_body) : findStationVelocity(s, V_AB, m_body, m_station);
  }
  Vec3 a(const State& s, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& A_AB) const {
    return m_atOrigin ? getBodyOriginAcceleration(A_AB, m_body) : findStationAcceleration(s, A_AB, m_body, m_station);
  }

  void calcPositionErrors(const State& s, const SimTK::Array_<SimTK::Transform, SimTK::ConstrainedBodyIndex>& X_AB,
                          const SimTK::Array_<Real, SimTK::ConstrainedQIndex>&,
                          SimTK::Array_<Real>& perr) const override {
    perr[0] = span(p(X_AB)).L + m_r * m_pulleyMobod.getOneQ(s, MobilizerQIndex(0)) - m_L0;
  }
  void calcPositionDotErrors(const State& s, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& V_AB,
                             const SimTK::Array_<Real, SimTK::ConstrainedQIndex>&,
                             SimTK::Array_<Real>& pverr) const override {
    pverr[0] = SimTK::dot(span(p(s)).u, v(s, V_AB)) +
               m_r * SimTK::dot(m_axis, getBodyAngularVelocity(V_AB, m_pulley));
  }
  void calcPositionDotDotErrors(const State& s, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& A_AB,
                                const SimTK::Array_<Real, SimTK::ConstrainedQIndex>&,
                                SimTK::Array_<Real>& paerr) const override {
    const Span sp = span(p(s));
    // d2L/dt2 = u.a + (|v|^2 - (u.v)^2) / l (l = |p - A| for the centre exit)
    paerr[0] = SimTK::dot(sp.u, a(s, A_AB)) + bendingTerm(m_exit, sp, v(s)) +
               m_r * SimTK::dot(m_axis, getBodyAngularAcceleration(A_AB, m_pulley));
  }
  void addInPositionConstraintForces(const State& s, const SimTK::Array_<Real>& multipliers,
                                     SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& bodyForcesInA,
                                     SimTK::Array_<Real, SimTK::ConstrainedQIndex>&) const override {
    const Real lambda = multipliers[0];
    const Vec3 station = p(s);
    const Vec3 force = m_exit.exit == Exit::Tangent ? lambda * span(station).u
                                                    : lambda * (station - m_anchor) / (station - m_anchor).norm();
    // G^T lambda: the force at the station (at the body origin, no moment
    // about it, so no look-up of the body's orientation).
    if (m_atOrigin) bodyForcesInA[m_body][1] += force;
    else addInStationForce(s, m_body, m_station, force, bodyForcesInA);
    addInBodyTorque(s, m_pulley, lambda * m_r * m_axis, bodyForcesInA);
  }

 private:
  Span span(const Vec3& p) const { return spanOf(m_exit, m_anchor, p, m_index); }

  CableExit m_exit;
  int m_index;
  MobilizedBody m_pulleyMobod;
  Vec3 m_anchor, m_station, m_axis;
  Real m_r, m_L0;
  bool m_atOrigin;
  SimTK::ConstrainedBodyIndex m_body, m_pulley;
};

}  // namespace

namespace {

// One force element for the whole set: the elastic cables' forces (none for
// rigid cables, whose forces are constraint forces), and the event log's
// discrete variable.
class CableSetForce final : public SimTK::Force::Custom::Implementation {
 public:
  explicit CableSetForce(std::shared_ptr<const CableSet::Impl> set) : m_set(std::move(set)) {}
  void realizeTopology(State& s) const override {
    m_set->logIndex =
        m_set->forces.allocateDiscreteVariable(s, Stage::Report, new SimTK::Value<std::vector<CableEvent>>());
    m_set->stepIndex = m_set->forces.allocateDiscreteVariable(
        s, Stage::Report, new SimTK::Value<std::vector<double>>(std::vector<double>(m_set->n(), 0.0)));
  }
  void calcForce(const State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces, SimTK::Vector_<Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    if (m_set->rigid()) return;
    for (int i = 0; i < m_set->n(); ++i) {
      const double T = m_set->elasticTension(s, i);
      if (T == 0.0) continue;
      const Cable& c = m_set->cables[i];
      c.body.applyForceToBodyPoint(s, c.station_B, -T * m_set->span(s, i).u, bodyForces);
      c.pulley.applyOneMobilityForce(s, MobilizerUIndex(0), -c.radius_m * T, mobilityForces);
    }
  }
  Real calcPotentialEnergy(const State& s) const override {
    // Spring energy of the stretched elastic cables, for energy audits.
    if (m_set->rigid()) return 0;
    Real energy = 0;
    for (int i = 0; i < m_set->n(); ++i) {
      const double stretch = m_set->pathLength(s, i) - m_set->cables[i].length_m;
      if (stretch > 0)
        energy += 0.5 * m_set->options.cable.stiffness_EA_N / std::max(m_set->freeLength(s, i), 1e-6) * stretch * stretch;
    }
    return energy;
  }
  bool dependsOnlyOnPositions() const override { return false; }
  // Every evaluation of the equations of motion (the integrator's stages
  // and error checks included) passes here once the multipliers are known:
  // Simbody realizes the matter subsystem's accelerations before the force
  // subsystems'. A rigid cable's witness below zero is noted for the
  // stepping loop (CableSet::getFirstInconsistentEvaluation).
  void realizeAcceleration(const State& s) const override {
    if (!m_set->rigid() || !m_set->watching) return;
    if (s.getTime() >= m_set->firstInconsistent) return;
    if (m_set->lowestWitness(s) < 0) m_set->firstInconsistent = s.getTime();
  }

 private:
  std::shared_ptr<const CableSet::Impl> m_set;
};

// Witness of rigid cable i, positive while its mode is consistent: while
// taut its tension plus kTensionWitness_N, while slack its gap L0 - d plus
// the contact distance kContactGap_m. resolve() leaves every witness
// positive (tensions >= -kRoundoffTension_N, gaps of slack cables in contact
// projected to zero), so each crossing is seen: Simbody reports only
// transitions that start from a positive value.
class CableWitness final : public SimTK::TriggeredEventHandler {
 public:
  CableWitness(std::shared_ptr<const CableSet::Impl> set, int cable)
      : TriggeredEventHandler(Stage::Acceleration), m_set(std::move(set)), m_i(cable) {
    getTriggerInfo().setTriggerOnRisingSignTransition(false);
    getTriggerInfo().setTriggerOnFallingSignTransition(true);
    getTriggerInfo().setRequiredLocalizationTimeWindow(1e-9);
  }
  Real getValue(const State& s) const override { return m_set->witness(s, m_i); }
  // Every cable whose witness crossed in the same window is resolved by the
  // first handler, together: the others then find a consistent state.
  void handleEvent(State& s, Real, bool&) const override { m_set->resolve(s); }

 private:
  std::shared_ptr<const CableSet::Impl> m_set;
  int m_i;
};

}  // namespace

}  // namespace cddr::simbody


// The options' check, shared with SimbodyPlant (cable_model.hpp).
namespace cddr {
void requireValid(const CableSetOptions& options, const std::string& who) {
  if (options.cable.model == CableModel::Elastic &&
      !(options.cable.stiffness_EA_N > 0 && std::isfinite(options.cable.stiffness_EA_N)))
    throw std::invalid_argument(who + ": stiffness EA = " + detail::formatValue(options.cable.stiffness_EA_N) +
                                " N must be finite and > 0");
  if (!(options.cable.damping_Nspm >= 0) || !std::isfinite(options.cable.damping_Nspm))
    throw std::invalid_argument(who + ": damping = " + detail::formatValue(options.cable.damping_Nspm) +
                                " N s/m must be finite and >= 0");
  if (!(options.capture_speed_mps >= 0) || !std::isfinite(options.capture_speed_mps))
    throw std::invalid_argument(who + ": capture speed = " + detail::formatValue(options.capture_speed_mps) +
                                " m/s must be finite and >= 0");
}
}  // namespace cddr

namespace cddr::simbody {

// --------------------------------------------------------------- the handle
CableSet::CableSet(SimTK::MultibodySystem& system, SimTK::SimbodyMatterSubsystem& matter,
                   SimTK::GeneralForceSubsystem& forces, const CableSetOptions& options) {
  requireValid(options, "cable set");
  m_impl = std::make_shared<Impl>(system, matter, forces, options);
  SimTK::Force::Custom(forces, new CableSetForce(m_impl));
}

int CableSet::addCable(const Cable& c) {
  const std::string name = "cable set: cable " + std::to_string(m_impl->n() + 1) + ": ";
  if (!(c.radius_m > 0) || !std::isfinite(c.radius_m))
    throw std::invalid_argument(name + "radius = " + detail::formatValue(c.radius_m) + " m must be finite and > 0");
  if (!(c.length_m > 0) || !std::isfinite(c.length_m))
    throw std::invalid_argument(name + "length = " + detail::formatValue(c.length_m) + " m must be finite and > 0");
  if (!c.anchor_G.isFinite() || !c.station_B.isFinite())
    throw std::invalid_argument(name + "anchor and station must be finite");
  if (c.body.isEmptyHandle() || c.body.isGround())
    throw std::invalid_argument(name + "the cable must pull a mobilized body other than Ground");
  if (c.pulley.isEmptyHandle() || !c.pulley.getParentMobilizedBody().isGround())
    throw std::invalid_argument(name + "the pulley must be a Pin mounted on Ground");
  if (c.pulley.isSameMobilizedBody(c.body))
    throw std::invalid_argument(name + "the cable cannot pull its own pulley");
  const Vec3 axis_G = c.pulley.getDefaultInboardFrame().R().z().asVec3();
  if (c.tangent_exit) {
    // The drum is in Ground's x-y plane: its axis is +-z to round-off of the
    // frame's rotation matrix.
    if (std::abs(std::abs(axis_G[2]) - 1.0) > kAxisTolerance)
      throw std::invalid_argument(name + "tangent exit: the pulley's pin axis (" + detail::formatValue(axis_G[0]) +
                                  ", " + detail::formatValue(axis_G[1]) + ", " + detail::formatValue(axis_G[2]) +
                                  ") in Ground must be +-z (the drum in the x-y plane)");
    if (!c.phi_reference_G.isFinite() ||
        (c.phi_reference_G[0] == 0 && c.phi_reference_G[1] == 0 && c.anchor_G[0] == 0 && c.anchor_G[1] == 0))
      throw std::invalid_argument(name + "tangent exit: the reference direction of the wrapped angle is zero "
                                  "(or not finite) and the drum centre is at the origin: set phi_reference_G");
  }
  Impl& set = *m_impl;
  const int i = set.n();
  set.cables.push_back(c);
  set.exits.push_back(exitOf(c));
  if (set.rigid()) {
    set.constraints.push_back(SimTK::Constraint::Custom(new RigidCableConstraint(set.matter, c, i, axis_G)));
    if (!set.stepped()) set.system.addEventHandler(new CableWitness(m_impl, i));
  }
  return i;
}

int CableSet::getNumCables() const { return m_impl->n(); }
const Cable& CableSet::getCable(int i) const { return m_impl->cables.at(static_cast<size_t>(i)); }
const CableSetOptions& CableSet::getOptions() const { return m_impl->options; }
double CableSet::getPathLength(const State& s, int i) const { return m_impl->pathLength(s, i); }
double CableSet::getPathRate(const State& s, int i) const { return m_impl->pathRate(s, i); }
double CableSet::getTension(const State& s, int i) const {
  if (m_impl->stepped()) return m_impl->stepTensions(s).at(static_cast<size_t>(i));
  return m_impl->rigid() ? m_impl->rigidTension(s, i) : m_impl->elasticTension(s, i);
}
bool CableSet::isSlack(const State& s, int i) const {
  if (m_impl->stepped()) return !(m_impl->stepTensions(s).at(static_cast<size_t>(i)) > 0);
  return m_impl->rigid() ? !m_impl->taut(s, i) : m_impl->elasticTension(s, i) <= 0;
}
const std::vector<CableEvent>& CableSet::getEvents(const State& s) const { return m_impl->log(s); }

bool CableSet::resolve(State& s) const {
  // A tangent exit's station inside its drum has no tangent point: say so
  // now, on the initial state, rather than in the middle of a step.
  for (int i = 0; i < m_impl->n(); ++i)
    if (m_impl->cables[i].tangent_exit) {
      m_impl->system.realize(s, Stage::Position);
      m_impl->span(s, i);  // throws, naming cable i and the distances
    }
  if (!m_impl->rigid() || m_impl->stepped()) return false;
  return m_impl->resolve(s);
}

double CableSet::getLowestWitness(const State& s) const {
  if (!m_impl->rigid() || m_impl->stepped()) return std::numeric_limits<double>::infinity();
  m_impl->system.realize(s, Stage::Acceleration);
  return m_impl->lowestWitness(s);
}

std::vector<double> CableSet::solveStepImpulses(const State& s, SimTK::Vector& u, double h) const {
  if (!m_impl->stepped()) return std::vector<double>(static_cast<size_t>(m_impl->n()), 0.0);
  return m_impl->stepImpulses(s, u, h);
}

void CableSet::recordStep(State& s, const std::vector<double>& T, const std::vector<double>& closing, double t) const {
  if (!m_impl->stepped()) return;
  m_impl->recordStep(s, T, closing, t);
}

double CableSet::getWitness(const State& s, int i) const {
  if (!m_impl->rigid() || m_impl->stepped()) return std::numeric_limits<double>::infinity();
  m_impl->system.realize(s, Stage::Acceleration);
  return m_impl->witness(s, i);
}

void CableSet::watchEvaluations() const {
  m_impl->watching = m_impl->rigid() && !m_impl->stepped();
  m_impl->firstInconsistent = std::numeric_limits<double>::infinity();
}

double CableSet::getFirstInconsistentEvaluation() const { return m_impl->firstInconsistent; }

bool CableSet::resolveIfPushing(State& s) const {
  if (!m_impl->rigid() || m_impl->stepped() || !m_impl->inconsistent(s)) return false;
  m_impl->resolve(s);
  return true;
}

}  // namespace cddr::simbody
