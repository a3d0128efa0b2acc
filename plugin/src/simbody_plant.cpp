// The Simbody model of the CDDR; see simbody_plant.hpp for the conventions.
//
// This file deliberately does not say `using namespace SimTK`: Simbody's
// catch-all comparison operator templates then capture Eigen expressions.
#include "cddr/simbody_plant.hpp"

#include "cable_lcp.hpp"
#include "run_clock.hpp"

#include <Simbody.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

namespace cddr {
namespace {

using SimTK::MobilizedBody;
using SimTK::MobilizerQIndex;
using SimTK::MobilizerUIndex;
using SimTK::Real;
using SimTK::Stage;
using SimTK::State;
using SimTK::Vec3;

Vec3 toVec3(const Vec2& v) { return Vec3(v.x(), v.y(), 0); }
Vec2 toVec2(const Vec3& v) { return Vec2(v[0], v[1]); }

double dotProduct(const SimTK::Vector& a, const SimTK::Vector& b) {
  double sum = 0;
  for (int i = 0; i < a.size(); ++i) sum += a[i] * b[i];
  return sum;
}

// ------------------------------------------------------------------ cables
// The rigid cable while taut: perr = |p - A| + r beta - L0 = 0 (holonomic).
// Its multiplier is the tension: Simbody applies -G^T lambda, so the mass is
// pulled by -lambda u towards the anchor and the pulley feels -r lambda.
//
// The pulley enters as a constrained *body*, not a constrained mobilizer: its
// Pin turns about Ground's z axis, so beta' = w_z and the generalized force
// r lambda is the body torque r lambda z. Same G, same multipliers, but
// Simbody then needs no q-to-u force conversions (N^-T) and no qdot = N u
// products in every evaluation of the multipliers, which in this Simbody
// build cost more than the rest of the constraint.
class RigidCableConstraint final : public SimTK::Constraint::Custom::Implementation {
 public:
  RigidCableConstraint(SimTK::SimbodyMatterSubsystem& matter, const MobilizedBody& mass,
                       const MobilizedBody& pulley, const Vec3& anchor, Real radius, Real L0)
      : Implementation(matter, 1, 0, 0), m_pulleyMobod(pulley), m_anchor(anchor), m_r(radius), m_L0(L0) {
    // Ground is a constrained body so that the ancestor frame A is Ground.
    m_ground = addConstrainedBody(matter.Ground());
    m_mass = addConstrainedBody(mass);
    m_pulley = addConstrainedBody(pulley);
  }
  Implementation* clone() const override { return new RigidCableConstraint(*this); }

  void calcPositionErrors(const State& s, const SimTK::Array_<SimTK::Transform, SimTK::ConstrainedBodyIndex>& X_AB,
                          const SimTK::Array_<Real, SimTK::ConstrainedQIndex>&,
                          SimTK::Array_<Real>& perr) const override {
    const Vec3 d = getBodyOriginLocation(X_AB, m_mass) - m_anchor;
    perr[0] = d.norm() + m_r * m_pulleyMobod.getOneQ(s, MobilizerQIndex(0)) - m_L0;
  }
  void calcPositionDotErrors(const State& s, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& V_AB,
                             const SimTK::Array_<Real, SimTK::ConstrainedQIndex>&,
                             SimTK::Array_<Real>& pverr) const override {
    const Vec3 d = getBodyOriginLocationFromState(s, m_mass) - m_anchor;
    const Vec3 u = d / d.norm();
    pverr[0] = SimTK::dot(u, getBodyOriginVelocity(V_AB, m_mass)) + m_r * getBodyAngularVelocity(V_AB, m_pulley)[2];
  }
  void calcPositionDotDotErrors(const State& s, const SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& A_AB,
                                const SimTK::Array_<Real, SimTK::ConstrainedQIndex>&,
                                SimTK::Array_<Real>& paerr) const override {
    const Vec3 d = getBodyOriginLocationFromState(s, m_mass) - m_anchor;
    const Real L = d.norm();
    const Vec3 u = d / L;
    const Vec3 v = getBodyOriginVelocityFromState(s, m_mass);
    const Real uv = SimTK::dot(u, v);
    // d2/dt2 |d| = u.a + (|v|^2 - (u.v)^2) / L
    paerr[0] = SimTK::dot(u, getBodyOriginAcceleration(A_AB, m_mass)) + (v.normSqr() - uv * uv) / L +
               m_r * getBodyAngularAcceleration(A_AB, m_pulley)[2];
  }
  void addInPositionConstraintForces(const State& s, const SimTK::Array_<Real>& multipliers,
                                     SimTK::Array_<SimTK::SpatialVec, SimTK::ConstrainedBodyIndex>& bodyForcesInA,
                                     SimTK::Array_<Real, SimTK::ConstrainedQIndex>&) const override {
    const Vec3 d = getBodyOriginLocationFromState(s, m_mass) - m_anchor;
    const Real lambda = multipliers[0];
    addInStationForce(s, m_mass, Vec3(0), lambda * d / d.norm(), bodyForcesInA);  // G^T lambda
    addInBodyTorque(s, m_pulley, Vec3(0, 0, lambda * m_r), bodyForcesInA);
  }

