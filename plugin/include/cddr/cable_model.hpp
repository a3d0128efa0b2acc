// The cable models of the Simbody cable set (cddr/simbody/cable_set.hpp),
// as plain values: the scenario loader takes its defaults from here without
// taking in Simbody.
#pragma once

#include <string>

namespace cddr {

enum class CableModel {
  Rigid,   ///< inextensible, tension-only: a unilateral holonomic constraint
  Elastic  ///< tension-only spring-damper on the free length
};

struct CableParams {
  CableModel model = CableModel::Rigid;
  double stiffness_EA_N = 1e5;   ///< EA, N (elastic)
  double damping_Nspm = 10.0;    ///< axial damping, N s/m (elastic)
};

/// How rigid cables switch between slack and taut (README, "The slack
/// model").
enum class RigidCableMethod {
  /// Event-driven: a taut cable is a constraint whose multiplier is its
  /// tension, switched at the instants its witnesses localize, with the
  /// complementarity problems at those instants (an error-controlled
  /// integrator between them).
  EventDriven,
  /// Time stepping: no constraints; each fixed step of a
  /// simbody::CableTimeStepper solves the cables' impulses (a velocity-level
  /// complementarity problem), and a tension is its impulse over the step.
  TimeStepping
};

/// The cable model and the switching rules of a cable set, shared by its cables.
struct CableSetOptions {
  CableParams cable;  ///< rigid or elastic (EA, axial damping)
  RigidCableMethod method = RigidCableMethod::EventDriven;  ///< rigid cables
  /// Capture speed v_c, m/s: the Zeno rule of the event-driven method. At
  /// an impact, a cable that the plastic impulses would leave separating
  /// slower than this, and that would then carry tension at zero speed, is
  /// held at its length with the others (it would come back within
  /// 2 v / d'' and the impacts accumulate: thousands in a millisecond
  /// without it). Never gains energy; beyond the plastic impact it removes
  /// about the captured cables' separation energy, which the re-impact
  /// would have taken (of the order of 1/2 m_eff v_c^2, 5e-7 J for 1 kg;
  /// at most 1.12 times 1/2 s^T A_KK^-1 s over 3429 random captures,
  /// tests/test_slack_model.cpp).
  double capture_speed_mps = 1e-3;
};

/// Throws std::invalid_argument, the message starting with `who` and naming
/// the field and value, unless EA (elastic cables) is finite and > 0 N, the
/// damping finite and >= 0 N s/m and the capture speed finite and >= 0 m/s.
/// The check of simbody::CableSet and SimbodyPlant.
void requireValid(const CableSetOptions& options, const std::string& who);

}  // namespace cddr
