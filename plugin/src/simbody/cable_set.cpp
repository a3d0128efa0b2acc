// The unilateral cable set; see cddr/simbody/cable_set.hpp for the model.
//
// This file deliberately does not say `using namespace SimTK`: Simbody's
// catch-all comparison operator templates then capture Eigen expressions.
#include "cddr/simbody/cable_set.hpp"

#include "../cable_lcp.hpp"
#include "../format.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cddr::simbody {
namespace {

using SimTK::MobilizedBody;
using SimTK::MobilizerQIndex;
using SimTK::MobilizerUIndex;
using SimTK::Real;
using SimTK::Stage;
using SimTK::State;
using SimTK::Vec3;

double dotProduct(const SimTK::Vector& a, const SimTK::Vector& b) {
  double sum = 0;
  for (int i = 0; i < a.size(); ++i) sum += a[i] * b[i];
  return sum;
}

// The tolerances of the complementarity model (resolve()). A tension above
// -kRoundoffTension_N counts as >= 0: the multipliers of a cable set solve a
// well-conditioned system to ~1e-13 N at tensions of 10-100 N.
constexpr double kRoundoffTension_N = 1e-10;
// The witness of a taut cable is T + kTensionWitness_N: above the LCP's
// round-off (so it starts positive after resolve()) and below the promised
// floor of 1e-9 N on every reported tension.
constexpr double kTensionWitness_N = 5e-10;
// A slack cable at its length counts as opening when d'' is below this,
// m/s^2: round-off of accelerations of up to 1e3 m/s^2.
constexpr double kOpeningAccel_mps2 = 1e-9;
// Speeds below this are zero at an impact, m/s: above the velocity error
// the integrator's projection leaves (its tolerance 1e-10 of ~1 m/s).
constexpr double kClosingSpeed_mps = 1e-9;
// Round-off of an impulse, N s (kRoundoffTension_N over ~1 ms).
constexpr double kRoundoffImpulse_Ns = 1e-13;
// Contact distance, m: a slack cable whose gap is below this is at its
// length. Far below any tracking error of interest and above the projection
// tolerance below.
constexpr double kContactGap_m = 1e-9;
// Cables at their length are projected onto it to this, m (the plants'
// constraint tolerance).
constexpr double kProjectionTolerance_m = 1e-10;
// A tangent exit's pin axis is +-z when its z component is within this of
// 1: the round-off of a rotation matrix built from angles (~1e-16).
constexpr double kAxisTolerance = 1e-12;

// ------------------------------------------------------------- free span
// The exit of cable c in cddr/pulley_exit.hpp's terms (Ground's x-y plane).
CableExit exitOf(const Cable& c) {
  CableExit e;
  e.exit = c.tangent_exit ? Exit::Tangent : Exit::Center;
  e.centre_m = Vec2(c.anchor_G[0], c.anchor_G[1]);
  e.radius_m = c.radius_m;
  e.wrap = c.wrap;
  e.reference = Vec2(c.phi_reference_G[0], c.phi_reference_G[1]);
  return e;
}

// The cable between its exit and the station p (in Ground, m).
struct Span {
  Real L;    // path length without the pulley's take-up: |p - A|, or l + r phi (tangent exit), m
  Real l;    // free length |p - E|, m
  Real arc;  // r phi, the wrapped arc (0 for the centre exit), m
  Vec3 u;    // unit vector from the exit point to p; dL/dp = u^T
};

// Centre exit (at A): today's arithmetic, operation for operation
// (bit-identical runs). Tangent exit: the geometry module on the x and y of
// p; a station inside the drum is an error naming cable `i` (0-based).
Span spanOf(const CableExit& exit, const Vec3& A, const Vec3& p, int i) {
  if (exit.exit == Exit::Center) {
    const Vec3 d = p - A;
    const Real L = d.norm();
    return Span{L, L, 0.0, d / L};
  }
  try {
    const ExitGeometry g = exitGeometry(exit, Vec2(p[0], p[1]));
    return Span{g.L_m, g.l_m, g.L_m - g.l_m, Vec3(g.u.x(), g.u.y(), 0)};
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("cable set: cable " + std::to_string(i + 1) + ": tangent exit: " + e.what());
  }
}

// (du/dt) . v = (|v|^2 - (u . v)^2) / l for the station moving at v, m/s^2:
// the part of d2L/dt2 that is not u . a. The tangent exit sees only v's
// components in the drum's plane.
Real bendingTerm(const CableExit& exit, const Span& span, const Vec3& v) {
  const Vec3 w = exit.exit == Exit::Tangent ? Vec3(v[0], v[1], 0) : v;
  const Real uw = SimTK::dot(span.u, w);
  return (w.normSqr() - uw * uw) / span.l;
}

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

// ------------------------------------------------------------------- state
class CableSet::Impl {
 public:
  Impl(SimTK::MultibodySystem& system, SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
       const CableSetOptions& options)
      : system(system), matter(matter), forces(forces), options(options) {}