 private:
  MobilizedBody m_pulleyMobod;
  Vec3 m_anchor;
  Real m_r, m_L0;
  SimTK::ConstrainedBodyIndex m_ground, m_mass, m_pulley;
};

// The robot in one Simbody system: its mobilized bodies (the mass, one pulley
// per cable) and rigid cable constraints, with readers of the state in the
// paper's terms. Shared by the force elements and event handlers of the run.
struct RobotBodies {
  const Robot* robot = nullptr;
  SimTK::SimbodyMatterSubsystem* matter = nullptr;
  MobilizedBody mass;
  std::vector<MobilizedBody> pulleys;
  std::vector<SimTK::Constraint> cables;  // rigid model only

  Vec2 position(const State& s) const { return toVec2(mass.getBodyOriginLocation(s)); }
  Vec2 velocity(const State& s) const { return toVec2(mass.getBodyOriginVelocity(s)); }
  VecN angles(const State& s) const {
    VecN b(pulleys.size());
    for (size_t i = 0; i < pulleys.size(); ++i) b[i] = pulleys[i].getOneQ(s, MobilizerQIndex(0));
    return b;
  }
  VecN rates(const State& s) const {
    VecN b(pulleys.size());
    for (size_t i = 0; i < pulleys.size(); ++i) b[i] = pulleys[i].getOneU(s, MobilizerUIndex(0));
    return b;
  }
  // d_i = |X - A_i| + r_i beta_i and its rate.
  double pathLength(const State& s, int i) const {
    return (position(s) - robot->params().anchors_m[i]).norm() +
           robot->radii()[i] * pulleys[i].getOneQ(s, MobilizerQIndex(0));
  }
  double pathRate(const State& s, int i) const {
    const Vec2 d = position(s) - robot->params().anchors_m[i];
    return d.normalized().dot(velocity(s)) + robot->radii()[i] * pulleys[i].getOneU(s, MobilizerUIndex(0));
  }
  // dd_i/dt^2 = u.Xdd + (|Xd|^2 - (u.Xd)^2) / L + r betadd (needs Acceleration).
  double pathAcceleration(const State& s, int i) const {
    const Vec2 d = position(s) - robot->params().anchors_m[i];
    const double L = d.norm();
    const Vec2 u = d / L, v = velocity(s);
    const double uv = u.dot(v);
    return u.dot(toVec2(mass.getBodyOriginAcceleration(s))) + (v.squaredNorm() - uv * uv) / L +
           robot->radii()[i] * pulleys[i].getOneUDot(s, MobilizerUIndex(0));
  }
  // Tension from the constraint multiplier; the subsystem-index overload is
  // the one that works inside an Acceleration-stage event witness.
  double rigidTension(const State& s, int i) const {
    if (cables[i].isDisabled(s)) return 0.0;
    SimTK::MultiplierIndex px0, vx0, ax0;
    cables[i].getIndexOfMultipliersInUse(s, px0, vx0, ax0);
    return s.getMultipliers(matter->getMySubsystemIndex())[px0];
  }
};

// Tension-only elastic cable: T = max(0, EA / l (d - L0) + c_a d'), d > L0.
class ElasticCableForce final : public SimTK::Force::Custom::Implementation {
 public:
  ElasticCableForce(const RobotBodies& model, int cable, const CableParams& p)
      : m_model(model), m_i(cable), m_p(p) {}
  static double tension(const RobotBodies& m, const CableParams& p, int i, const State& s) {
    const double L0 = m.robot->initialLengths()[i];
    const double stretch = m.pathLength(s, i) - L0;
    if (stretch <= 0) return 0.0;
    const double freeLength = L0 - m.robot->radii()[i] * m.pulleys[i].getOneQ(s, MobilizerQIndex(0));
    const double k = p.stiffness_EA_N / std::max(freeLength, 1e-6);  // N/m
    return std::max(0.0, k * stretch + p.damping_Nspm * m.pathRate(s, i));
  }
  void calcForce(const State& s, SimTK::Vector_<SimTK::SpatialVec>& bodyForces, SimTK::Vector_<Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    const double T = tension(m_model, m_p, m_i, s);
    if (T == 0.0) return;
    const Vec2 u = (m_model.position(s) - m_model.robot->params().anchors_m[m_i]).normalized();
    m_model.mass.applyForceToBodyPoint(s, Vec3(0), toVec3(-T * u), bodyForces);
    m_model.pulleys[m_i].applyOneMobilityForce(s, MobilizerUIndex(0), -m_model.robot->radii()[m_i] * T,
                                               mobilityForces);
  }
  Real calcPotentialEnergy(const State& s) const override {
    // Spring energy of the stretched cable, for the energy audit.
    const double L0 = m_model.robot->initialLengths()[m_i];
    const double stretch = m_model.pathLength(s, m_i) - L0;
    if (stretch <= 0) return 0.0;
    const double freeLength = L0 - m_model.robot->radii()[m_i] * m_model.pulleys[m_i].getOneQ(s, MobilizerQIndex(0));
    return 0.5 * m_p.stiffness_EA_N / std::max(freeLength, 1e-6) * stretch * stretch;
  }

