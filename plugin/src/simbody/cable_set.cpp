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

// Multipliers of a just-captured cable sit at round-off (~1e-12 N); a
// negative value smaller than this does not make a cable slack.
constexpr double kRoundoffTension_N = 1e-9;
// A cable whose witness fired goes slack unless its tension is above this:
// the crossing is localized within 1e-9 s, over which the tension moves by
// |dT/dt| 1e-9 s < 1e-6 N for the |dT/dt| < 1e3 N/s seen in the paper runs.
constexpr double kFallingTension_N = 1e-6;
// A slack cable in contact counts as opening when d'' is below this, m/s^2:
// the acceleration a tension of kFallingTension_N gives a 1 kg mass.
constexpr double kOpeningAccel_mps2 = 1e-6;
// Touch tolerance of the slack witness, m: a slack cable counts as touching
// when its gap is below this. Far below any tracking error of interest and
// above the constraint projection tolerance of the cddr plants (1e-10 m).
constexpr double kTouchGap_m = 1e-9;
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

  bool rigid() const { return options.cable.model == CableModel::Rigid; }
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

  bool resolve(State& s, int falling) const;

 private:
  void chooseTautSet(State& s, const std::vector<int>& contact, int falling) const;
  SimTK::Vector gRow(const State& s, int i) const;
  void applyImpulse(State& s, std::vector<int>& set) const;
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

 private:
  std::shared_ptr<const CableSet::Impl> m_set;
};

// Witness of rigid cable i: its tension while taut, L0 - d + touch while
// slack. Both fall through zero when the cable changes state.
class CableWitness final : public SimTK::TriggeredEventHandler {
 public:
  CableWitness(std::shared_ptr<const CableSet::Impl> set, int cable)
      : TriggeredEventHandler(Stage::Acceleration), m_set(std::move(set)), m_i(cable) {
    getTriggerInfo().setTriggerOnRisingSignTransition(false);
    getTriggerInfo().setTriggerOnFallingSignTransition(true);
    getTriggerInfo().setRequiredLocalizationTimeWindow(1e-9);
  }
  Real getValue(const State& s) const override {
    if (m_set->taut(s, m_i)) return m_set->rigidTension(s, m_i);
    return m_set->cables[m_i].length_m - m_set->pathLength(s, m_i) + kTouchGap_m;
  }
  void handleEvent(State& s, Real, bool&) const override { m_set->resolve(s, m_set->taut(s, m_i) ? m_i : -1); }

 private:
  std::shared_ptr<const CableSet::Impl> m_set;
  int m_i;
};

}  // namespace

// ------------------------------------------------------- slack and impacts
// Brings the cables to a consistent set:
//  1. Impact: slack cables that touch (gap ~ 0) and close faster than
//     -capture speed join the taut set; one plastic, mass-weighted impulse
//     vector Lambda >= 0 removes the closing speed of every cable in the set:
//       (G M^-1 G^T) Lambda = G u,   u+ = u - M^-1 G^T Lambda,
//     and a cable whose impulse would be negative leaves the set.
//  2. Tensions: every cable now in contact (taut, or touching with no
//     closing speed) is either taut with T_i >= 0 or slack with the gap
//     opening, d_i'' <= 0. That is a linear complementarity problem in the
//     accelerations with the positive-definite matrix G M^-1 G^T, so exactly
//     one split is consistent; it is found by block principal pivoting
//     (cable_lcp.hpp), polynomial in the number of cables per iteration,
//     starting from the cables taut before. Dropping only the most negative
//     tension instead leaves cables whose gap closes again at once, and
//     several cables then chatter in an endless chain of events.
// Simbody's own velocity projection is not mass-weighted, hence step 1.
// `falling`: the cable whose tension witness just crossed zero (-1 if none).
// The witness localizes the crossing to a window, so its tension here is
// within round-off of zero on either side; it goes slack unless it is
// clearly positive.
bool CableSet::Impl::resolve(State& s, int falling) const {
  const int count = n();
  std::vector<bool> before(count);
  for (int i = 0; i < count; ++i) before[i] = taut(s, i);

  system.realize(s, Stage::Velocity);
  std::vector<int> set;
  std::vector<double> closing(count, 0.0);
  bool impact = false;
  for (int i = 0; i < count; ++i) {
    closing[i] = pathRate(s, i);
    const double gap = cables[i].length_m - pathLength(s, i);
    if (before[i]) set.push_back(i);
    else if (gap <= kTouchGap_m && closing[i] > -options.capture_speed_mps) { set.push_back(i); impact = true; }
  }
  if (impact) applyImpulse(s, set);
  for (int i = 0; i < count; ++i) {
    const bool inSet = std::find(set.begin(), set.end(), i) != set.end();
    if (inSet && !taut(s, i)) constraints[i].enable(s);
    if (!inSet && taut(s, i)) constraints[i].disable(s);
  }
  chooseTautSet(s, set, falling);
  bool changed = impact;
  for (int i = 0; i < count; ++i) {
    const bool after = taut(s, i);
    if (after == before[i]) continue;
    changed = true;
    CableEvent e;
    e.t_s = s.getTime();
    e.cable = i;
    e.kind = after ? CableEventKind::Taut : CableEventKind::Slack;
    e.impact_speed_mps = after ? std::max(0.0, closing[i]) : 0.0;
    updLog(s).push_back(e);
  }
  return changed;
}