  SimTK::MultibodySystem& system;
  SimTK::SimbodyMatterSubsystem& matter;
  SimTK::GeneralForceSubsystem& forces;
  CableSetOptions options;
  std::vector<Cable> cables;
  std::vector<CableExit> exits;                // exitOf(cables[i])
  std::vector<SimTK::Constraint> constraints;  // rigid model only
  mutable SimTK::DiscreteVariableIndex logIndex;  // set once in realizeTopology
  mutable SimTK::DiscreteVariableIndex stepIndex;  // time stepping: the last step's tensions (ditto)

  bool rigid() const { return options.cable.model == CableModel::Rigid; }
  // Rigid cables carried by a CableTimeStepper's impulses.
  bool stepped() const { return rigid() && options.method == RigidCableMethod::TimeStepping; }
  const std::vector<double>& stepTensions(const State& s) const {
    return SimTK::Value<std::vector<double>>::downcast(forces.getDiscreteVariable(s, stepIndex)).get();
  }
  int n() const { return static_cast<int>(cables.size()); }

  Vec3 station(const State& s, int i) const {
    return cables[i].body.findStationLocationInGround(s, cables[i].station_B);
  }
  Vec3 stationVelocity(const State& s, int i) const {
    return cables[i].body.findStationVelocityInGround(s, cables[i].station_B);
  }
  double beta(const State& s, int i) const { return cables[i].pulley.getOneQ(s, MobilizerQIndex(0)); }
  double betaRate(const State& s, int i) const { return cables[i].pulley.getOneU(s, MobilizerUIndex(0)); }

  Span span(const State& s, int i) const { return spanOf(exits[i], cables[i].anchor_G, station(s, i), i); }

  // d_i = L_i(p) + r_i beta_i (L_i = |p - A_i| for the centre exit) and its rate.
  double pathLength(const State& s, int i) const { return span(s, i).L + cables[i].radius_m * beta(s, i); }
  double pathRate(const State& s, int i) const {
    return SimTK::dot(span(s, i).u, stationVelocity(s, i)) + cables[i].radius_m * betaRate(s, i);
  }
  // dd_i/dt^2 = u.a + (|v|^2 - (u.v)^2) / l + r betadd (needs Acceleration).
  double pathAcceleration(const State& s, int i) const {
    const Span sp = span(s, i);
    const Vec3 a = cables[i].body.findStationAccelerationInGround(s, cables[i].station_B);
    return SimTK::dot(sp.u, a) + bendingTerm(exits[i], sp, stationVelocity(s, i)) +
           cables[i].radius_m * cables[i].pulley.getOneUDot(s, MobilizerUIndex(0));
  }
  // Tension from the constraint multiplier; the subsystem-index overload is
  // the one that works inside an Acceleration-stage event witness.
  double rigidTension(const State& s, int i) const {
    if (constraints[i].isDisabled(s)) return 0.0;
    SimTK::MultiplierIndex px0, vx0, ax0;
    constraints[i].getIndexOfMultipliersInUse(s, px0, vx0, ax0);
    return s.getMultipliers(matter.getMySubsystemIndex())[px0];
  }
  // Tension-only elastic cable: T = max(0, EA / l (d - L0) + c_a d'), d > L0.
  double elasticTension(const State& s, int i) const {
    const double stretch = pathLength(s, i) - cables[i].length_m;
    if (stretch <= 0) return 0.0;
    const double k = options.cable.stiffness_EA_N / std::max(freeLength(s, i), 1e-6);  // N/m
    return std::max(0.0, k * stretch + options.cable.damping_Nspm * pathRate(s, i));
  }
  // The unstretched free span l_i = L0_i - r_i beta_i - r_i phi_i, m (phi = 0
  // for the centre exit): only the free span stretches.
  double freeLength(const State& s, int i) const {
    if (!cables[i].tangent_exit) return cables[i].length_m - cables[i].radius_m * beta(s, i);
    return cables[i].length_m - cables[i].radius_m * beta(s, i) - span(s, i).arc;
  }
  bool taut(const State& s, int i) const { return !constraints[i].isDisabled(s); }