 private:
  const RobotBodies& m_model;
  int m_i;
  CableParams m_p;
};

// ---------------------------------------------------------------- controller
// The held controller output (sample-and-hold) is a discrete state variable.
class MotorTorques final : public SimTK::Force::Custom::Implementation {
 public:
  MotorTorques(const RobotBodies& model, const CartesianController* controller, const VecN& constantTau,
               SimTK::GeneralForceSubsystem& forces)
      : m_model(model), m_controller(controller), m_constantTau(constantTau), m_forces(forces) {}

  void realizeTopology(State& s) const override {
    m_heldIndex = m_forces.allocateDiscreteVariable(s, Stage::Dynamics, new SimTK::Value<ControlOutput>());
    m_outputIndex = m_forces.allocateLazyCacheEntry(s, Stage::Velocity, new SimTK::Value<ControlOutput>());
  }
  bool sampled() const { return m_controller && m_controller->params().rate_hz > 0; }
  const ControlOutput& held(const State& s) const {
    return SimTK::Value<ControlOutput>::downcast(m_forces.getDiscreteVariable(s, m_heldIndex)).get();
  }
  ControlOutput& updHeld(State& s) const {
    return SimTK::Value<ControlOutput>::updDowncast(m_forces.updDiscreteVariable(s, m_heldIndex)).upd();
  }
  // The controller reads only the encoders: pulley angles and rates.
  // `previous`: the held output of the last control sample, if any.
  ControlOutput evaluate(const State& s, const ControlOutput* previous = nullptr) const {
    ++m_evaluations;
    return m_controller->compute(s.getTime(), m_model.angles(s), m_model.rates(s), previous);
  }
  /// Continuous control: the output at this state (time, angles, rates),
  /// computed once and kept in the State's cache until the state changes, so
  /// the force and the sample of one state share one evaluation.
  const ControlOutput& continuousOutput(const State& s) const {
    auto& cached = SimTK::Value<ControlOutput>::updDowncast(m_forces.updCacheEntry(s, m_outputIndex));
    if (!m_forces.isCacheValueRealized(s, m_outputIndex)) {
      cached.upd() = evaluate(s);
      m_forces.markCacheValueRealized(s, m_outputIndex);
    }
    return cached.get();
  }
  /// What the motors apply at `s`: the held output under sampled control,
  /// else the output at this state.
  const ControlOutput& output(const State& s) const { return sampled() ? held(s) : continuousOutput(s); }
  VecN torques(const State& s) const {
    if (!m_controller) return m_constantTau;
    return output(s).tau_Nm;
  }
  void calcForce(const State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    const VecN tau = torques(s);
    for (size_t i = 0; i < m_model.pulleys.size(); ++i)
      m_model.pulleys[i].applyOneMobilityForce(s, MobilizerUIndex(0), tau[i], mobilityForces);
  }
  Real calcPotentialEnergy(const State&) const override { return 0; }
  bool dependsOnlyOnPositions() const override { return false; }

