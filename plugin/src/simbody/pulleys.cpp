// Pulleys, their friction and their encoders; see cddr/simbody/pulleys.hpp.
#include "cddr/simbody/pulleys.hpp"

#include "../format.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cddr::simbody {
namespace {

using SimTK::MobilizerQIndex;
using SimTK::MobilizerUIndex;
using SimTK::State;

// tau_f_i = -tau_c_i tanh(betad_i / w_s_i) on pin i (robot.hpp).
class PulleyFrictionImpl final : public SimTK::Force::Custom::Implementation {
 public:
  PulleyFrictionImpl(std::vector<SimTK::MobilizedBody::Pin> pins, std::vector<Pulley> params)
      : m_pins(std::move(pins)), m_params(std::move(params)) {}
  void calcForce(const State& s, SimTK::Vector_<SimTK::SpatialVec>&, SimTK::Vector_<SimTK::Vec3>&,
                 SimTK::Vector& mobilityForces) const override {
    for (size_t i = 0; i < m_pins.size(); ++i) {
      const Pulley& p = m_params[i];
      const double betad = m_pins[i].getOneU(s, MobilizerUIndex(0));
      m_pins[i].applyOneMobilityForce(s, MobilizerUIndex(0),
                                      coulombFrictionTorque(p.coulomb_Nm, p.coulomb_speed_radps, betad),
                                      mobilityForces);
    }
  }
  SimTK::Real calcPotentialEnergy(const State&) const override { return 0; }
  bool dependsOnlyOnPositions() const override { return false; }

 private:
  std::vector<SimTK::MobilizedBody::Pin> m_pins;
  std::vector<Pulley> m_params;
};

PulleyFrictionImpl* checkedFriction(const std::vector<SimTK::MobilizedBody::Pin>& pins,
                                    const std::vector<Pulley>& params) {
  if (pins.size() != params.size())
    throw std::invalid_argument("pulley friction: " + std::to_string(pins.size()) + " pulleys but " +
                                std::to_string(params.size()) + " friction parameters");
  for (size_t i = 0; i < params.size(); ++i) {
    const std::string name = "pulley friction: pulley " + std::to_string(i + 1) + ": ";
    if (!(params[i].coulomb_Nm >= 0) || !std::isfinite(params[i].coulomb_Nm))
      throw std::invalid_argument(name + "coulomb = " + detail::formatValue(params[i].coulomb_Nm) +
                                  " N m must be finite and >= 0");
    if (!(params[i].coulomb_speed_radps > 0) || !std::isfinite(params[i].coulomb_speed_radps))
      throw std::invalid_argument(name + "coulomb_speed = " + detail::formatValue(params[i].coulomb_speed_radps) +
                                  " rad/s must be finite and > 0");
  }
  return new PulleyFrictionImpl(pins, params);
}

}  // namespace

SimTK::MobilizedBody::Pin addPulley(SimTK::SimbodyMatterSubsystem& matter, SimTK::GeneralForceSubsystem& forces,
                                    const SimTK::Vec3& axle_G, const Pulley& p) {
  if (!(p.inertia_kgm2 > 0) || !std::isfinite(p.inertia_kgm2))
    throw std::invalid_argument("pulley: inertia = " + detail::formatValue(p.inertia_kgm2) +
                                " kg m^2 must be finite and > 0");
  if (!(p.damping_Nms >= 0) || !std::isfinite(p.damping_Nms))
    throw std::invalid_argument("pulley: damping = " + detail::formatValue(p.damping_Nms) +
                                " N m s must be finite and >= 0");
  if (!axle_G.isFinite()) throw std::invalid_argument("pulley: the axle position must be finite");
  // Inertia J about the pin (z) axis; its mass is irrelevant (it sits on the
  // axis) but must be positive.
  const double J = p.inertia_kgm2;
  SimTK::Body::Rigid body(SimTK::MassProperties(0.1, SimTK::Vec3(0), SimTK::Inertia(J, J, J)));
  SimTK::MobilizedBody::Pin pin(matter.Ground(), SimTK::Transform(axle_G), body, SimTK::Transform());
  SimTK::Force::MobilityLinearDamper(forces, pin, MobilizerUIndex(0), p.damping_Nms);
  return pin;
}

PulleyFriction::PulleyFriction(SimTK::GeneralForceSubsystem& forces,
                               const std::vector<SimTK::MobilizedBody::Pin>& pulleys,
                               const std::vector<Pulley>& params)
    : SimTK::Force::Custom(forces, checkedFriction(pulleys, params)) {}

Encoders::Encoders(std::vector<SimTK::MobilizedBody::Pin> pulleys) : m_pins(std::move(pulleys)) {}

VecN Encoders::getAngles(const State& s) const {
  VecN b(m_pins.size());
  for (size_t i = 0; i < m_pins.size(); ++i) b[static_cast<Eigen::Index>(i)] = m_pins[i].getOneQ(s, MobilizerQIndex(0));
  return b;
}

VecN Encoders::getRates(const State& s) const {
  VecN b(m_pins.size());
  for (size_t i = 0; i < m_pins.size(); ++i) b[static_cast<Eigen::Index>(i)] = m_pins[i].getOneU(s, MobilizerUIndex(0));
  return b;
}

}  // namespace cddr::simbody
