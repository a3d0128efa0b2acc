#include "cddr/controller.hpp"

#include <Eigen/Dense>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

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
  if (!(m_params.tau_min_Nm < m_params.tau_max_Nm))
    throw std::invalid_argument("controller: tau_min = " + std::to_string(m_params.tau_min_Nm) +
                                " N m must be < tau_max = " + std::to_string(m_params.tau_max_Nm) + " N m");
  if (m_params.encoder_counts_per_rev < 0)
    throw std::invalid_argument("controller: encoder_counts_per_rev = " +
                                std::to_string(m_params.encoder_counts_per_rev) + " must be >= 0");
  if (!(m_params.encoder_noise_rad >= 0) || !std::isfinite(m_params.encoder_noise_rad))
    throw std::invalid_argument("controller: encoder_noise = " + std::to_string(m_params.encoder_noise_rad) +
                                " rad must be finite and >= 0");
  if (m_params.virtual_input == VirtualInput::Torque && !m_robot->equalRadii())
    throw std::invalid_argument(
        "controller: virtual_input torque reads eq. (11)-(14) with one pulley radius r; "
        "the pulley radii differ, use virtual_input force");
}

VecN CartesianController::measureAngles(double t, const VecN& beta) const {
  VecN measured = beta;
  for (Eigen::Index i = 0; i < measured.size(); ++i) {
    if (m_params.encoder_noise_rad > 0)
      measured[i] += m_params.encoder_noise_rad * hashedGaussian(m_params.noise_seed, t, static_cast<int>(i));
    measured[i] = quantizeAngle(measured[i], m_params.encoder_counts_per_rev);
  }
  return measured;
}

ControlOutput CartesianController::compute(double t, const VecN& beta_true, const VecN& betad) const {
  const Robot& robot = *m_robot;
  ControlOutput out;
  const bool ideal_encoder = m_params.encoder_counts_per_rev == 0 && m_params.encoder_noise_rad == 0;
  out.beta_measured_rad = ideal_encoder ? beta_true : measureAngles(t, beta_true);
  const VecN& beta = out.beta_measured_rad;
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
  const double m = robot.params().mass_kg;
  // Known non-cable forces on the point mass, N: m g + F_ext (zero in the paper).
  const Vec2 known_N = m * robot.params().gravity_mps2 + robot.params().external_force_N;
  if (m_params.law == ControlLaw::PdFeedforward) {
    out.F_V = m_params.kp * out.error + m_params.kd * out.error_rate;
    if (m_params.feedforward) {
      const Mat2 M_eq = torque ? Mat2(r * robot.massMatrix(out.ref.X)) : robot.massMatrix(out.ref.X);
      out.F_V += M_eq * out.ref.Xdd;
    }
  } else {
    // Computed torque on eq. (11'): M a + N - (m g + F_ext), at the measured state.
    const double gain_scale = torque ? r * m : m;  // gains / (m) in N, / (r m) in N m
    Vec2 a = (m_params.kp * out.error + m_params.kd * out.error_rate) / gain_scale;
    if (m_params.feedforward) a += out.ref.Xdd;
    const Vec2 F = robot.massMatrix(out.X_hat) * a + robot.nonlinearForce(out.X_hat, out.Xd_hat) - known_N;
    out.F_V = torque ? Vec2(r * F) : F;
  }

  // Allocation: S T = W with W the cable force in N (F_V = S tau = r S T
  // under the torque reading, so W = F_V / r there), then tau = R T.
  out.wrench_N = torque ? Vec2(out.F_V / r) : out.F_V;
  const Mat2N S = robot.structureMatrix(out.X_hat);
  const bool has_torque_limits = std::isfinite(m_params.tau_min_Nm) || std::isfinite(m_params.tau_max_Nm);
  const int n = robot.numCables();

  if (m_params.allocation == Allocation::Static) {
    const AllocationResult alloc = m_allocator->allocate(S, out.wrench_N);
    out.status = alloc.status;
    out.tension_cmd_N = alloc.tensions_N;
    out.tau_Nm = robot.radii().cwiseProduct(alloc.tensions_N);
    if (m_params.law == ControlLaw::ComputedTorque) {
      out.Xdd_cmd = robot.massMatrix(out.X_hat)
                        .partialPivLu()
                        .solve(out.wrench_N - robot.nonlinearForce(out.X_hat, out.Xd_hat) + known_N);
    }
    if (has_torque_limits) {
      for (int i = 0; i < n; ++i) {
        const double clipped = std::min(std::max(out.tau_Nm[i], m_params.tau_min_Nm), m_params.tau_max_Nm);
        if (clipped != out.tau_Nm[i]) ++out.saturated_motors;
        out.tau_Nm[i] = clipped;
      }
      out.saturated = out.saturated_motors > 0;
    }
    return out;
  }

  // Dynamic allocation. The acceleration that F_V commands on eq. (11'):
  const Vec2 Nx = robot.nonlinearForce(out.X_hat, out.Xd_hat);
  out.Xdd_cmd = robot.massMatrix(out.X_hat).partialPivLu().solve(out.wrench_N - Nx + known_N);
  // The cable force the point mass needs for it (eq. 1 and 5): m Xdd = S T + m g + F_ext.
  const Vec2 W_mass = m * out.Xdd_cmd - known_N;
  // Pulley torque that goes into accelerating and damping the pulleys, eq. (2)
  // with eq. (8): b = J betadd_cmd + C betad (betad: the measured rates).
  const VecN betadd_cmd =
      robot.dBetadX(out.X_hat) * out.Xdd_cmd + robot.dBetadXDot(out.X_hat, out.Xd_hat) * out.Xd_hat;
  const VecN b = robot.inertias().cwiseProduct(betadd_cmd) + robot.dampings().cwiseProduct(betad);
  const TensionLimits& lim = m_allocator->limits();
  VecN lower = VecN::Constant(n, lim.min_N), upper = VecN::Constant(n, lim.max_N);
  if (has_torque_limits) {
    for (int i = 0; i < n; ++i) {
      const double ri = robot.radii()[i];
      const double t_lo = (m_params.tau_min_Nm - b[i]) / ri;  // -inf when tau_min = -inf
      const double t_hi = (m_params.tau_max_Nm - b[i]) / ri;  // +inf when tau_max = +inf
      lower[i] = std::max(lower[i], t_lo);
      upper[i] = std::min(upper[i], t_hi);
      if (lower[i] > upper[i]) {
        // No tension in [T_min, T_max] is reachable within the torque limits:
        // the motor limit is physical, so take the reachable tension closest
        // to the tension range.
        out.bounds_conflict = true;
        lower[i] = upper[i] = t_hi < lim.min_N ? t_hi : t_lo;
      }
    }
  }
  const AllocationResult alloc = m_allocator->allocate(S, W_mass, lower, upper);
  out.wrench_N = W_mass;
  out.status = alloc.status;
  out.tension_cmd_N = alloc.tensions_N;
  out.tau_Nm = robot.radii().cwiseProduct(alloc.tensions_N) + b;
  if (has_torque_limits) {
    for (int i = 0; i < n; ++i) {
      const double tol = 1e-9 * (1.0 + std::abs(out.tau_Nm[i]));  // round-off of r T + b
      if (out.tau_Nm[i] >= m_params.tau_max_Nm - tol || out.tau_Nm[i] <= m_params.tau_min_Nm + tol)
        ++out.saturated_motors;
      out.tau_Nm[i] = std::min(std::max(out.tau_Nm[i], m_params.tau_min_Nm), m_params.tau_max_Nm);
    }
    out.saturated = out.saturated_motors > 0;
  }
  return out;
}

}  // namespace cddr