  long evaluations() const { return m_evaluations; }

 private:
  const RobotBodies& m_model;
  const CartesianController* m_controller;
  VecN m_constantTau;
  SimTK::GeneralForceSubsystem& m_forces;
  mutable SimTK::DiscreteVariableIndex m_heldIndex;  // set once in realizeTopology
  mutable SimTK::CacheEntryIndex m_outputIndex;      // set once in realizeTopology
  mutable long m_evaluations = 0;                     // a counter for the summary, not state
};

// ------------------------------------------------------------ pulley friction
// Smooth Coulomb friction on every pulley pin, tau_f = -tau_c tanh(betad / w_s)
// (robot.hpp). Added to the system only when some tau_c > 0, so that runs
// without friction are unchanged bit for bit.
class PulleyFriction final : public SimTK::Force::Custom::Implementation {
 public:
  explicit PulleyFriction(const RobotBodies& model) : m_model(model) {}
  void calcForce(const State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    const VecN tf = m_model.robot->frictionTorques(m_model.rates(s));
    for (size_t i = 0; i < m_model.pulleys.size(); ++i)
      m_model.pulleys[i].applyOneMobilityForce(s, MobilizerUIndex(0), tf[i], mobilityForces);
  }
  Real calcPotentialEnergy(const State&) const override { return 0; }
  bool dependsOnlyOnPositions() const override { return false; }

 private:
  const RobotBodies& m_model;
};

// ------------------------------------------------------- slack and impacts
// Multipliers of a just-captured cable sit at round-off (~1e-12 N); a
// negative value smaller than this does not make a cable slack.
constexpr double kRoundoffTension_N = 1e-9;
// A cable whose witness fired goes slack unless its tension is above this:
// the crossing is localized within 1e-9 s, over which the tension moves by
// |dT/dt| 1e-9 s < 1e-6 N for the |dT/dt| < 1e3 N/s seen in the paper runs.
constexpr double kFallingTension_N = 1e-6;
// A slack cable in contact counts as opening when d'' is below this, m/s^2:
// the acceleration a tension of kFallingTension_N gives the 1 kg mass.
constexpr double kOpeningAccel_mps2 = 1e-6;
struct EventLog {
  std::vector<CableEvent> events;
};

// Brings the cables to a consistent set after an event:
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
class CableResolver {
 public:
  CableResolver(const SimTK::MultibodySystem& system, const RobotBodies& model, double captureSpeed,
                double touchGap, EventLog& log)
      : m_system(system), m_model(model), m_capture(captureSpeed), m_touch(touchGap), m_log(log) {}

  /// `falling`: the cable whose tension witness just crossed zero (-1 if
  /// none). The witness localizes the crossing to a window, so its tension
  /// here is within round-off of zero on either side; it goes slack unless
  /// it is clearly positive.
  void resolve(State& s, int falling = -1) const {
    const int n = m_model.robot->numCables();
    std::vector<bool> before(n);
    for (int i = 0; i < n; ++i) before[i] = !m_model.cables[i].isDisabled(s);

    m_system.realize(s, Stage::Velocity);
    std::vector<int> set;
    std::vector<double> closing(n, 0.0);
    bool impact = false;
    for (int i = 0; i < n; ++i) {
      closing[i] = m_model.pathRate(s, i);
      const double gap = m_model.robot->initialLengths()[i] - m_model.pathLength(s, i);
      if (before[i]) set.push_back(i);
      else if (gap <= m_touch && closing[i] > -m_capture) { set.push_back(i); impact = true; }
    }
    if (impact) applyImpulse(s, set);
    for (int i = 0; i < n; ++i) {
      const bool inSet = std::find(set.begin(), set.end(), i) != set.end();
      if (inSet && m_model.cables[i].isDisabled(s)) m_model.cables[i].enable(s);
      if (!inSet && !m_model.cables[i].isDisabled(s)) m_model.cables[i].disable(s);
    }
    chooseTautSet(s, set, falling);
    for (int i = 0; i < n; ++i) {
      const bool after = !m_model.cables[i].isDisabled(s);
      if (after == before[i]) continue;
      CableEvent e;
      e.t_s = s.getTime();
      e.cable = i;
      e.kind = after ? CableEventKind::Taut : CableEventKind::Slack;
      e.impact_speed_mps = after ? std::max(0.0, closing[i]) : 0.0;
      m_log.events.push_back(e);
    }
  }

