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
/// Xd^ from the measured rates by least squares on eq. (8), m/s.
void estimateState(const Robot& robot, ControlOutput& out);

/// Stores the reference and the tracking error e = X_R - X^ (m), edot =
/// Xd_R - Xd^ (m/s), the summing junction of Fig. 4.
void trackReference(const Reference& ref, ControlOutput& out);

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
  /// W (N) -> F_V (N or N m).
  Vec2 toVirtual(const Vec2& W_N) const { return m_s * W_N; }
  /// The mass matrix of eq. (11') (kg) in the units of F_V per m/s^2:
  /// M under Force, M_eq = r M of eq. (11a) under Torque (kg m).
  Mat2 toVirtual(const Mat2& M_kg) const { return m_s * M_kg; }
  /// F_V (N or N m) -> W (N).
  Vec2 toNewtons(const Vec2& F_V) const { return F_V / m_s; }
  /// The acceleration that F_V (N or N m) gives a mass m (kg): F_V / (s m), m/s^2.
  Vec2 accelerationOf(const Vec2& F_V, double mass_kg) const { return F_V / (m_s * mass_kg); }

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
void allocateStatic(const Robot& robot, const TensionAllocator& allocator, ControlOutput& out);

/// Dynamic allocation (Allocation::Dynamic, dynamic_allocation.hpp): the
/// tensions and torques that deliver out.Xdd_cmd (m/s^2) with the pulley
/// dynamics, within the tension and torque limits, or the closest
/// acceleration they can. Writes out.Xdd_cmd (delivered), wrench_N, status,
/// tension_cmd_N, tau_Nm and acceleration_shortfall_mps2.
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
