// Motor pulleys for any Simbody model: the pulley body on its pin, its
// viscous damping, its Coulomb friction, and the shaft encoders a controller
// reads.
//
// A pulley is a Pin on Ground whose angle is beta (rad), with inertia J
// (kg m^2) about the pin axis and the viscous torque -c betad (N m) of eq. (3);
// PulleyFriction adds the smooth Coulomb torque of robot.hpp,
// tau_f = -tau_c tanh(betad / w_s) (N m).
#pragma once

#include "cddr/robot.hpp"

#include <Simbody.h>

#include <vector>

namespace cddr::simbody {

/// Adds pulley `p` to `matter` on a Pin about Ground's z axis at `axle_G`
/// (m), with a Force::MobilityLinearDamper of p.damping_Nms in `forces`
/// (its friction is a separate force element, PulleyFriction). beta = 0 in
/// the default State. Throws std::invalid_argument when J <= 0 or c < 0.
SimTK::MobilizedBody::Pin addPulley(SimTK::SimbodyMatterSubsystem& matter,
                                    SimTK::GeneralForceSubsystem& forces, const SimTK::Vec3& axle_G,
                                    const Pulley& p);

/// The smooth Coulomb friction tau_f_i = -tau_c_i tanh(betad_i / w_s_i) on
/// each pin (N m), a Force::Custom element. A handle, like Simbody's forces.
class PulleyFriction : public SimTK::Force::Custom {
 public:
  /// pulleys[i] carries the friction of params[i] (coulomb_Nm,
  /// coulomb_speed_radps; other fields unused). Throws std::invalid_argument
  /// when the sizes differ, tau_c < 0 or w_s <= 0.
  PulleyFriction(SimTK::GeneralForceSubsystem& forces, const std::vector<SimTK::MobilizedBody::Pin>& pulleys,
                 const std::vector<Pulley>& params);
};

/// Shaft encoders on a set of pulley pins: the only part of the State that
/// a controller may read (cddr's controller applies its own measurement
/// model, noise and quantisation, to these readings; ControllerParams).
class Encoders {
 public:
  Encoders() = default;
  explicit Encoders(std::vector<SimTK::MobilizedBody::Pin> pulleys);
  int getNumEncoders() const { return static_cast<int>(m_pins.size()); }
  const SimTK::MobilizedBody::Pin& getPulley(int i) const { return m_pins.at(static_cast<size_t>(i)); }
  /// Shaft angles beta_i, rad (Stage::Position).
  VecN getAngles(const SimTK::State& s) const;
  /// Shaft rates betad_i, rad/s (Stage::Velocity).
  VecN getRates(const SimTK::State& s) const;

 private:
  std::vector<SimTK::MobilizedBody::Pin> m_pins;
};

}  // namespace cddr::simbody