 private:
  // Step 2 above. `contact`: the cables that are taut or touching without
  // closing speed. With every contact cable released, a0_i = d_i'' and
  // A = G M^-1 G^T (one M^-1 product per cable); the LCP gives the taut set.
  // The falling cable (its witness localized T_i = 0 within a window) is
  // taut only with a tension clearly above zero, else slack and the rest
  // re-solved; a slack cable whose d_i'' is within kOpeningAccel_mps2 of
  // closing counts as opening.
  void chooseTautSet(State& s, const std::vector<int>& contact, int falling) const {
    const int k = static_cast<int>(contact.size());
    if (k == 0) return;
    std::vector<bool> guess(k);
    for (int a = 0; a < k; ++a) {
      const auto& c = m_model.cables[contact[a]];
      guess[a] = !c.isDisabled(s);
      if (!c.isDisabled(s)) c.disable(s);
    }
    m_system.realize(s, Stage::Acceleration);
    Eigen::VectorXd a0(k);
    std::vector<SimTK::Vector> G(k), MinvGt(k);
    for (int a = 0; a < k; ++a) {
      a0[a] = m_model.pathAcceleration(s, contact[a]);
      G[a] = gRow(s, contact[a]);
      m_model.matter->multiplyByMInv(s, G[a], MinvGt[a]);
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
      if (lcp.taut[a]) m_model.cables[contact[a]].enable(s);
    m_system.realize(s, Stage::Acceleration);
  }

  // G row of cable i over all mobilities: u_i on the mass's translation, r_i
  // on its pulley (dd_i/dt = G_i u).
  SimTK::Vector gRow(const State& s, int i) const {
    SimTK::Vector g(s.getNU(), 0.0);
    const Vec2 u = (m_model.position(s) - m_model.robot->params().anchors_m[i]).normalized();
    const SimTK::UIndex m0 = m_model.mass.getFirstUIndex(s);
    g[m0] = u.x();
    g[m0 + 1] = u.y();
    g[m_model.pulleys[i].getFirstUIndex(s)] = m_model.robot->radii()[i];
    return g;
  }

  void applyImpulse(State& s, std::vector<int>& set) const {
    const auto& matter = *m_model.matter;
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
        if (Lambda[a] * A(a, a) < -m_capture && (negative < 0 || Lambda[a] < Lambda[negative]))
          negative = a;
      if (negative >= 0) {  // that cable would push: it leaves the set
        set.erase(set.begin() + negative);
        continue;
      }
      SimTK::Vector uNew = u;
      for (int a = 0; a < k; ++a) uNew -= Lambda[a] * MinvGt[a];
      s.updU() = uNew;
      m_system.realize(s, Stage::Velocity);
      return;
    }
  }

  const SimTK::MultibodySystem& m_system;
  const RobotBodies& m_model;
  double m_capture, m_touch;
  EventLog& m_log;
};

// Witness of cable i: its tension while taut, L0 - d + touch while slack.
// Both fall through zero when the cable changes state.
class CableWitness final : public SimTK::TriggeredEventHandler {
 public:
  CableWitness(const RobotBodies& model, int cable, double touchGap, const CableResolver& resolver)
      : TriggeredEventHandler(Stage::Acceleration), m_model(model), m_i(cable), m_touch(touchGap),
        m_resolver(resolver) {
    getTriggerInfo().setTriggerOnRisingSignTransition(false);
    getTriggerInfo().setTriggerOnFallingSignTransition(true);
    getTriggerInfo().setRequiredLocalizationTimeWindow(1e-9);
  }
  Real getValue(const State& s) const override {
    if (!m_model.cables[m_i].isDisabled(s)) return m_model.rigidTension(s, m_i);
    return m_model.robot->initialLengths()[m_i] - m_model.pathLength(s, m_i) + m_touch;
  }
  void handleEvent(State& s, Real, bool&) const override {
    m_resolver.resolve(s, m_model.cables[m_i].isDisabled(s) ? -1 : m_i);
  }

