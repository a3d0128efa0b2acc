// Unilateral (tension-only) cables for any Simbody model: the cable set of
// cddr's Simbody plant, usable in a MultibodySystem of the user's own.
//
// Cable i runs from a fixed exit point A_i (the anchor, in Ground) to a
// station p_i on any mobilized body, and is wound on a pulley: a Pin on
// Ground, of the user's choosing, whose angle is beta_i (rad) and radius r_i.
//   d_i = |p_i - A_i| + r_i beta_i          path length taken up, m
//   taut:  d_i = L0_i (rigid: a holonomic constraint whose multiplier is the
//          tension T_i >= 0, N; force -T_i u_i at p_i, u_i = (p_i - A_i)/|p_i - A_i|,
//          and torque -r_i T_i about the pin axis);
//   slack: d_i < L0_i, no force.
//   taut -> slack when T_i would become negative (event witness T_i);
//   slack -> taut when d_i reaches L0_i (witness L0_i - d_i), with a plastic,
//          mass-weighted impact that removes the closing speed of every cable
//          taut after it, then the taut set of the linear complementarity
//          problem in the cable accelerations (a cable either carries T >= 0
//          or opens).
// The elastic model is the tension-only spring-damper
//   T_i = max(0, EA / l_i (d_i - L0_i) + c_a d(d_i)/dt) while d_i > L0_i,
// with l_i = L0_i - r_i beta_i the free length (stiffness EA / l_i).
// Eq. (1)-(7) of the paper are the special case of a point mass with its
// station at the origin and beta = 0 at L0 = |X_0 - A|.
//
// Tangent exit (Cable::tangent_exit, cddr/pulley_exit.hpp): the cable leaves
// the pulley, a drum of radius r_i centred on A_i, at the tangent point E_i
// on its wrap side, and |p_i - A_i| becomes the path length L_i(p_i) = l_i + r_i phi_i
// (free span l_i = |p_i - E_i| plus the wrapped arc). Everything above holds
// with u_i = (p_i - E_i) / l_i, since dL_i/dp_i = u_i^T:
//   d_i = L_i(p_i) + r_i beta_i,   d(d_i)/dt = u_i . v_i + r_i betad_i,
//   d2(d_i)/dt2 = u_i . a_i + (|v_i|^2 - (u_i . v_i)^2) / l_i + r_i betadd_i,
// the force -T_i u_i at p_i and the torque -r_i T_i on the pulley; the
// elastic stiffness is EA / l_i with l_i = L0_i - r_i beta_i - r_i phi_i the
// unstretched free span (the wound and wrapped cable is held on the drum).
// The drum lies in Ground's x-y plane (the pin axis must be +-z): the
// geometry uses the x and y of A_i and p_i, and the cable pulls in that plane.
//
// Everything that changes during a run lives in the State: which cables are
// taut (the constraints' enabled flags) and the event log (a discrete
// variable). The set registers its own event handlers with the System.
#pragma once

#include "cddr/cable_model.hpp"
#include "cddr/plant.hpp"  // CableEvent
#include "cddr/pulley_exit.hpp"

#include <Simbody.h>

#include <memory>
#include <vector>

namespace cddr::simbody {

/// One cable of a CableSet.
struct Cable {
  SimTK::Vec3 anchor_G{0};           ///< exit point A on the frame, in Ground, m
  SimTK::MobilizedBody body;         ///< the body the cable pulls (any mobilized body)
  SimTK::Vec3 station_B{0};          ///< attachment point on `body`, in its frame, m
  SimTK::MobilizedBody::Pin pulley;  ///< pulley pin, mounted on Ground; its angle is beta, rad
  double radius_m = 0.05;            ///< r > 0, m
  double length_m = 1.0;             ///< L0 > 0: taut when |p - A| + r beta = L0 (L(p) + r beta = L0), m
  /// Tangent exit: anchor_G is the centre C of the drum, the pulley itself
  /// (radius radius_m), and the cable leaves it tangentially on the `wrap`
  /// side; its path length is L(p) of cddr/pulley_exit.hpp in place of
  /// |p - A|. False: the cable leaves at anchor_G (the paper's model).
  bool tangent_exit = false;
  Wrap wrap = Wrap::Cw;              ///< tangent exit; Cw: positive beta about +z winds the cable in
  /// Tangent exit: reference direction w of the wrapped angle, in Ground's
  /// x-y plane (z unused): phi jumps by 2 pi where p crosses the ray from
  /// the drum centre opposite w, so point it into the workspace. Zero:
  /// towards Ground's origin (cddr's frame {0}, the polygon's centroid).
  SimTK::Vec3 phi_reference_G{0};
};

/// A set of unilateral cables in one MultibodySystem. A handle: copies refer
/// to the same set. Add the cables, then realizeTopology() the system.
class CableSet {
 public:
  /// The set lives in `matter` (rigid cables are its constraints) and
  /// `forces` (elastic cables are its force elements), and adds its event
  /// handlers to `system`. Throws std::invalid_argument on bad options.
  CableSet(SimTK::MultibodySystem& system, SimTK::SimbodyMatterSubsystem& matter,
           SimTK::GeneralForceSubsystem& forces, const CableSetOptions& options = {});