  const std::vector<CableEvent>& log(const State& s) const {
    return SimTK::Value<std::vector<CableEvent>>::downcast(forces.getDiscreteVariable(s, logIndex)).get();
  }
  std::vector<CableEvent>& updLog(State& s) const {
    return SimTK::Value<std::vector<CableEvent>>::updDowncast(forces.updDiscreteVariable(s, logIndex)).upd();
  }

  // The lowest witness over the rigid cables (Stage::Acceleration).
  double lowestWitness(const State& s) const {
    double lowest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < n(); ++i) lowest = std::min(lowest, witness(s, i));
    return lowest;
  }
  // The stepping loop's watch over the evaluations (watchEvaluations()):
  // the earliest time of an evaluation with a witness below zero. Not part
  // of any State.
  mutable bool watching = false;
  mutable double firstInconsistent = std::numeric_limits<double>::infinity();

  // The event witness of rigid cable i (see CableWitness).
  double witness(const State& s, int i) const {
    if (taut(s, i)) return rigidTension(s, i) + kTensionWitness_N;
    return cables[i].length_m - pathLength(s, i) + kContactGap_m;
  }
  // Whether the taut set of s is not the complementarity one at s: a taut
  // cable pulls with T < 0, or a slack cable at its length closes (a torque
  // step that the witnesses, continuous in time, cannot see). Acceleration.
  bool inconsistent(const State& s) const;

  bool resolve(State& s) const;
  std::vector<double> stepImpulses(const State& s, SimTK::Vector& u, double h) const;
  void recordStep(State& s, const std::vector<double>& T, const std::vector<double>& closing, double t) const;

 private:
  struct ContactMatrix {
    std::vector<SimTK::Vector> G, MinvGt;  // rows G_i, and M^-1 G_i^T
    Eigen::MatrixXd A;                     // G M^-1 G^T
  };
  ContactMatrix contactMatrix(const State& s, const std::vector<int>& set) const;
  void setEnabled(State& s, const std::vector<int>& on) const;
  void projectContacts(State& s, const std::vector<int>& contact) const;
  bool applyImpact(State& s, std::vector<int>& contact, std::vector<double>& impulse) const;
  std::vector<bool> tautSet(State& s, const std::vector<int>& contact) const;
  SimTK::Vector gRow(const State& s, int i) const;
};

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