 private:
  const RobotBodies& m_model;
  int m_i;
  double m_touch;
  const CableResolver& m_resolver;
};

// ---------------------------------------------------------------- the run
// The Simbody system of one run (subsystems, the robot's bodies, the force
// elements and event handlers); lives for one simulate() call.
struct RunSystem {
  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter{system};
  SimTK::GeneralForceSubsystem forces{system};
  RobotBodies model;
  EventLog log;
  MotorTorques* motors = nullptr;  // owned by the Force::Custom handle
  std::unique_ptr<CableResolver> resolver;
  CableParams cable;
};

// Touch tolerance of the slack witness, m: a slack cable counts as touching
// when its gap is below this. Far below any tracking error of interest and
// above the constraint projection tolerance used below (1e-10 m).
constexpr double kTouchGap_m = 1e-9;

std::unique_ptr<RunSystem> build(const Robot& robot, const CartesianController* controller, const VecN& tau,
                             const SimbodyPlantOptions& options) {
  auto b = std::make_unique<RunSystem>();
  b->cable = options.cable;
  b->model.robot = &robot;
  b->model.matter = &b->matter;
  const int n = robot.numCables();
  const auto& p = robot.params();

  // End effector: a point mass (no rotational dofs on a Translation mobilizer).
  SimTK::Body::Rigid massBody(SimTK::MassProperties(p.mass_kg, Vec3(0), SimTK::Inertia(0)));
  b->model.mass = SimTK::MobilizedBody::Translation(b->matter.Ground(), SimTK::Transform(), massBody,
                                                    SimTK::Transform());
  for (int i = 0; i < n; ++i) {
    // Pulley i: inertia J_i about the pin (z) axis; its mass is irrelevant
    // (it sits on the axis) but must be positive.
    const double J = robot.inertias()[i];
    SimTK::Body::Rigid pulley(SimTK::MassProperties(0.1, Vec3(0), SimTK::Inertia(J, J, J)));
    SimTK::MobilizedBody::Pin pin(b->matter.Ground(), SimTK::Transform(toVec3(p.anchors_m[i])), pulley,
                                  SimTK::Transform());
    b->model.pulleys.push_back(pin);
    SimTK::Force::MobilityLinearDamper(b->forces, pin, MobilizerUIndex(0), robot.dampings()[i]);
  }
  if (robot.hasFriction()) SimTK::Force::Custom(b->forces, new PulleyFriction(b->model));
  if (p.gravity_mps2.squaredNorm() > 0)
    SimTK::Force::UniformGravity(b->forces, b->matter, toVec3(p.gravity_mps2));
  // Constant force of the environment on the end effector, F_ext = -F_R
  // (the companion paper's F_R; zero in this paper).
  if (p.external_force_N.squaredNorm() > 0)
    SimTK::Force::ConstantForce(b->forces, b->model.mass, Vec3(0), toVec3(p.external_force_N));

  for (int i = 0; i < n; ++i) {
    if (options.cable.model == CableModel::Rigid) {
      b->model.cables.push_back(SimTK::Constraint::Custom(new RigidCableConstraint(
          b->matter, b->model.mass, b->model.pulleys[i], toVec3(p.anchors_m[i]), robot.radii()[i],
          robot.initialLengths()[i])));
    } else {
      SimTK::Force::Custom(b->forces, new ElasticCableForce(b->model, i, options.cable));
    }
  }
  b->motors = new MotorTorques(b->model, controller, tau, b->forces);
  SimTK::Force::Custom(b->forces, b->motors);

  if (options.cable.model == CableModel::Rigid) {
    b->resolver = std::make_unique<CableResolver>(b->system, b->model, options.capture_speed_mps, kTouchGap_m,
                                                  b->log);
    for (int i = 0; i < n; ++i)
      b->system.addEventHandler(new CableWitness(b->model, i, kTouchGap_m, *b->resolver));
  }
  b->system.realizeTopology();
  return b;
}

PlantSample sampleOf(const RunSystem& b, const State& s, const CartesianController* controller) {
  const RobotBodies& m = b.model;
  const int n = m.robot->numCables();
  PlantSample row;
  row.t_s = s.getTime();
  row.X = m.position(s);
  row.Xd = m.velocity(s);
  row.beta_rad = m.angles(s);
  row.betad_radps = m.rates(s);
  row.tension_N = VecN::Zero(n);
  row.slack.assign(n, 0);
  for (int i = 0; i < n; ++i) {
    if (b.cable.model == CableModel::Rigid) {
      row.tension_N[i] = m.rigidTension(s, i);
      row.slack[i] = m.cables[i].isDisabled(s) ? 1 : 0;
    } else {
      row.tension_N[i] = ElasticCableForce::tension(m, b.cable, i, s);
      row.slack[i] = row.tension_N[i] > 0 ? 0 : 1;
    }
  }
  if (controller) row.control = b.motors->output(s);
  return row;
}

// One run of the model through the instants of a RunClock (run_clock.hpp).
// Samples are read from the integrator's state in place: a State copy costs
// more than an integration step.
class SimbodyRun final : public detail::SteppedPlant {
 public:
  SimbodyRun(const Robot& robot, const CartesianController* controller, const VecN& tau,
             const SimbodyPlantOptions& plantOptions, const SimulationOptions& opt)
      : m_robot(robot), m_controller(controller), m_b(build(robot, controller, tau, plantOptions)),
        m_integ(m_b->system) {
    State state = m_b->system.getDefaultState();
    // Start at rest with every cable at its length: beta from eq. (7).
    Vec2 X0 = opt.initial_position_m;
    if (!X0.allFinite()) X0 = controller ? controller->trajectory().at(0).X : Vec2::Zero();
    m_b->model.mass.setQToFitTranslation(state, toVec3(X0));
    VecN beta0 = robot.pulleyAngles(X0);
    for (int i = 0; i < robot.numCables(); ++i) m_b->model.pulleys[i].setOneQ(state, MobilizerQIndex(0), beta0[i]);
    // Elastic cables start stretched to the tensions the controller
    // allocates at t = 0 (at rest, so T = EA delta / (l - delta) with
    // l = |X0 - A_i| the free length before winding in delta:
    // delta = T l / (EA + T)), rather than at zero tension, flagged slack.
    // The encoders see the wound-in pulleys, which moves the controller's
    // estimate and so its tensions a little: a few fixed-point passes
    // (each shrinks the change by ~T / EA) make the two agree.
    if (controller && plantOptions.cable.model == CableModel::Elastic) {
      const VecN L = robot.cableLengths(X0);
      const VecN betaRigid = beta0;
      VecN T = VecN::Zero(robot.numCables());
      for (int pass = 0; pass < 8; ++pass) {
        m_b->system.realize(state, Stage::Velocity);
        const VecN next = m_b->motors->evaluate(state).tension_cmd_N.cwiseMax(0.0);
        const bool settled = (next - T).cwiseAbs().maxCoeff() < 1e-12 * (1.0 + next.cwiseAbs().maxCoeff());
        T = next;
        for (int i = 0; i < robot.numCables(); ++i) {
          beta0[i] = betaRigid[i] + T[i] * L[i] / (plantOptions.cable.stiffness_EA_N + T[i]) / robot.radii()[i];
          m_b->model.pulleys[i].setOneQ(state, MobilizerQIndex(0), beta0[i]);
        }
        if (settled) break;
      }
    }
    if (sampled()) {
      m_b->system.realize(state, Stage::Velocity);
      m_b->motors->updHeld(state) = m_b->motors->evaluate(state);
    }
    // The cables that cannot start taut (their tension would be negative)
    // start slack: logged as slack events at t = 0.
    if (m_b->resolver) m_b->resolver->resolve(state);

    // RungeKuttaMerson: of Simbody's integrators the fewest evaluations here
    // (RK3, RKF, Verlet, SemiExplicitEuler2 and CPodes measured slower, both
    // at 1 kHz, where the ticks bound the step to 1 ms, and continuous).
    m_integ.setAccuracy(opt.accuracy);
    m_integ.setConstraintTolerance(1e-10);
    m_integ.setReturnEveryInternalStep(false);
    m_integ.initialize(state);

  }

