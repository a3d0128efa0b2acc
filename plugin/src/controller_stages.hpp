// The stages of CartesianController::compute, in the order of the paper's
// control architecture (Sec. 4, Fig. 4) and the order compute runs them:
//
//   sensing     Encoders       true beta, betad -> the readings (noise,
//                              quantisation; exact or differenced rates)
//   estimation  estimateState  readings -> X^ (forward kinematics), Xd^ (eq. 8)
//   reference   trackReference X_R, Xd_R, Xdd_R and e = X_R - X^, edot
//   law         Law            F_V (eq. 14 or computed torque) and the cable
//                              force W, N, that the allocator must produce
//   allocation  allocate...    W -> tensions T, N, and motor torques tau, N m
//                              (the virtual-to-real calculation)
//   limits      TorqueLimits   motor torque limits: clipping, saturation counts
//
// Each stage reads what the earlier ones wrote into the ControlOutput and
// writes its own fields. Only VirtualInputScale converts between F_V (N or
// N m, VirtualInput) and newtons. Internal to the plugin.
#pragma once

#include "cddr/controller.hpp"

#include <memory>

namespace cddr::detail {

// ------------------------------------------------------------------ sensing

/// The encoder model: each measured angle is beta + noise, rounded to the
/// nearest count; rates are the true ones or a backward difference of the
/// readings (ControllerParams: encoder_counts_per_rev, encoder_noise_rad,
/// noise_seed, rate_measurement).
class Encoders {
 public:
  explicit Encoders(const ControllerParams& params);
  /// The reading of the true angles beta (rad) at t (s), rad: beta + noise,
  /// quantised. Identity for an ideal encoder.
  VecN angles(double t_s, const VecN& beta_rad) const;
  /// Writes out.beta_measured_rad (rad) and out.betad_measured_radps (rad/s):
  /// the true rates, or (beta_meas(t) - beta_meas(t_prev)) / (t - t_prev) with
  /// the reading of `previous` (zero when there is none).
  void read(double t_s, const VecN& beta_rad, const VecN& betad_radps, const ControlOutput* previous,
            ControlOutput& out) const;

 private:
  long m_counts;           ///< counts per revolution, 0 = no quantisation
  double m_noise_rad;      ///< standard deviation of the angle noise, rad
  std::uint64_t m_seed;
  RateMeasurement m_rates;
};

// --------------------------------------------------------------- estimation

/// X^ by forward kinematics of the measured angles (L = L0 - R beta), m, and
/// Xd^ from the measured rates by least squares on eq. (8), m/s. A
/// platform's pose (X^, theta^) is Gauss-Newton's from the previous sample's
/// estimate (sampled control) or else from the reference pose `ref`, and
/// again from `ref` if that fails; out.estimate says how it ended.
void estimateState(const Robot& robot, const Reference& ref, const ControlOutput* previous, ControlOutput& out);

/// Stores the reference and the tracking error e = X_R - X^ (m), edot =
/// Xd_R - Xd^ (m/s), the summing junction of Fig. 4 (and theta's).
void trackReference(const Reference& ref, ControlOutput& out);

// The poses q (Robot::pose) and d-vectors (Robot::dofVector: x, y[, theta])
// of a ControlOutput's and a Reference's fields, for the laws and the
// allocation.
VecQ estimatedPose(const Robot& robot, const ControlOutput& out);      ///< q^
VecD estimatedRate(const Robot& robot, const ControlOutput& out);      ///< v^
VecQ referencePose(const Robot& robot, const Reference& ref);          ///< q_R
VecD referenceAcceleration(const Robot& robot, const Reference& ref);  ///< qdd_R
/// The wrench W = {F; M} asked of the allocator, N[, N m].
VecD requestedWrench(const Robot& robot, const ControlOutput& out);

// -------------------------------------------------------------------- laws

/// The units of the virtual input F_V (VirtualInput). With W the Cartesian
/// cable force in N, F_V = s W: s = 1 under Force (F_V in N, eq. 11 divided
/// by r), s = r (m) under Torque (F_V = S tau = r S T in N m, eq. 12 read
/// literally). Gains act on F_V, so they carry the same factor. The
/// conversions under Force multiply or divide by 1 and are exact.
class VirtualInputScale {
 public:
  /// Throws std::invalid_argument for the torque reading with unequal radii.
  VirtualInputScale(VirtualInput input, const Robot& robot);
  /// W (N[, N m]) -> F_V (N or N m[, N m or N m^2]).
  VecD toVirtual(const VecD& W_N) const { return m_s * W_N; }
  /// The mass matrix of eq. (11') (kg[, kg m^2]) in the units of F_V per
  /// pose acceleration: M under Force, M_eq = r M of eq. (11a) under Torque.
  MatD toVirtual(const MatD& M_kg) const { return m_s * M_kg; }
  /// F_V -> W (N[, N m]).
  VecD toNewtons(const VecD& F_V) const { return F_V / m_s; }
  /// The acceleration that F_V gives the rigid inertia diag(m, m[, I_G]):
  /// F_V_k / (s m_k), m/s^2[, rad/s^2].
  VecD accelerationOf(const VecD& F_V, const VecD& inertia) const {
    return F_V.cwiseQuotient(m_s * inertia);
  }

