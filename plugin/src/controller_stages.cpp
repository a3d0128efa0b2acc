#include "controller_stages.hpp"

#include "dynamic_allocation.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace cddr {
namespace {

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace

double quantizeAngle(double beta, long counts) {
  if (counts <= 0) return beta;
  const double per_count = 2.0 * M_PI / static_cast<double>(counts);  // rad
  return std::round(beta / per_count) * per_count;
}

double hashedGaussian(std::uint64_t seed, double t, int index) {
  std::uint64_t bits = 0;
  const double t_clean = t == 0.0 ? 0.0 : t;  // -0 and +0 give the same reading
  std::memcpy(&bits, &t_clean, sizeof bits);
  const std::uint64_t h =
      splitmix64(splitmix64(seed) ^ splitmix64(bits) ^ splitmix64(0xC0FFEEull + static_cast<std::uint64_t>(index)));
  const std::uint64_t h2 = splitmix64(h);
  const double u1 = (static_cast<double>(h >> 11) + 1.0) * 0x1.0p-53;  // (0, 1]
  const double u2 = static_cast<double>(h2 >> 11) * 0x1.0p-53;         // [0, 1)
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

namespace detail {

// ------------------------------------------------------------------ sensing

Encoders::Encoders(const ControllerParams& p)
    : m_counts(p.encoder_counts_per_rev), m_noise_rad(p.encoder_noise_rad), m_seed(p.noise_seed),
      m_rates(p.rate_measurement) {}

VecN Encoders::angles(double t, const VecN& beta) const {
  VecN measured = beta;
  for (Eigen::Index i = 0; i < measured.size(); ++i) {
    if (m_noise_rad > 0) measured[i] += m_noise_rad * hashedGaussian(m_seed, t, static_cast<int>(i));
    measured[i] = quantizeAngle(measured[i], m_counts);
  }
  return measured;
}

void Encoders::read(double t, const VecN& beta_true, const VecN& betad_true, const ControlOutput* previous,
                    ControlOutput& out) const {
  const bool ideal = m_counts == 0 && m_noise_rad == 0;
  out.beta_measured_rad = ideal ? beta_true : angles(t, beta_true);
  const VecN& beta = out.beta_measured_rad;
  if (m_rates == RateMeasurement::Exact) {
    out.betad_measured_radps = betad_true;
  } else if (previous && t > previous->t_s && previous->beta_measured_rad.size() == beta.size()) {
    out.betad_measured_radps = (beta - previous->beta_measured_rad) / (t - previous->t_s);
  } else {
    out.betad_measured_radps = VecN::Zero(beta.size());
  }
}

// --------------------------------------------------------------- estimation

void estimateState(const Robot& robot, const Reference& ref, const ControlOutput* previous, ControlOutput& out) {
  // Sec. 4: encoder angles -> cable lengths -> forward kinematics.
  const VecN lengths = robot.lengthsFromAngles(out.beta_measured_rad);
  const VecQ fromReference = referencePose(robot, ref);
  const bool hasPrevious = previous && previous->beta_measured_rad.size() == lengths.size();
  PoseEstimate est = robot.estimatePose(lengths, hasPrevious ? estimatedPose(robot, *previous) : fromReference);
  if (est.status != PoseStatus::Ok && hasPrevious) est = robot.estimatePose(lengths, fromReference);
  const VecD v = robot.velocityFromRates(est.q, out.betad_measured_radps);
  out.X_hat = est.q.head<2>();
  out.Xd_hat = v.head<2>();
  if (robot.hasPlatform()) {
    out.theta_hat_rad = est.q[2];
    out.thetad_hat_radps = v[2];
  }
  out.estimate = est.status;
}

void trackReference(const Reference& ref, ControlOutput& out) {
  out.ref = ref;
  out.error = out.ref.X - out.X_hat;
  out.error_rate = out.ref.Xd - out.Xd_hat;
  out.theta_error_rad = ref.theta - out.theta_hat_rad;
  out.thetad_error_radps = ref.thetad - out.thetad_hat_radps;
}

VecQ estimatedPose(const Robot& robot, const ControlOutput& out) { return robot.pose(out.X_hat, out.theta_hat_rad); }
VecD estimatedRate(const Robot& robot, const ControlOutput& out) {
  return robot.dofVector(out.Xd_hat, out.thetad_hat_radps);
}
VecQ referencePose(const Robot& robot, const Reference& ref) { return robot.pose(ref.X, ref.theta); }
VecD referenceAcceleration(const Robot& robot, const Reference& ref) { return robot.dofVector(ref.Xdd, ref.thetadd); }
VecD requestedWrench(const Robot& robot, const ControlOutput& out) {
  return robot.dofVector(out.wrench_N, out.moment_N);
}

namespace {

/// Stores F_V and W (d-vectors) in out's fields.
void storeLawOutput(const VecD& F_V, const VecD& W, ControlOutput& out) {
  out.F_V = F_V.head<2>();
  out.wrench_N = W.head<2>();
  if (F_V.size() == 3) {
    out.moment_V = F_V[2];
    out.moment_N = W[2];
  }
}

/// The gains of one kind: diag(axes) when given, else the scalar on x and y
/// (and zero on theta, which the controller's constructor does not allow).
VecD gainsOf(const Robot& robot, const std::vector<double>& axes, double scalar) {
  VecD k = VecD::Zero(robot.dofs());
  if (axes.empty()) {
    k.head<2>().setConstant(scalar);
  } else {
    for (int i = 0; i < robot.dofs(); ++i) k[i] = axes[i];
  }
  return k;
}

}  // namespace

// -------------------------------------------------------------------- laws

VirtualInputScale::VirtualInputScale(VirtualInput input, const Robot& robot) : m_s(1.0) {
  if (input == VirtualInput::Force) return;
  if (!robot.equalRadii())
    throw std::invalid_argument(
        "controller: virtual_input torque reads eq. (11)-(14) with one pulley radius r; "
        "the pulley radii differ, use virtual_input force");
  m_s = robot.radii()[0];
}

namespace {

/// What both laws share: the gains, the feedforward switch, the units of
/// F_V, and the gravity compensation.
class LawBase : public Law {
 public:
  LawBase(const Robot& robot, const ControllerParams& p)
      : m_kp(gainsOf(robot, p.kp_axes, p.kp)), m_kd(gainsOf(robot, p.kd_axes, p.kd)), m_feedforward(p.feedforward),
        m_scale(p.virtual_input, robot), m_compensate(p.gravity_compensation) {}

 protected:
  /// K_P e + K_D edot, in the units of F_V (diagonal gains, per axis).
  VecD pd(const Robot& robot, const ControlOutput& out) const {
    return m_kp.cwiseProduct(robot.dofVector(out.error, out.theta_error_rad)) +
           m_kd.cwiseProduct(robot.dofVector(out.error_rate, out.thetad_error_radps));
  }
  /// What the cables must add to hold the known forces, -{m g + F_ext; 0}
  /// (gravity compensation), or zero.
  VecD compensation(const Robot& robot) const {
    return m_compensate ? VecD(-robot.knownWrench()) : VecD(VecD::Zero(robot.dofs()));
  }

  VecD m_kp, m_kd;
  bool m_feedforward;
  VirtualInputScale m_scale;

 private:
  bool m_compensate;
};

/// eq. (14): F_V = M_eq(q_R) qdd_R + K_P e + K_D edot, with M_eq = s M
/// (M of eq. 11a', kg; under Torque M_eq of eq. 11a). The allocator produces
/// W = F_V / s - {m g + F_ext; 0} (the last with gravity compensation).
class PdFeedforwardLaw final : public LawBase {
 public:
  using LawBase::LawBase;
  void apply(const Robot& robot, ControlOutput& out) const override {
    VecD F_V = pd(robot, out);
    if (m_feedforward)
      F_V += m_scale.toVirtual(robot.massMatrix(referencePose(robot, out.ref))) * referenceAcceleration(robot, out.ref);
    storeLawOutput(F_V, m_scale.toNewtons(F_V) + compensation(robot), out);
  }
  bool commandsAcceleration() const override { return false; }
};

/// Computed torque on eq. (11') at the estimate: W = M(q^) a + N(q^, qd^)
/// - {m g + F_ext; 0} (the last with gravity compensation), with
/// a = qdd_R + (K_P e + K_D edot) / (s m_k) per axis (m_k = m, m[, I_G]: the
/// PD term over the rigid inertia), and F_V = s W.
class ComputedTorqueLaw final : public LawBase {
 public:
  using LawBase::LawBase;
  void apply(const Robot& robot, ControlOutput& out) const override {
    VecD a = m_scale.accelerationOf(pd(robot, out), robot.rigidInertia());
    if (m_feedforward) a += referenceAcceleration(robot, out.ref);
    const VecQ q = estimatedPose(robot, out);
    VecD W = robot.massMatrix(q) * a;  // M(q^) a + N(q^, v^) + compensation
    W += robot.nonlinearForce(q, estimatedRate(robot, out));
    W += compensation(robot);
    storeLawOutput(m_scale.toVirtual(W), W, out);
  }
  bool commandsAcceleration() const override { return true; }
};

}  // namespace

std::unique_ptr<const Law> makeLaw(const Robot& robot, const ControllerParams& params) {
  switch (params.law) {
    case ControlLaw::PdFeedforward: return std::make_unique<PdFeedforwardLaw>(robot, params);
    case ControlLaw::ComputedTorque: return std::make_unique<ComputedTorqueLaw>(robot, params);
  }
  throw std::invalid_argument("controller: unknown control law");
}

// --------------------------------------------------------------- allocation

void allocateStatic(const Robot& robot, const TensionAllocator& allocator, ControlOutput& out,
                    const AllocationResult* near) {
  AllocationResult alloc;
  const MatDN S = robot.structureMatrix(estimatedPose(robot, out));
  if (S.rows() == 3) {
    const TensionAllocator::StructureMatrix3 S3(S);
    const Eigen::Vector3d W(out.wrench_N.x(), out.wrench_N.y(), out.moment_N);
    alloc = near ? allocator.allocate(S3, W, *near) : allocator.allocate(S3, W);
  } else {
    const Mat2N S2(S);
    alloc = near ? allocator.allocate(S2, out.wrench_N, *near) : allocator.allocate(S2, out.wrench_N);
  }
  out.status = alloc.status;
  out.allocation_continued = alloc.continued;
  out.tau_Nm = robot.radii().cwiseProduct(alloc.tensions_N);
  out.tension_cmd_N = std::move(alloc.tensions_N);
}

namespace {

/// allocateDynamic on Rows rows of the estimate's structure matrix S: a_law
/// is the law's acceleration of those rows (m/s^2[, rad/s^2]).
template <int Rows>
void allocateDynamicFor(const Robot& robot, const TensionAllocator& allocator, const ControllerParams& params,
                        const Eigen::Matrix<double, Rows, Eigen::Dynamic>& S, const Eigen::Matrix<double, Rows, 1>& a_law,
                        ControlOutput& out) {
  using Problem = DynamicAllocation<Rows>;
  const Problem problem(robot, params, allocator.limits(), S, estimatedPose(robot, out), estimatedRate(robot, out),
                        out.betad_measured_radps);
  typename Problem::Solution delivered = problem.forAcceleration(allocator, a_law);
  if (!delivered.ok()) {
    // The limits cannot deliver the law's acceleration: deliver the closest
    // one they can, keeping the cables taut while the motors saturate (and,
    // when no tensions meet every limit, the tension limits relaxed as
    // little as the torque limits allow; status Infeasible).
    typename Problem::Solution limited = problem.closestFeasible(allocator, a_law);
    if (limited.status != AllocationStatus::SolverFailed) {
      out.acceleration_shortfall_mps2 = problem.accelerationNorm(limited.qdd - a_law);
      delivered = std::move(limited);
    } else {
      // Kept for want of better, but its torques assume the law's
      // acceleration, which its tensions do not give: not an answer.
      delivered.status = AllocationStatus::SolverFailed;
    }
  }
  out.Xdd_cmd = delivered.qdd.template head<2>();
  out.wrench_N = delivered.W.template head<2>();
  if constexpr (Rows == 3) {
    out.thetadd_cmd = delivered.qdd[2];
    out.moment_N = delivered.W[2];
  }
  out.status = delivered.status;
  out.tension_cmd_N = std::move(delivered.T);
  out.tau_Nm = std::move(delivered.tau);
}

}  // namespace

void allocateDynamic(const Robot& robot, const TensionAllocator& allocator, const ControllerParams& params,
                     ControlOutput& out) {
  // What the law's W commands on eq. (11'): out.Xdd_cmd (and thetadd_cmd).
  const MatDN S = robot.structureMatrix(estimatedPose(robot, out));
  if (robot.hasPlatform() && !robot.momentless()) {
    allocateDynamicFor<3>(robot, allocator, params, TensionAllocator::StructureMatrix3(S),
                          Eigen::Vector3d(out.Xdd_cmd.x(), out.Xdd_cmd.y(), out.thetadd_cmd), out);
    return;
  }
  // The point mass, and a momentless platform: its cables see only X (the
  // moment row of S is zero, as the static path's allocator finds), so it
  // is the point mass's 2-row problem, and the cables give theta no
  // angular acceleration (I_G thetadd = 0).
  if (robot.hasPlatform()) out.thetadd_cmd = 0, out.moment_N = 0;
  allocateDynamicFor<2>(robot, allocator, params, Mat2N(S.topRows<2>()), out.Xdd_cmd, out);
}

// ------------------------------------------------------------------- limits

TorqueLimits::TorqueLimits(const ControllerParams& p)
    : m_min_Nm(p.tau_min_Nm), m_max_Nm(p.tau_max_Nm), m_constraints(p.allocation == Allocation::Dynamic) {}

bool TorqueLimits::onLimit(double tau) const {
  const double tol = 1e-9 * (1.0 + std::abs(tau));  // round-off of r T + b, N m
  return tau >= m_max_Nm - tol || tau <= m_min_Nm + tol;
}

void TorqueLimits::apply(ControlOutput& out) const {
  if (!std::isfinite(m_min_Nm) && !std::isfinite(m_max_Nm)) return;
  for (Eigen::Index i = 0; i < out.tau_Nm.size(); ++i) {
    double& tau = out.tau_Nm[i];
    const double clipped = std::min(std::max(tau, m_min_Nm), m_max_Nm);
    if (m_constraints ? onLimit(tau) : clipped != tau) ++out.saturated_motors;
    tau = clipped;
  }
  out.saturated = out.saturated_motors > 0;
}

// ---------------------------------------------------------------- together

ControllerStages::ControllerStages(const Robot& robot, const ControllerParams& params)
    : sensing(params), law(makeLaw(robot, params)),
      commandsAcceleration(law->commandsAcceleration() || params.allocation == Allocation::Dynamic),
      allocation(params.allocation), limits(params) {}

}  // namespace detail
}  // namespace cddr
