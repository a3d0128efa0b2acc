#include "cddr/controller.hpp"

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
  if (!(m_params.kp >= 0)) throw std::invalid_argument("controller: kp = " + std::to_string(m_params.kp) + " must be >= 0");
  if (!(m_params.kd >= 0)) throw std::invalid_argument("controller: kd = " + std::to_string(m_params.kd) + " must be >= 0");
  if (!(m_params.rate_hz >= 0))
    throw std::invalid_argument("controller: rate_hz = " + std::to_string(m_params.rate_hz) + " must be >= 0");
  if (m_params.virtual_input == VirtualInput::Torque && !m_robot->equalRadii())
    throw std::invalid_argument(
        "controller: virtual_input torque reads eq. (11)-(14) with one pulley radius r; "
        "the pulley radii differ, use virtual_input force");
}

ControlOutput CartesianController::compute(double t, const VecN& beta, const VecN& betad) const {
  const Robot& robot = *m_robot;
  ControlOutput out;
  // Feedback (Sec. 4): encoder angles -> cable lengths -> forward kinematics.
  out.X_hat = robot.forwardKinematics(robot.lengthsFromAngles(beta));
  out.Xd_hat = robot.velocityFromRates(out.X_hat, betad);
  out.ref = m_trajectory->at(t);
  out.error = out.ref.X - out.X_hat;
  out.error_rate = out.ref.Xd - out.Xd_hat;

  // eq. (14): F_V = M_eq(X_R) Xdd_R + K_P e + K_D edot. robot.massMatrix is
  // eq. (11a) divided by r (newtons); under the torque reading M_eq = r M.
  const bool torque = m_params.virtual_input == VirtualInput::Torque;
  const double r = robot.radii()[0];
  out.F_V = m_params.kp * out.error + m_params.kd * out.error_rate;
  if (m_params.feedforward) {
    const Mat2 M_eq = torque ? Mat2(r * robot.massMatrix(out.ref.X)) : robot.massMatrix(out.ref.X);
    out.F_V += M_eq * out.ref.Xdd;
  }

  // Allocation: S T = W with W the cable force in N (F_V = S tau = r S T
  // under the torque reading, so W = F_V / r there), then tau = R T.
  out.wrench_N = torque ? Vec2(out.F_V / r) : out.F_V;
  const AllocationResult alloc = m_allocator->allocate(robot.structureMatrix(out.X_hat), out.wrench_N);
  out.status = alloc.status;
  out.tension_cmd_N = alloc.tensions_N;
  out.tau_Nm = robot.radii().cwiseProduct(alloc.tensions_N);
  return out;
}

}  // namespace cddr
