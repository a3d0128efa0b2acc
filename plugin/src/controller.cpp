#include "cddr/controller.hpp"

#include "format.hpp"

#include "controller_stages.hpp"

#include <cmath>
#include <utility>
#include <stdexcept>
#include <string>

namespace cddr {

CartesianController::CartesianController(std::shared_ptr<const Robot> robot,
                                         std::shared_ptr<const Trajectory> trajectory,
                                         std::shared_ptr<const TensionAllocator> allocator,
                                         ControllerParams params)
    : m_robot(std::move(robot)),
      m_trajectory(std::move(trajectory)),
      m_allocator(std::move(allocator)),
      m_params(params) {
  if (!m_robot || !m_trajectory || !m_allocator)
    throw std::invalid_argument("controller: robot, trajectory and allocator are required");
  if (!(m_params.kp >= 0)) throw std::invalid_argument("controller: kp = " + detail::formatValue(m_params.kp) + " must be >= 0");
  if (!(m_params.kd >= 0)) throw std::invalid_argument("controller: kd = " + detail::formatValue(m_params.kd) + " must be >= 0");
  if (!(m_params.rate_hz >= 0))
    throw std::invalid_argument("controller: rate_hz = " + detail::formatValue(m_params.rate_hz) + " must be >= 0");
  if (!(m_params.tau_min_Nm < m_params.tau_max_Nm))
    throw std::invalid_argument("controller: tau_min = " + detail::formatValue(m_params.tau_min_Nm) +
                                " N m must be < tau_max = " + detail::formatValue(m_params.tau_max_Nm) + " N m");
  if (m_params.encoder_counts_per_rev < 0)
    throw std::invalid_argument("controller: encoder_counts_per_rev = " +
                                std::to_string(m_params.encoder_counts_per_rev) + " must be >= 0");
  if (!(m_params.encoder_noise_rad >= 0) || !std::isfinite(m_params.encoder_noise_rad))
    throw std::invalid_argument("controller: encoder_noise = " + detail::formatValue(m_params.encoder_noise_rad) +
                                " rad must be finite and >= 0");
  if (m_params.rate_measurement == RateMeasurement::Differenced && !(m_params.rate_hz > 0))
    throw std::invalid_argument(
        "controller: differenced rate measurement needs a sampled controller (rate_hz > 0), got rate_hz = " +
        detail::formatValue(m_params.rate_hz));
  const int d = m_robot->dofs();
  for (const auto& [name, axes] : {std::pair{"kp", &m_params.kp_axes}, std::pair{"kd", &m_params.kd_axes}}) {
    if (axes->empty() && m_robot->hasPlatform())
      throw std::invalid_argument(std::string("controller: a platform needs per-axis gains ") + name +
                                  " = [x, y, theta] (its theta gain has other units)");
    if (!axes->empty() && static_cast<int>(axes->size()) != d)
      throw std::invalid_argument(std::string("controller: ") + name + " has " + std::to_string(axes->size()) +
                                  " gains for a pose of " + std::to_string(d) + " coordinates (x, y" +
                                  (d == 3 ? ", theta)" : ")"));
    for (size_t k = 0; k < axes->size(); ++k)
      if (!((*axes)[k] >= 0) || !std::isfinite((*axes)[k]))
        throw std::invalid_argument(std::string("controller: ") + name + "[" + std::to_string(k + 1) +
                                    "] = " + detail::formatValue((*axes)[k]) + " must be finite and >= 0");
  }
  // Last: the torque reading's check on the radii (VirtualInputScale).
  m_stages = std::make_shared<const detail::ControllerStages>(*m_robot, m_params);
}

std::shared_ptr<const CartesianController> CartesianController::withParams(
    const ControllerParams& params, std::shared_ptr<const TensionAllocator> allocator) const {
  return std::make_shared<const CartesianController>(m_robot, m_trajectory, allocator ? allocator : m_allocator,
                                                     params);
}

AllocationResult allocationOf(const ControlOutput& out) {
  AllocationResult a;
  a.tensions_N = out.tension_cmd_N;
  a.status = out.status;
  return a;
}

bool CartesianController::usesNear() const {
  return m_stages->allocation == Allocation::Static && m_allocator->usesNear();
}

VecN CartesianController::measureAngles(double t, const VecN& beta) const {
  return m_stages->sensing.angles(t, beta);
}

// Fig. 4, one stage per line (controller_stages.hpp).
ControlOutput CartesianController::compute(double t, const VecN& beta_true, const VecN& betad_true,
                                           const ControlOutput* previous, const AllocationResult* near) const {
  const detail::ControllerStages& stage = *m_stages;
  const Robot& robot = *m_robot;
  ControlOutput out;
  out.t_s = t;
  const Reference ref = m_trajectory->at(t);
  stage.sensing.read(t, beta_true, betad_true, previous, out);  // encoders: beta, betad
  detail::estimateState(robot, ref, previous, out);             // forward kinematics: X^, Xd^
  detail::trackReference(ref, out);                             // e = X_R - X^, edot
  stage.law->apply(robot, out);                                 // F_V, and W for the allocator
  if (stage.commandsAcceleration) {                             // eq. (11') solved for Xdd
    const VecD qdd = robot.acceleration(detail::estimatedPose(robot, out), detail::estimatedRate(robot, out),
                                        detail::requestedWrench(robot, out));
    out.Xdd_cmd = qdd.head<2>();
    if (robot.hasPlatform()) out.thetadd_cmd = qdd[2];
  }
  if (stage.allocation == Allocation::Static)                   // W -> T, tau
    detail::allocateStatic(robot, *m_allocator, out, near);
  else
    detail::allocateDynamic(robot, *m_allocator, m_params, out);
  stage.limits.apply(out);                                      // motor torque limits
  return out;
}

}  // namespace cddr
