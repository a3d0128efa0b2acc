// The state of a CableSet (cddr/simbody/cable_set.hpp) and the geometry
// and tolerances of its cables, shared by cable_set.cpp (the constraint, the
// force element, the witnesses and the handle) and cable_switching.cpp (the
// complementarity problems at an event and in a time stepper's step).
// Internal: not installed.
//
// This file deliberately does not say `using namespace SimTK`: Simbody's
// catch-all comparison operator templates then capture Eigen expressions.
#pragma once

#include "cddr/simbody/cable_set.hpp"

#include <Eigen/Dense>

#include <Simbody.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace cddr::simbody {
namespace cable_set_detail {

using SimTK::MobilizedBody;
using SimTK::MobilizerQIndex;
using SimTK::MobilizerUIndex;
using SimTK::Real;
using SimTK::Stage;
using SimTK::State;
using SimTK::Vec3;

inline double dotProduct(const SimTK::Vector& a, const SimTK::Vector& b) {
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

// ------------------------------------------------------------- free span
// The exit of cable c in cddr/pulley_exit.hpp's terms (Ground's x-y plane).
inline CableExit exitOf(const Cable& c) {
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
inline Span spanOf(const CableExit& exit, const Vec3& A, const Vec3& p, int i) {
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
inline Real bendingTerm(const CableExit& exit, const Span& span, const Vec3& v) {
  const Vec3 w = exit.exit == Exit::Tangent ? Vec3(v[0], v[1], 0) : v;
  const Real uw = SimTK::dot(span.u, w);
  return (w.normSqr() - uw * uw) / span.l;
}

}  // namespace cable_set_detail

using namespace cable_set_detail;  // the two files of the cable set only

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

}  // namespace cddr::simbody
