// The paper's controller (Sec. 4, Fig. 4): encoder feedback -> forward
// kinematics -> Cartesian PD + feedforward (eq. 14) -> tension allocation ->
// motor torques.
#pragma once

#include "cddr/allocator.hpp"
#include "cddr/robot.hpp"
#include "cddr/trajectory.hpp"

#include <memory>

namespace cddr {

/// Units of the virtual input F_V of eq. (12)-(14).
enum class VirtualInput {
  Force,   ///< F_V in N: eq. (11) divided by r; gains in N/m and N s/m. The
           ///< paper's reported errors (~4 cm, ~2 cm) come out this way.
  Torque   ///< F_V = S tau in N m, eq. (11)-(14) read literally (equal radii).
};

struct ControllerParams {
  double kp = 2000.0;         ///< K_P (N/m, or N m/m under Torque)
  double kd = 10.0;           ///< K_D (N s/m, or N m s/m under Torque)
  bool feedforward = true;    ///< include M_eq(X_R) Xdd_R
  VirtualInput virtual_input = VirtualInput::Force;
  double rate_hz = 0.0;       ///< 0: continuous; else sample-and-hold rate
};

/// Everything the controller computed at one instant (for logging too).
struct ControlOutput {
  Vec2 X_hat = Vec2::Zero();     ///< X from forward kinematics, m
  Vec2 Xd_hat = Vec2::Zero();    ///< Xd from the encoder rates, m/s
  Reference ref;                 ///< X_R, Xd_R, Xdd_R
  Vec2 error = Vec2::Zero();     ///< e = X_R - X_hat, m
  Vec2 error_rate = Vec2::Zero();///< edot, m/s
  Vec2 F_V = Vec2::Zero();       ///< eq. (14): N (Force) or N m (Torque)
  Vec2 wrench_N = Vec2::Zero();  ///< the cable force asked of the allocator, N
  VecN tension_cmd_N;            ///< allocated tensions T, N
  VecN tau_Nm;                   ///< motor torques tau = R T, N m
  AllocationStatus status = AllocationStatus::Optimal;
};

class CartesianController {
 public:
  /// Throws std::invalid_argument on negative gains, a negative rate, or the
  /// torque reading with unequal pulley radii.
  CartesianController(std::shared_ptr<const Robot> robot,
                      std::shared_ptr<const Trajectory> trajectory,
                      std::shared_ptr<const TensionAllocator> allocator,
                      ControllerParams params);

  /// One evaluation from encoder angles beta (rad) and rates betad (rad/s) at
  /// time t (s). Pure: no state is kept between calls.
  ControlOutput compute(double t_s, const VecN& beta_rad, const VecN& betad_radps) const;

  const ControllerParams& params() const { return m_params; }
  const Robot& robot() const { return *m_robot; }
  const Trajectory& trajectory() const { return *m_trajectory; }
  const TensionAllocator& allocator() const { return *m_allocator; }

 private:
  std::shared_ptr<const Robot> m_robot;
  std::shared_ptr<const Trajectory> m_trajectory;
  std::shared_ptr<const TensionAllocator> m_allocator;
  ControllerParams m_params;
};

}  // namespace cddr
