// The high-fidelity plant: a Simbody multibody model of the CDDR, assembled
// from the public components of cddr/simbody/ (the ones a Simbody user puts
// into a model of their own):
//
//   * End effector: a point mass on a Translation mobilizer (it stays in the
//     plane: every force on it lies in the plane).
//   * Pulleys (simbody::addPulley): one Pin on Ground per cable, inertia J_i
//     about its axis, a MobilityLinearDamper c_i and, when tau_c_i > 0,
//     simbody::PulleyFriction, tau_f = -tau_c tanh(betad / w_s) (robot.hpp).
//     The pin angle is beta_i.
//   * Cables (simbody::CableSet, which states the unilateral convention):
//     d_i = |X - A_i| + r_i beta_i = L0_i = |A_i| while taut, rigid or elastic.
//     With a tangent exit (Pulley::exit) the cable leaves the drum centred
//     on A_i tangentially and |X - A_i| is the robot's path length L_i(X) =
//     l_i + r_i phi_i (cddr/pulley_exit.hpp), with the same wrap and the same
//     reference of phi_i, so that L0_i and beta = 0 at q = 0 are the robot's.
//     The cable power of cable i is -T_i (u_i . Xd + r_i betad_i), zero while
//     taut and rigid; the elastic model dissipates through its damping.
//   * Controller (simbody::ControllerForce): the torques of the controller
//     evaluated continuously or held between control ticks (a discrete
//     variable of the State), reading only the simbody::Encoders. The run
//     loop (plugin/src/run_clock.hpp, shared with the reduced plant) stops
//     the integrator exactly at each tick, has the element update its held
//     output and restarts it. Output samples are interpolated within the
//     integrator's steps, which never see them: the physics is the same,
//     bit for bit, at any output rate.
#pragma once

#include "cddr/cable_model.hpp"
#include "cddr/plant.hpp"

#include <memory>

namespace cddr {

/// Simbody's error-controlled integrators that the plant can use. Measured on
/// the paper's cases (README, "Integrators and the default accuracy";
/// bench_integrators.cpp), the cheapest within 1e-6 m of a tight reference:
/// RungeKuttaMerson (the default) under continuous control and at control
/// rates up to 500 Hz; RungeKutta3 when 1 kHz or faster ticks bound the
/// steps, at accuracy 1e-6 or looser (the scenario runner's `auto`).
/// TimeStepping is the other method for the cables (RigidCableMethod::
/// TimeStepping): simbody::CableTimeStepper at the fixed step time_step_s.
enum class SimbodyIntegrator { RungeKuttaMerson, RungeKutta3, RungeKuttaFeldberg, RungeKutta2, Verlet,
                               SemiExplicitEuler2, CPodes, TimeStepping };

/// The plant's options: those of its cable set and the integrator.
struct SimbodyPlantOptions : CableSetOptions {
  SimbodyIntegrator integrator = SimbodyIntegrator::RungeKuttaMerson;
  /// Continuous control: one full allocation at the start of each integrator
  /// step, whose active set the step's stages and samples continue where it
  /// certifies as optimal (ControllerForce::beginStep). Same answers to the
  /// allocator's tolerance; what it saves is the cost of Ipopt's solves. Only
  /// where CartesianController::usesNear() (Ipopt, static allocation); no
  /// effect elsewhere. False: a full allocation at every evaluation.
  bool anchor_allocations = true;
  /// The step h of SimbodyIntegrator::TimeStepping, s (> 0; a step is cut
  /// short where it would pass a control tick or the end).
  double time_step_s = 1e-3;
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
