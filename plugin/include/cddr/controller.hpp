// The paper's controller (Sec. 4, Fig. 4): encoder feedback -> forward
// kinematics -> Cartesian PD + feedforward (eq. 14) -> tension allocation ->
// motor torques.
#pragma once

#include "cddr/allocator.hpp"
#include "cddr/robot.hpp"
#include "cddr/trajectory.hpp"

#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

namespace cddr {

namespace detail {
struct ControllerStages;  // controller_stages.hpp
}

/// Units of the virtual input F_V of eq. (12)-(14).
enum class VirtualInput {
  Force,   ///< F_V in N: eq. (11) divided by r; gains in N/m and N s/m. The
           ///< paper's reported errors (~4 cm, ~2 cm) come out this way.
  Torque   ///< F_V = S tau in N m, eq. (11)-(14) read literally (equal radii).
};

/// Where the controller's pulley rates come from.
enum class RateMeasurement {
  Exact,       ///< the true rates (an ideal tachometer); the paper's assumption
  Differenced  ///< backward difference of successive encoder readings,
               ///< (beta_meas(t_k) - beta_meas(t_k-1)) / (t_k - t_k-1), so that
               ///< quantisation and noise reach the velocity feedback as on a
               ///< real controller. Needs a sampled controller (rate_hz > 0);
               ///< the first sample reads zero rates (the plants start at rest).
};

/// Control law for F_V.
enum class ControlLaw {
  PdFeedforward,   ///< eq. (14): F_V = M_eq(X_R) Xdd_R + K_P e + K_D edot (the paper);
                   ///< the allocator produces F_V - m g - F_ext (gravity_compensation)
  ComputedTorque   ///< F_V = M_eq(X^) a + N(X^, Xd^) - m g - F_ext (the last two with
                   ///< gravity_compensation) with
                   ///< a = Xdd_R + (K_P e + K_D edot) / m: eq. (13) inverted at the
                   ///< measured state. Gains keep their units (N/m, N s/m; under
                   ///< Torque N m/m, divided by r m); the nominal error dynamics are
                   ///< e'' + (K_D/m) e' + (K_P/m) e = 0 (for the paper's m = 1 kg
                   ///< this is M_eq (Xdd_R + K_D edot + K_P e) + N read literally).
};

/// How F_V becomes motor torques.
enum class Allocation {
  Static,   ///< the paper: S T = F_V (N), tau = R T. The tensions the cables
            ///< really carry, eq. (4), then differ by the pulley dynamics
            ///< and may go negative (slack).
  Dynamic   ///< the acceleration F_V commands on eq. (11'),
            ///< Xdd_cmd = M^-1 (F_V - N + m g + F_ext), is what the point mass
            ///< must do: S T = m (Xdd_cmd - g) - F_ext with
            ///< T_min <= T <= T_max, and tau = R T + J betadd_cmd + C betad with
            ///< betadd_cmd = dbeta/dX Xdd_cmd + d/dt(dbeta/dX) Xd, plus the
            ///< pulley friction -tau_f(betad) when the robot has Coulomb friction.
            ///< With exact feedback the cables then carry exactly T (eq. 4).
            ///< Motor torque limits become per-cable tension bounds. When the
            ///< limits cannot deliver Xdd_cmd, the closest acceleration they can
            ///< is delivered instead (least ||S T - m (Xdd_cmd - g) + F_ext||,
            ///< ControlOutput::acceleration_shortfall_mps2), so the cables stay
            ///< taut at T >= T_min while the motors saturate.
            ///< A platform: the same on its pose q = (x, y, theta), with
            ///< S T = diag(m, m, I_G) qdd_cmd - {m g + F_ext; 0} (3 x n S),
            ///< betadd_cmd = dbeta/dq qdd_cmd + d/dt(dbeta/dq) qd, and the
            ///< closest acceleration in the kinetic metric of diag(m, m, I_G)
            ///< (the moment error divided by the radius of gyration
            ///< k_G = sqrt(I_G / m)). A momentless platform is allocated as
            ///< the point mass (thetadd_cmd = 0).
};

struct ControllerParams {
  double kp = 2000.0;         ///< K_P (N/m, or N m/m under Torque)
  double kd = 10.0;           ///< K_D (N s/m, or N m s/m under Torque)
  /// Per-axis gains: K_P = diag(kp_axes), K_D = diag(kd_axes) on the pose
  /// (x, y[, theta]): N/m, N/m[, N m/rad] and N s/m, N s/m[, N m s/rad]
  /// (each times r under Torque). Empty: kp and kd on x and y. A platform
  /// needs three of each (its theta gains have other units).
  std::vector<double> kp_axes, kd_axes;
  bool feedforward = true;    ///< include M_eq(X_R) Xdd_R
  VirtualInput virtual_input = VirtualInput::Force;
  double rate_hz = 0.0;       ///< 0: continuous; else sample-and-hold rate