// ------------------------------------------------------- slack and impacts
// The complementarity model of the rigid cables (README, "The slack model").
// C is the set of cables at their length: taut, or slack with gap
// g_i = L0_i - d_i <= kContactGap_m. With G_C the rows d(d_i)/dt = G_i u and
// A = G_C M^-1 G_C^T (positive definite):
//  1. Contact positions: the cables of C are projected onto their length (a
//     correction below kContactGap_m), so that each slack cable's gap
//     witness starts positive.
//  2. Impact (velocity level), if a cable of C closes, v_i = G_i u >
//     kClosingSpeed_mps: the impulses Lambda solve
//        Lambda >= 0,  s = A Lambda - v >= 0,  Lambda^T s = 0,
//     u+ = u - M^-1 G_C^T Lambda: plastic (a cable that pulls ends at zero
//     closing speed), mass-weighted. A cable that separates (s_i >
//     kClosingSpeed_mps) leaves C.
//     Zeno rule (capture): a cable of C that the impulses would leave
//     separating slower than the capture speed, s_i <= v_c, and that the
//     tensions of step 3 would then hold taut at zero speed, is captured:
//     its s_i = 0 is imposed with the others (Lambda_i of either sign, in a
//     mixed LCP). Without it, such a cable comes back within 2 s_i / d_i''
//     and the impacts accumulate (seen: thousands in a millisecond). A
//     captured cable must carry tension afterwards; one that step 3 makes
//     slack is released and the impact solved again, so a cable that would
//     have separated for good keeps its separation speed.
//     Either way Lambda^T (A Lambda - v) = 0, so the impact never gains
//     energy: KE+ - KE = -Lambda^T v + 1/2 Lambda^T A Lambda
//                      = -1/2 Lambda^T A Lambda <= 0,
//     and the capture removes at most 1/2 s_K^T A_KK^-1 s_K, the separation
//     energy that the plastic re-impact would take.
//  3. Tensions (acceleration level): with a0_i = d_i'' at T = 0,
//        T >= 0,  w = A T - a0 >= 0,  T^T w = 0
//     (w_i = -d_i'', the gap's opening acceleration); unique for positive
//     definite A, solved by block principal pivoting (cable_lcp.hpp). A cable
//     is taut with T_i >= 0 or slack with its gap opening.
// Several cables that change at one instant, slackening and tightening, are
// one problem, never a sequence of handlers. Returns whether it changed s.
bool CableSet::Impl::resolve(State& s) const {
  const int count = n();
  std::vector<bool> before(count);
  for (int i = 0; i < count; ++i) before[i] = taut(s, i);

  system.realize(s, Stage::Position);
  std::vector<int> contact;
  for (int i = 0; i < count; ++i)
    if (before[i] || cables[i].length_m - pathLength(s, i) <= kContactGap_m) contact.push_back(i);
  setEnabled(s, contact);
  projectContacts(s, contact);
  system.realize(s, Stage::Velocity);
  std::vector<double> closing(count, 0.0), impulse(count, 0.0);
  for (int i = 0; i < count; ++i) closing[i] = pathRate(s, i);
  const bool impact = applyImpact(s, contact, impulse);
  setEnabled(s, contact);
  const std::vector<bool> tautAfter = tautSet(s, contact);
  for (int a = 0; a < static_cast<int>(contact.size()); ++a)
    if (!tautAfter[a]) constraints[contact[a]].disable(s);
  system.realize(s, Stage::Acceleration);
  bool changed = impact;
  for (int i = 0; i < count; ++i) {
    const bool after = taut(s, i);
    // A slack cable that takes an impulse tightens; it may then open again
    // at once (a taut and a slack event at the same time).
    const bool tightened = !before[i] && (after || impulse[i] > 0.0);
    if (tightened) {
      updLog(s).push_back(CableEvent{s.getTime(), i, CableEventKind::Taut, std::max(0.0, closing[i])});
      changed = true;
    }
    if ((before[i] || tightened) && !after) {
      updLog(s).push_back(CableEvent{s.getTime(), i, CableEventKind::Slack, 0.0});
      changed = true;
    }
  }
  return changed;
}

// G rows of `set` and the k x k matrix A = G M^-1 G^T (one M^-1 product per
// cable), symmetric to round-off. Needs Stage::Position.
CableSet::Impl::ContactMatrix CableSet::Impl::contactMatrix(const State& s, const std::vector<int>& set) const {
  const int k = static_cast<int>(set.size());
  ContactMatrix m;
  m.G.resize(k);
  m.MinvGt.resize(k);
  for (int a = 0; a < k; ++a) {
    m.G[a] = gRow(s, set[a]);
    matter.multiplyByMInv(s, m.G[a], m.MinvGt[a]);
  }
  m.A.resize(k, k);
  for (int a = 0; a < k; ++a)
    for (int c = 0; c < k; ++c) m.A(a, c) = dotProduct(m.G[a], m.MinvGt[c]);
  m.A = 0.5 * (m.A + m.A.transpose()).eval();
  return m;
}

// Exactly the cables of `on` enabled.
void CableSet::Impl::setEnabled(State& s, const std::vector<int>& on) const {
  for (int i = 0; i < n(); ++i) {
    const bool wanted = std::find(on.begin(), on.end(), i) != on.end();
    if (wanted && !taut(s, i)) constraints[i].enable(s);
    if (!wanted && taut(s, i)) constraints[i].disable(s);
  }
}

// Step 1 above: the enabled constraints are those of `contact`.
void CableSet::Impl::projectContacts(State& s, const std::vector<int>& contact) const {
  system.realize(s, Stage::Position);
  bool off = false;
  for (int i : contact) off = off || std::abs(cables[i].length_m - pathLength(s, i)) > kProjectionTolerance_m;
  if (!off) return;
  system.projectQ(s, kProjectionTolerance_m);
  system.realize(s, Stage::Position);
}