  double time() const override { return m_integ.getTime(); }

  // Triggered (witness) events are handled as SimTK::TimeStepper does. The
  // integrator never steps beyond `limit`, the next control tick.
  void advanceTo(double t, double limit) override {
    while (m_integ.getTime() < t) {
      const auto status = m_integ.stepTo(t, limit);
      switch (status) {
        case SimTK::Integrator::ReachedEventTrigger: handleTriggered(); break;
        case SimTK::Integrator::EndOfSimulation:
          throw std::runtime_error(m_integ.getTerminationReasonString(m_integ.getTerminationReason()));
        default: break;
      }
      if (status == SimTK::Integrator::ReachedReportTime || status == SimTK::Integrator::ReachedScheduledEvent)
        break;
    }
  }

  // Sample-and-hold control tick at the current state, which is the
  // integrator's advanced state (it stopped exactly at the tick): the held
  // output is written straight into it and the integrator restarted. A torque
  // step can make a taut cable's tension jump below zero, a change its witness
  // cannot see (no crossing within a step): the cables are re-resolved then.
  void controlTick() override {
    State& s = m_integ.updAdvancedState();
    m_b->system.realize(s, Stage::Velocity);
    ControlOutput next = m_b->motors->evaluate(s, &m_b->motors->held(s));
    m_b->motors->updHeld(s) = std::move(next);
    Stage lowest = Stage::Dynamics;
    if (m_b->resolver) {
      m_b->system.realize(s, Stage::Acceleration);
      bool pushing = false;
      for (int i = 0; i < m_robot.numCables() && !pushing; ++i)
        pushing = !m_b->model.cables[i].isDisabled(s) && m_b->model.rigidTension(s, i) < -kRoundoffTension_N;
      if (pushing) {
        m_b->resolver->resolve(s);
        lowest = Stage::Instance;
      }
    }
    m_integ.reinitialize(lowest, false);
  }