// Step 2 above. `contact`: the cables that are taut or touching without
// closing speed. With every contact cable released, a0_i = d_i'' and
// A = G M^-1 G^T (one M^-1 product per cable); the LCP gives the taut set.
// The falling cable (its witness localized T_i = 0 within a window) is
// taut only with a tension clearly above zero, else slack and the rest
// re-solved; a slack cable whose d_i'' is within kOpeningAccel_mps2 of
// closing counts as opening.
void CableSet::Impl::chooseTautSet(State& s, const std::vector<int>& contact, int falling) const {
  const int k = static_cast<int>(contact.size());
  if (k == 0) {
    system.realize(s, Stage::Acceleration);
    return;
  }
  std::vector<bool> guess(k);
  for (int a = 0; a < k; ++a) {
    guess[a] = taut(s, contact[a]);
    if (guess[a]) constraints[contact[a]].disable(s);
  }
  system.realize(s, Stage::Acceleration);
  Eigen::VectorXd a0(k);
  std::vector<SimTK::Vector> G(k), MinvGt(k);
  for (int a = 0; a < k; ++a) {
    a0[a] = pathAcceleration(s, contact[a]);
    G[a] = gRow(s, contact[a]);
    matter.multiplyByMInv(s, G[a], MinvGt[a]);
  }
  Eigen::MatrixXd A(k, k);
  for (int a = 0; a < k; ++a)
    for (int c = 0; c < k; ++c) A(a, c) = dotProduct(G[a], MinvGt[c]);
  A = 0.5 * (A + A.transpose()).eval();  // symmetric to round-off
  if (std::none_of(guess.begin(), guess.end(), [](bool b) { return b; })) guess.assign(k, true);
  detail::CableLcpResult lcp = detail::solveCableLcp(A, a0, kRoundoffTension_N, kOpeningAccel_mps2, {}, guess);
  const auto fallingAt = std::find(contact.begin(), contact.end(), falling);
  if (fallingAt != contact.end()) {
    const auto f = static_cast<size_t>(fallingAt - contact.begin());
    if (lcp.taut[f] && lcp.T[static_cast<Eigen::Index>(f)] < kFallingTension_N) {
      std::vector<bool> forced(k, false);
      forced[f] = true;
      lcp = detail::solveCableLcp(A, a0, kRoundoffTension_N, kOpeningAccel_mps2, forced, lcp.taut);
    }
  }
  // lcp.solved is false only if pivoting did not terminate, which Murty's
  // rule excludes for a positive definite A; the set it ends with is used.
  for (int a = 0; a < k; ++a)
    if (lcp.taut[a]) constraints[contact[a]].enable(s);
  system.realize(s, Stage::Acceleration);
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

void CableSet::Impl::applyImpulse(State& s, std::vector<int>& set) const {
  for (int attempt = 0; attempt <= static_cast<int>(set.size()) && !set.empty(); ++attempt) {
    const int k = static_cast<int>(set.size());
    std::vector<SimTK::Vector> G(k), MinvGt(k);
    for (int a = 0; a < k; ++a) {
      G[a] = gRow(s, set[a]);
      matter.multiplyByMInv(s, G[a], MinvGt[a]);
    }
    Eigen::MatrixXd A(k, k);
    Eigen::VectorXd b(k);
    const SimTK::Vector& u = s.getU();
    for (int a = 0; a < k; ++a) {
      b[a] = dotProduct(G[a], u);
      for (int c = 0; c < k; ++c) A(a, c) = dotProduct(G[a], MinvGt[c]);
    }
    const Eigen::VectorXd Lambda = A.ldlt().solve(b);
    int negative = -1;
    // A negative impulse would pull a cable apart from its anchor side; it
    // is dropped unless the separation it prevents is below the capture
    // speed (Lambda_a A_aa is the speed change the impulse makes).
    for (int a = 0; a < k; ++a)
      if (Lambda[a] * A(a, a) < -options.capture_speed_mps && (negative < 0 || Lambda[a] < Lambda[negative]))
        negative = a;
    if (negative >= 0) {  // that cable would push: it leaves the set
      set.erase(set.begin() + negative);
      continue;
    }
    SimTK::Vector uNew = u;
    for (int a = 0; a < k; ++a) uNew -= Lambda[a] * MinvGt[a];
    s.updU() = uNew;
    system.realize(s, Stage::Velocity);
    return;
  }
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
    set.system.addEventHandler(new CableWitness(m_impl, i));
  }
  return i;
}