// Step 2 above, at a state realized through Velocity. `contact` loses the
// cables that separate; impulse[i] gets Lambda_i, N s. Returns whether
// there was an impact (u changed).
bool CableSet::Impl::applyImpact(State& s, std::vector<int>& contact, std::vector<double>& impulse) const {
  const int k = static_cast<int>(contact.size());
  Eigen::VectorXd v(k);
  bool closes = false;
  for (int a = 0; a < k; ++a) {
    v[a] = pathRate(s, contact[a]);
    closes = closes || v[a] > kClosingSpeed_mps;
  }
  if (!closes) {
    // No impact: a cable opening faster than the velocity tolerance is
    // leaving its length.
    std::vector<int> staying;
    for (int a = 0; a < k; ++a)
      if (v[a] >= -kClosingSpeed_mps) staying.push_back(contact[a]);
    contact.swap(staying);
    return false;
  }
  const ContactMatrix m = contactMatrix(s, contact);
  const SimTK::Vector u0 = s.getU();
  std::vector<bool> guess(k), captured(k, false);
  for (int a = 0; a < k; ++a) guess[a] = v[a] > 0;
  detail::CableLcpResult lcp = detail::solveCableLcp(m.A, v, kRoundoffImpulse_Ns, kClosingSpeed_mps, {}, guess);
  for (int a = 0; a < k; ++a)
    captured[a] = lcp.w[a] > kClosingSpeed_mps && lcp.w[a] <= options.capture_speed_mps;
  // Impose the impulses of `lcp`; `stays[a]`: cable a is still at its length.
  std::vector<bool> stays(k);
  auto apply = [&]() {
    SimTK::Vector u = u0;
    for (int a = 0; a < k; ++a) {
      impulse[contact[a]] = lcp.T[a];
      if (lcp.T[a] != 0.0) u -= lcp.T[a] * m.MinvGt[a];
      stays[a] = captured[a] || lcp.w[a] <= kClosingSpeed_mps;
    }
    s.updU() = u;
    system.realize(s, Stage::Velocity);
  };
  for (int round = 0; round <= k; ++round) {
    if (std::find(captured.begin(), captured.end(), true) != captured.end())
      lcp = detail::solveCableLcp(m.A, v, kRoundoffImpulse_Ns, kClosingSpeed_mps, {}, lcp.taut, captured);
    apply();
    if (std::find(captured.begin(), captured.end(), true) == captured.end()) break;
    // A captured cable must carry tension at zero speed (step 3), or it is
    // released with its separation speed.
    std::vector<int> at;
    for (int a = 0; a < k; ++a)
      if (stays[a]) at.push_back(contact[a]);
    setEnabled(s, at);
    const std::vector<bool> holds = tautSet(s, at);
    bool released = false;
    for (size_t b = 0; b < at.size(); ++b) {
      const auto a = static_cast<size_t>(std::find(contact.begin(), contact.end(), at[b]) - contact.begin());
      if (captured[a] && !holds[b]) captured[a] = false, released = true;
    }
    if (!released) break;
    lcp = detail::solveCableLcp(m.A, v, kRoundoffImpulse_Ns, kClosingSpeed_mps, {}, guess);
    for (int a = 0; a < k; ++a) captured[a] = captured[a] && lcp.w[a] > kClosingSpeed_mps;
  }
  std::vector<int> staying;
  for (int a = 0; a < k; ++a)
    if (stays[a]) staying.push_back(contact[a]);
  contact.swap(staying);
  return true;
}

// Step 3 above: which cables of `contact` (enabled on entry; left so) are
// taut. Leaves s realized through Stage::Acceleration with every contact
// cable disabled.
std::vector<bool> CableSet::Impl::tautSet(State& s, const std::vector<int>& contact) const {
  const int k = static_cast<int>(contact.size());
  if (k == 0) return {};
  for (int i : contact) constraints[i].disable(s);
  system.realize(s, Stage::Acceleration);
  Eigen::VectorXd a0(k);
  for (int a = 0; a < k; ++a) a0[a] = pathAcceleration(s, contact[a]);
  const ContactMatrix m = contactMatrix(s, contact);
  const detail::CableLcpResult lcp = detail::solveCableLcp(m.A, a0, kRoundoffTension_N, kOpeningAccel_mps2);
  // lcp.solved is false only if pivoting did not terminate, which Murty's
  // rule excludes for a positive definite A; the set it ends with is used.
  for (int i : contact) constraints[i].enable(s);
  return lcp.taut;
}

