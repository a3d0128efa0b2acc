// The high-fidelity plant: a Simbody multibody model of the CDDR.
//
//   * End effector: a point mass on a Translation mobilizer (it stays in the
//     plane: every force on it lies in the plane).
//   * Pulleys: one Pin mobilizer per cable, inertia J_i about its axis, with
//     a MobilityLinearDamper c_i and, when tau_c_i > 0, the smooth Coulomb
//     friction tau_f = -tau_c tanh(betad / w_s) of robot.hpp (a Force::Custom
//     on the pin mobility). The pin angle is beta_i.
//   * Cables (the unilateral cable convention, written once):
//       d_i = |X - A_i| + r_i beta_i           path length taken up, m
//       taut:  d_i = L0_i is a holonomic Simbody constraint whose multiplier
//              is the tension T_i >= 0 (force -T_i u_i on the mass, torque
//              -r_i T_i on pulley i);
//       slack: d_i < L0_i, no force; the constraint is disabled;
//       taut -> slack when T_i would become negative (event witness T_i);
//       slack -> taut when d_i reaches L0_i again (witness L0_i - d_i), with
//              a plastic, mass-weighted impact that removes the closing speed
//              of every cable taut after the impact (a small active set:
//              cables whose impulse would be negative stay slack).
//     The cable power of cable i is -T_i (u_i . Xd + r_i betad_i), zero while
//     taut and rigid; the elastic model dissipates through its damping.
//     Elastic cables (per scenario): tension-only spring-damper
//       T_i = max(0, EA/l_i (d_i - L0_i) + c_a d(d_i)/dt) while d_i > L0_i,
//     with l_i = L0_i - r_i beta_i the free length, so stiffness EA/l_i
//     changes with length.
//   * Controller: a Force::Custom element that applies tau to the pins, from
//     the controller evaluated continuously or held between control ticks.
//     The held value is a discrete variable of the Simbody State; the run
//     loop (plugin/src/run_clock.hpp, shared with the reduced plant) stops
//     the integrator exactly at each tick, writes the new output into the
//     state and restarts it. Output samples are interpolated between steps
//     and never move a tick.
#pragma once

#include "cddr/plant.hpp"

#include <memory>

namespace cddr {

enum class CableModel { Rigid, Elastic };

struct CableParams {
  CableModel model = CableModel::Rigid;
  double stiffness_EA_N = 1e5;   ///< EA, N (elastic)
  double damping_Nspm = 10.0;    ///< axial damping, N s/m (elastic)
};

struct SimbodyPlantOptions {
  CableParams cable;
  /// Capture speed, m/s. At a re-tightening impact, a touching cable whose
  /// plastic impulse would have to pull (negative) stays taut when the
  /// separation it prevents is below this; and a slack cable touching its
  /// anchor side joins the impact unless it opens faster than this. Without
  /// it, cables pulled in by their motors rattle in an endless chain of
  /// micro-impacts (seen: 7051 events in 0.27 s on the 4-cable paper case).
  /// The energy it can add per event is 1/2 m v^2 ~ 5e-7 J for 1 kg.
  double capture_speed_mps = 1e-3;
};

class SimbodyPlant final : public Plant {
 public:
  SimbodyPlant(std::shared_ptr<const CartesianController> controller,
               SimbodyPlantOptions options = {});
  ~SimbodyPlant() override;
  SimulationResult simulate(const SimulationOptions& options) const override;
  std::string name() const override { return "simbody"; }

  /// A run with constant motor torques tau (N m, one per cable) and no
  /// controller, from rest at `options.initial_position_m` (NaN: the origin).
  /// Rows carry no reference and no controller output.
  static SimulationResult simulateConstantTorques(const Robot& robot, const VecN& tau_Nm,
                                                  const SimulationOptions& options,
                                                  SimbodyPlantOptions plant_options = {});

 private:
  std::shared_ptr<const CartesianController> m_controller;
  SimbodyPlantOptions m_options;
};

}  // namespace cddr