  /// Adds cable i = getNumCables() (before realizeTopology). Throws
  /// std::invalid_argument naming the field when r, L0 or the anchor is not
  /// usable, or the pulley is not a Pin on Ground; for a tangent exit, also
  /// when the pin axis is not +-z or the reference direction is zero with
  /// the drum centre at the origin. (The station's position is known only
  /// in a State: a station inside or on the drum, |p - C| <= r, is refused by
  /// resolve() and by any evaluation of the cable, with an
  /// std::invalid_argument naming the cable and the distances.)
  int addCable(const Cable& cable);

  int getNumCables() const;
  const Cable& getCable(int i) const;
  const CableSetOptions& getOptions() const;

  /// d_i = |p_i - A_i| + r_i beta_i (tangent exit: L_i(p_i) + r_i beta_i), m
  /// (Stage::Position).
  double getPathLength(const SimTK::State& s, int i) const;
  /// d(d_i)/dt, m/s (Stage::Velocity); zero while a rigid cable is taut.
  double getPathRate(const SimTK::State& s, int i) const;
  /// T_i, N: the multiplier of a taut rigid cable (Stage::Acceleration), the
  /// spring-damper law of an elastic one (Stage::Velocity); 0 when slack.
  /// Time stepping: the last step's impulse over its length.
  double getTension(const SimTK::State& s, int i) const;
  /// Rigid: the constraint is off. Elastic: T_i = 0.
  bool isSlack(const SimTK::State& s, int i) const;
  /// Every slack and taut event so far, in order (the log is in the State).
  const std::vector<CableEvent>& getEvents(const SimTK::State& s) const;

  /// Makes the taut set of `s` consistent (rigid cables): a cable that
  /// touches and closes joins with a plastic impact, a cable whose tension
  /// would be negative goes slack; changes are logged at s's time. Call it
  /// once on the initial state (cables that cannot start taut start slack),
  /// and after anything that changes the applied forces in a step (a
  /// sample-and-hold torque update), which the tension witnesses cannot see.
  /// Leaves `s` realized through Stage::Acceleration. Returns true when it
  /// changed the state below Stage::Dynamics (the integrator must then be
  /// reinitialised from Stage::Instance).
  bool resolve(SimTK::State& s) const;
  /// resolve() only if the taut set is not the complementarity one at `s`:
  /// a taut rigid cable pulls with T < 0, or a slack one at its length
  /// closes (the check a torque step needs, which no witness sees); false
  /// (and `s` unchanged) otherwise.
  bool resolveIfPushing(SimTK::State& s) const;

  /// Rigid cables: the lowest event witness at `s` (Stage::Acceleration),
  /// below zero where the cables' state is not consistent: a taut cable with
  /// T < -5e-10 N, or a slack one stretched beyond the contact distance
  /// (1e-9 m). resolve() leaves every witness positive. Infinity for elastic
  /// cables.
  double getLowestWitness(const SimTK::State& s) const;
  /// Rigid cable i's event witness at `s` (Stage::Acceleration): T_i +
  /// 5e-10 N while taut, its gap L0_i - d_i + 1e-9 m while slack.
  double getWitness(const SimTK::State& s, int i) const;
  /// Rigid cables: from now on, note the earliest time of any evaluation of
  /// the equations of motion (any realization through Stage::Acceleration,
  /// an integrator's stages included) at which getLowestWitness() < 0. The
  /// event witnesses see the step ends only; a stepping loop calls this
  /// before each step, and getFirstInconsistentEvaluation() after it, to find
  /// a tension dip inside the step (see SimbodyPlant).
  void watchEvaluations() const;
  /// The time noted since watchEvaluations(), s (infinity: none).
  double getFirstInconsistentEvaluation() const;

  /// Time stepping (CableSetOptions::method = TimeStepping; the parts of
  /// simbody::CableTimeStepper that are the cables'). The impulses P >= 0
  /// (N s, one per cable) of a step of h from `s` (Stage::Position) whose
  /// end velocity under the applied forces alone is `u`:
  ///   w = g / h - G (u - M^-1 G^T P) >= 0,  P >= 0,  P^T w = 0,
  /// g_i = L0_i - d_i the gaps at s and G the rows d(d_i)/dt = G_i u; `u`
  /// becomes u - M^-1 G^T P. All zero for the event-driven method.
  std::vector<double> solveStepImpulses(const SimTK::State& s, SimTK::Vector& u, double h) const;
  /// Time stepping: the step's tensions T_i = P_i / h >= 0 (N) into `s`, for
  /// getTension() and isSlack(); the cables that began or stopped pulling
  /// are logged at time t (a tightening with its closing speed before the
  /// step, `closing`, m/s; empty: nothing logged, the start's tensions).
  void recordStep(SimTK::State& s, const std::vector<double>& T, const std::vector<double>& closing,
                  double t) const;

  class Impl;

 private:
  std::shared_ptr<Impl> m_impl;
};

}  // namespace cddr::simbody