// ------------------------------------------------------------- time stepping
// The impulses of one step of h (Stewart and Trinkle's velocity-level
// complementarity step, with Anitescu and Potra's linearized gap): at the
// step's start q (Stage::Position), with `u` the end velocity that the
// applied forces alone give, the impulses P >= 0 satisfy, for every rigid
// cable,
//     w = g / h - G (u - M^-1 G^T P) >= 0,   P >= 0,   P^T w = 0,
// with g_i = L0_i - d_i(q) the gap: a cable ends the step no longer than
// L0 to first order, pulls only if it is then at its length, and never
// pushes. A cable that arrives closing is stopped plastically (its impulse
// is the impact), and drift below its length is pulled back within the
// step. The problem is over the cables that could bind: those the free
// velocity would close (w_i <= 0), then any that the others' impulses
// close, until none does. `u` becomes u - M^-1 G^T P. Returns P, N s.
std::vector<double> CableSet::Impl::stepImpulses(const State& s, SimTK::Vector& u, double h) const {
  const int count = n();
  std::vector<double> P(count, 0.0);
  std::vector<double> g(count);
  std::vector<SimTK::Vector> G(count);
  for (int i = 0; i < count; ++i) {
    g[i] = cables[i].length_m - pathLength(s, i);
    G[i] = gRow(s, i);
  }
  auto opening = [&](int i, const SimTK::Vector& v) { return g[i] / h - dotProduct(G[i], v); };
  std::vector<int> set;
  for (int i = 0; i < count; ++i)
    if (opening(i, u) <= 0) set.push_back(i);
  const SimTK::Vector uFree = u;
  for (int round = 0; round <= count && !set.empty(); ++round) {
    const int k = static_cast<int>(set.size());
    const ContactMatrix m = contactMatrix(s, set);
    Eigen::VectorXd b(k);
    for (int a = 0; a < k; ++a) b[a] = -opening(set[a], uFree);
    const detail::CableLcpResult lcp = detail::solveCableLcp(m.A, b, kRoundoffImpulse_Ns, kClosingSpeed_mps);
    u = uFree;
    std::fill(P.begin(), P.end(), 0.0);
    for (int a = 0; a < k; ++a)
      if (lcp.T[a] > 0) {
        P[set[a]] = lcp.T[a];
        u -= lcp.T[a] * m.MinvGt[a];
      }
    bool grown = false;
    for (int i = 0; i < count; ++i)
      if (std::find(set.begin(), set.end(), i) == set.end() && opening(i, u) < -kClosingSpeed_mps) {
        set.push_back(i);
        grown = true;
      }
    if (!grown) break;
  }
  return P;
}

// The step's tensions T (N, >= 0) into `s` (getTension, isSlack), and the
// cables that began or stopped pulling logged at time t, a tightening with
// its closing speed before the step (`closing`, m/s; empty: log nothing).
void CableSet::Impl::recordStep(State& s, const std::vector<double>& T, const std::vector<double>& closing,
                                double t) const {
  std::vector<double>& now =
      SimTK::Value<std::vector<double>>::updDowncast(forces.updDiscreteVariable(s, stepIndex)).upd();
  for (int i = 0; i < n(); ++i) {
    const bool was = now[i] > 0, is = T[i] > 0;
    if (closing.empty()) continue;  // no events: the start's tensions
    if (is && !was) updLog(s).push_back(CableEvent{t, i, CableEventKind::Taut, std::max(0.0, closing[i])});
    if (was && !is) updLog(s).push_back(CableEvent{t, i, CableEventKind::Slack, 0.0});
  }
  now = T;
}

// G row of cable i over all mobilities (dd_i/dt = G_i u): J_p^T u_i for the
// station's Jacobian J_p, plus r_i on its pulley's mobility.
SimTK::Vector CableSet::Impl::gRow(const State& s, int i) const {
  SimTK::Vector g(s.getNU(), 0.0);
  matter.multiplyByStationJacobianTranspose(s, cables[i].body.getMobilizedBodyIndex(), cables[i].station_B,
                                            span(s, i).u, g);
  g[cables[i].pulley.getFirstUIndex(s)] += cables[i].radius_m;
  return g;
}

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

bool CableSet::Impl::inconsistent(const State& s) const {
  system.realize(s, Stage::Acceleration);
  for (int i = 0; i < n(); ++i) {
    if (taut(s, i)) {
      if (rigidTension(s, i) < -kRoundoffTension_N) return true;
    } else if (cables[i].length_m - pathLength(s, i) <= kContactGap_m &&
               (pathRate(s, i) > kClosingSpeed_mps || pathAcceleration(s, i) > kOpeningAccel_mps2)) {
      return true;
    }
  }
  return false;
}

}  // namespace cddr::simbody
