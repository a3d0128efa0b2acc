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

/// The cable model and the impact rule of a cable set, shared by its cables.
struct CableSetOptions {
  CableParams cable;  ///< rigid or elastic (EA, axial damping)
  /// Capture speed, m/s. At a re-tightening impact, a touching cable whose
  /// plastic impulse would have to pull (negative) stays taut when the
  /// separation it prevents is below this; and a slack cable touching its
  /// anchor side joins the impact unless it opens faster than this. Without
  /// it, cables pulled in by their motors rattle in an endless chain of
  /// micro-impacts (seen: 7051 events in 0.27 s on the 4-cable paper case).
  /// The energy it can add per event is 1/2 m v^2 ~ 5e-7 J for 1 kg.
  double capture_speed_mps = 1e-3;
};

/// Throws std::invalid_argument, the message starting with `who` and naming
/// the field and value, unless EA (elastic cables) is finite and > 0 N, the
/// damping finite and >= 0 N s/m and the capture speed finite and >= 0 m/s.
/// The check of simbody::CableSet and SimbodyPlant.
void requireValid(const CableSetOptions& options, const std::string& who);

}  // namespace cddr