  // ---- Beyond the paper (defaults reproduce the paper's controller exactly)
  ControlLaw law = ControlLaw::PdFeedforward;
  Allocation allocation = Allocation::Static;
  /// Motor torque limits, N m, the same for every motor (tau_min < tau_max).
  /// Static allocation: tau is clipped after allocation (ControlOutput::saturated).
  /// Dynamic allocation: they are constraints of the allocation.
  double tau_min_Nm = -std::numeric_limits<double>::infinity();
  double tau_max_Nm = std::numeric_limits<double>::infinity();
  /// Encoder counts per pulley revolution; 0 = ideal (no quantisation).
  /// beta is rounded to the nearest count (error <= half a count, pi/counts rad).
  long encoder_counts_per_rev = 0;
  /// Standard deviation of Gaussian noise on each measured angle, rad (added
  /// before quantisation). The noise is a pure function of (seed, t, cable):
  /// the same call gives the same reading, whatever the call history.
  double encoder_noise_rad = 0.0;
  std::uint64_t noise_seed = 1;
  RateMeasurement rate_measurement = RateMeasurement::Exact;
  /// Add -m g - F_ext (the known weight and environment force, N) to the
  /// cable wrench the allocator must produce, so that the law's F_V acts on
  /// the tracking error alone. Without it, eq. (14) on a vertical robot
  /// settles m g / K_P below the reference. No effect when g = 0 and F_ext = 0
  /// (the paper). Computed torque includes the same term in its model
  /// inversion, and leaves it out when this is false.
  bool gravity_compensation = true;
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
  // ---- Beyond the paper
  bool allocation_continued = false;  ///< T continued a nearby output's active set (no solve; see compute)
  double t_s = 0;                ///< time of the reading, s
  VecN beta_measured_rad;        ///< the angles fed to forward kinematics (after noise/quantisation)
  VecN betad_measured_radps;     ///< the rates fed back (exact or differenced), rad/s
  Vec2 Xdd_cmd = Vec2::Zero();   ///< commanded acceleration M^-1 (F_V - N + m g + F_ext), m/s^2 (delivered)
                                 ///< (computed for Dynamic allocation and ComputedTorque; else zero)
  bool saturated = false;        ///< some tau_i was clipped (Static) or sits on a torque limit (Dynamic)
  int saturated_motors = 0;      ///< how many
  /// Dynamic: |Xdd_cmd - the law's acceleration|, m/s^2; > 0 when the tension and
  /// torque limits cannot deliver the law's acceleration and Xdd_cmd is the closest they can.
  /// A platform: sqrt(|dXdd|^2 + (k_G dthetadd)^2), k_G = sqrt(I_G / m) its radius of gyration.
  double acceleration_shortfall_mps2 = 0;
  // ---- A platform's orientation (all zero for the point mass)
  double theta_hat_rad = 0;        ///< theta from forward kinematics, rad
  double thetad_hat_radps = 0;     ///< its rate from the encoder rates, rad/s
  double theta_error_rad = 0;      ///< e_theta = theta_R - theta^, rad
  double thetad_error_radps = 0;   ///< rad/s
  double moment_V = 0;             ///< the moment entry of F_V: N m (Force) or N m^2 (Torque)
  double moment_N = 0;             ///< the moment asked of the allocator (third row of S T), N m
  double thetadd_cmd = 0;          ///< the commanded angular acceleration, rad/s^2 (as Xdd_cmd)
  PoseStatus estimate = PoseStatus::Ok;  ///< forward kinematics' outcome (platform)
};

/// Nearest encoder count: round(beta counts / 2 pi) 2 pi / counts (counts > 0).
double quantizeAngle(double beta_rad, long counts_per_rev);
/// Standard normal sample that is a pure function of (seed, t, index)
/// (splitmix64 of the bits of t, Box-Muller).
double hashedGaussian(std::uint64_t seed, double t_s, int index);

/// The allocation an output holds (its commanded tensions and status): the
/// `near` answer that CartesianController::compute offers the allocator.
AllocationResult allocationOf(const ControlOutput& out);

class CartesianController {
 public:
  /// Throws std::invalid_argument on negative gains, a negative rate, or the
  /// torque reading with unequal pulley radii.
  CartesianController(std::shared_ptr<const Robot> robot,
                      std::shared_ptr<const Trajectory> trajectory,
                      std::shared_ptr<const TensionAllocator> allocator,
                      ControllerParams params);

  /// One evaluation from encoder angles beta (rad) and rates betad (rad/s) at
  /// time t (s). Pure: no state is kept between calls. `previous`: the
  /// output of the previous control sample (nullptr at the first), whose
  /// reading the Differenced rate measurement needs; ignored otherwise.
  /// `near` (may be null): the allocation at a nearby instant (the start of
  /// the integrator step this evaluation belongs to), offered to the static
  /// allocation as TensionAllocator::allocate(S, W, near): the answer is the
  /// same to the allocator's tolerance, found without a solve when near's
  /// active set still holds (ControlOutput::allocation_continued).
  ControlOutput compute(double t_s, const VecN& beta_rad, const VecN& betad_radps,
                        const ControlOutput* previous = nullptr, const AllocationResult* near = nullptr) const;

  /// The encoder reading at t of the true angles beta: beta + noise, quantised.
  /// Identity with the default parameters.
  VecN measureAngles(double t_s, const VecN& beta_rad) const;

  /// The same robot and trajectory with other parameters, and the same
  /// allocator unless one is given (the pre-flight check evaluates
  /// ideal-sensing variants of a controller with the exact allocator).
  std::shared_ptr<const CartesianController> withParams(
      const ControllerParams& params, std::shared_ptr<const TensionAllocator> allocator = nullptr) const;

  const ControllerParams& params() const { return m_params; }
  const Robot& robot() const { return *m_robot; }
  const Trajectory& trajectory() const { return *m_trajectory; }
  const TensionAllocator& allocator() const { return *m_allocator; }
  /// True when compute()'s `near` can save work: static allocation with an
  /// allocator whose `near` overloads do (TensionAllocator::usesNear).
  bool usesNear() const;

 private:
  std::shared_ptr<const Robot> m_robot;
  std::shared_ptr<const Trajectory> m_trajectory;
  std::shared_ptr<const TensionAllocator> m_allocator;
  ControllerParams m_params;
  /// The stages of compute (sensing, the law with the units of F_V, the
  /// allocation, the torque limits), built once from m_params
  /// (plugin/src/controller_stages.hpp).
  std::shared_ptr<const detail::ControllerStages> m_stages;
};

}  // namespace cddr