 private:
  double m_s;  ///< s: 1 (Force) or r in m (Torque)
};

/// A control law for the virtual input. A new law implements this and is
/// chosen in makeLaw.
class Law {
 public:
  virtual ~Law() = default;
  /// From out.X_hat, Xd_hat, ref, error and error_rate, writes out.F_V (N
  /// or N m) and out.wrench_N, the cable force W (N) asked of the allocator.
  virtual void apply(const Robot& robot, ControlOutput& out) const = 0;
  /// True when the law commands an acceleration, reported as
  /// ControlOutput::Xdd_cmd (eq. 11' solved for W).
  virtual bool commandsAcceleration() const = 0;
};

/// The law of params.law, in the units of params.virtual_input. Throws as
/// VirtualInputScale does.
std::unique_ptr<const Law> makeLaw(const Robot& robot, const ControllerParams& params);

// --------------------------------------------------------------- allocation

/// Static allocation (the paper): S(X^) T = W within the allocator's limits,
/// tau = R T. Writes out.status, tension_cmd_N and tau_Nm.
/// `near` (may be null): offered to the allocator (allocate(S, W, near)).
void allocateStatic(const Robot& robot, const TensionAllocator& allocator, ControlOutput& out,
                    const AllocationResult* near = nullptr);

/// Dynamic allocation (Allocation::Dynamic, dynamic_allocation.hpp): the
/// tensions and torques that deliver out.Xdd_cmd (m/s^2; and a platform's
/// out.thetadd_cmd, rad/s^2) with the pulley dynamics, within the tension
/// and torque limits, or the closest acceleration they can. Writes
/// out.Xdd_cmd and thetadd_cmd (delivered), wrench_N and moment_N, status,
/// tension_cmd_N, tau_Nm and acceleration_shortfall_mps2. A momentless
/// platform is allocated as the point mass (thetadd_cmd = moment_N = 0).
void allocateDynamic(const Robot& robot, const TensionAllocator& allocator, const ControllerParams& params,
                     ControlOutput& out);

// ------------------------------------------------------------------- limits

/// Motor torque limits tau_min <= tau <= tau_max (N m). After static
/// allocation they clip tau and count the motors clipped; after dynamic
/// allocation they were constraints, and they count the motors on a limit
/// (to round-off) and clip only round-off.
class TorqueLimits {
 public:
  explicit TorqueLimits(const ControllerParams& params);
  /// Clips out.tau_Nm; sets out.saturated_motors and out.saturated.
  void apply(ControlOutput& out) const;

 private:
  /// tau (N m) is on a limit to within the round-off of dynamic allocation.
  bool onLimit(double tau_Nm) const;

  double m_min_Nm, m_max_Nm;
  bool m_constraints;  ///< Dynamic allocation: the limits were its constraints
};

// ---------------------------------------------------------------- together

/// What CartesianController builds once from its parameters.
struct ControllerStages {
  ControllerStages(const Robot& robot, const ControllerParams& params);
  Encoders sensing;
  std::unique_ptr<const Law> law;
  /// ControlOutput::Xdd_cmd is computed: the law commands an acceleration or
  /// dynamic allocation must deliver one.
  bool commandsAcceleration;
  Allocation allocation;
  TorqueLimits limits;
};

}  // namespace cddr::detail