int CableSet::getNumCables() const { return m_impl->n(); }
const Cable& CableSet::getCable(int i) const { return m_impl->cables.at(static_cast<size_t>(i)); }
const CableSetOptions& CableSet::getOptions() const { return m_impl->options; }
double CableSet::getPathLength(const State& s, int i) const { return m_impl->pathLength(s, i); }
double CableSet::getPathRate(const State& s, int i) const { return m_impl->pathRate(s, i); }
double CableSet::getTension(const State& s, int i) const {
  return m_impl->rigid() ? m_impl->rigidTension(s, i) : m_impl->elasticTension(s, i);
}
bool CableSet::isSlack(const State& s, int i) const {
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
  if (!m_impl->rigid()) return false;
  return m_impl->resolve(s, -1);
}

bool CableSet::resolveIfPushing(State& s) const {
  if (!m_impl->rigid()) return false;
  m_impl->system.realize(s, Stage::Acceleration);
  for (int i = 0; i < m_impl->n(); ++i)
    if (m_impl->taut(s, i) && m_impl->rigidTension(s, i) < -kRoundoffTension_N) {
      m_impl->resolve(s, -1);
      return true;
    }
  return false;
}

double TensionDipGuard::nextStepLimit(const State& s) {
  constexpr double kNoLimit = std::numeric_limits<double>::infinity();
  if (m_cables->getOptions().cable.model != CableModel::Rigid) return kNoLimit;
  const double t = s.getTime();
  if (m_kept > 0 && t == m_t) return m_limit;
  const int n = m_cables->getNumCables();
  m_lastTension.swap(m_tension);
  m_lastT = m_t;
  m_tension.resize(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i)
    m_tension[static_cast<size_t>(i)] = m_cables->isSlack(s, i) ? kNoLimit : m_cables->getTension(s, i);
  m_t = t;
  m_kept = std::min(m_kept + 1, 2);
  m_limit = kNoLimit;
  if (m_kept < 2) return m_limit;
  const double h = m_t - m_lastT;
  for (size_t i = 0; i < m_tension.size(); ++i) {
    const double T1 = m_tension[i], T0 = m_lastTension[i];
    if (!std::isfinite(T1) || !std::isfinite(T0) || T1 <= 0 || T1 >= T0) continue;
    m_limit = std::min(m_limit, std::max(kMinStep_s, 0.5 * T1 * h / (T0 - T1)));  // T1 / (fall rate) / 2
  }
  return m_limit;
}

}  // namespace cddr::simbody