  PlantSample sample() override {
    const State& s = m_integ.getState();
    m_b->system.realize(s, Stage::Acceleration);
    return sampleOf(*m_b, s, m_controller);
  }

  void finish(SimulationResult& result) const {
    result.events = m_b->log.events;
    result.control_evaluations = m_b->motors->evaluations();
  }

 private:
  bool sampled() const { return m_controller && m_controller->params().rate_hz > 0; }
  void handleTriggered() {
    SimTK::HandleEventsOptions handleOpts(m_integ.getConstraintToleranceInUse());
    SimTK::HandleEventsResults results;
    m_b->system.handleEvents(m_integ.updAdvancedState(), SimTK::Event::Cause::Triggered,
                             m_integ.getTriggeredEvents(), handleOpts, results);
    m_integ.reinitialize(results.getLowestModifiedStage(),
                         results.getExitStatus() == SimTK::HandleEventsResults::ShouldTerminate);
  }
  const Robot& m_robot;
  const CartesianController* m_controller;
  std::unique_ptr<RunSystem> m_b;
  SimTK::RungeKuttaMersonIntegrator m_integ;
};

SimulationResult run(const Robot& robot, const CartesianController* controller, const VecN& tau,
                     const SimbodyPlantOptions& plantOptions, const SimulationOptions& opt) {
  const detail::RunClock clock(opt.duration_s, opt.sample_hz, controller ? controller->params().rate_hz : 0.0);
  SimulationResult result;
  SimbodyRun plant(robot, controller, tau, plantOptions, opt);
  detail::driveRun(plant, clock, robot, controller ? &controller->trajectory() : nullptr, opt, "simbody", result);
  plant.finish(result);
  return result;
}

}  // namespace

namespace {
void requireValid(const SimbodyPlantOptions& options) {
  if (options.cable.model == CableModel::Elastic && !(options.cable.stiffness_EA_N > 0))
    throw std::invalid_argument("simbody plant: cable stiffness EA must be > 0 N");
  if (!(options.cable.damping_Nspm >= 0)) throw std::invalid_argument("simbody plant: cable damping must be >= 0");
  if (!(options.capture_speed_mps >= 0)) throw std::invalid_argument("simbody plant: capture speed must be >= 0");
}
}  // namespace

SimbodyPlant::SimbodyPlant(std::shared_ptr<const CartesianController> controller, SimbodyPlantOptions options)
    : m_controller(std::move(controller)), m_options(options) {
  if (!m_controller) throw std::invalid_argument("simbody plant: a controller is required");
  requireValid(options);
}

SimbodyPlant::~SimbodyPlant() = default;

SimulationResult SimbodyPlant::simulate(const SimulationOptions& options) const {
  return run(m_controller->robot(), m_controller.get(), VecN(), m_options, options);
}

SimulationResult SimbodyPlant::simulateConstantTorques(const Robot& robot, const VecN& tau,
                                                       const SimulationOptions& options,
                                                       SimbodyPlantOptions plantOptions) {
  if (tau.size() != robot.numCables())
    throw std::invalid_argument("simbody plant: " + std::to_string(tau.size()) + " torques for " +
                                std::to_string(robot.numCables()) + " cables");
  requireValid(plantOptions);
  return run(robot, nullptr, tau, plantOptions, options);
}

}  // namespace cddr
