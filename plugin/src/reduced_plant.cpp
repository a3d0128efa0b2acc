#include "cddr/reduced_plant.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace cddr {
namespace {

using State = Eigen::Vector4d;  // {X, Xd}

struct Measured {
  VecN beta, betad;
};

// Encoders read the pulley angles, which in the reduced model follow X
// exactly: eq. (7) and (8).
Measured measure(const Robot& robot, const State& y) {
  const Vec2 X = y.head<2>(), Xd = y.tail<2>();
  return {robot.pulleyAngles(X), robot.dBetadX(X) * Xd};
}

// eq. (11'): M(X) Xdd + N(X, Xd) = S R^-1 tau (+ m g + F_ext, both zero in
// the paper; F_ext = -F_R, the environment's force on the end effector).
// N includes the pulley friction -S R^-1 tau_f(betad) (Robot::nonlinearForce).
Vec2 acceleration(const Robot& robot, const State& y, const VecN& tau) {
  const Vec2 X = y.head<2>(), Xd = y.tail<2>();
  const Mat2N SRinv = robot.structureMatrix(X) * robot.radii().cwiseInverse().asDiagonal();
  const Vec2 rhs = SRinv * tau - robot.nonlinearForce(X, Xd) +
                   robot.params().mass_kg * robot.params().gravity_mps2 + robot.params().external_force_N;
  return robot.massMatrix(X).partialPivLu().solve(rhs);
}

// eq. (4) with eq. (8): T = R^-1 (tau + tau_f - J betadd - C betad); may be
// negative. tau_f is the pulley friction (robot.hpp), zero when tau_c = 0.
VecN tensions(const Robot& robot, const State& y, const VecN& tau) {
  const Vec2 X = y.head<2>(), Xd = y.tail<2>();
  const Vec2 Xdd = acceleration(robot, y, tau);
  const VecN betad = robot.dBetadX(X) * Xd;
  const VecN betadd = robot.dBetadXDot(X, Xd) * Xd + robot.dBetadX(X) * Xdd;
  if (robot.hasFriction())
    return (tau + robot.frictionTorques(betad) - robot.inertias().cwiseProduct(betadd) -
            robot.dampings().cwiseProduct(betad))
        .cwiseQuotient(robot.radii());
  return (tau - robot.inertias().cwiseProduct(betadd) - robot.dampings().cwiseProduct(betad))
      .cwiseQuotient(robot.radii());
}

// Dormand-Prince 5(4) coefficients.
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200,
                 e6 = 22.0 / 525, e7 = -1.0 / 40;

}  // namespace

ReducedPlant::ReducedPlant(std::shared_ptr<const CartesianController> controller)
    : m_controller(std::move(controller)) {
  if (!m_controller) throw std::invalid_argument("reduced plant: a controller is required");
}

SimulationResult ReducedPlant::simulate(const SimulationOptions& opt) const {
  const CartesianController& ctrl = *m_controller;
  const Robot& robot = ctrl.robot();
  const double rate = ctrl.params().rate_hz;
  const bool sampled = rate > 0;
  SimulationResult result;

  State y;
  const Vec2 X0 = opt.initial_position_m.allFinite() ? opt.initial_position_m : ctrl.trajectory().at(0).X;
  y << X0, Vec2::Zero();

  auto control = [&](double t, const State& s, const ControlOutput* previous = nullptr) {
    ++result.control_evaluations;
    const Measured m = measure(robot, s);
    return ctrl.compute(t, m.beta, m.betad, previous);
  };
  ControlOutput held = control(0.0, y);
  auto f = [&](double t, const State& s) -> State {
    const VecN tau = sampled ? held.tau_Nm : control(t, s).tau_Nm;
    State dy;
    dy << s.tail<2>(), acceleration(robot, s, tau);
    return dy;
  };
  auto record = [&](double t) {
    PlantSample row;
    row.t_s = t;
    row.X = y.head<2>();
    row.Xd = y.tail<2>();
    const Measured m = measure(robot, y);
    row.beta_rad = m.beta;
    row.betad_radps = m.betad;
    row.control = sampled ? held : control(t, y);
    row.tension_N = tensions(robot, y, row.control.tau_Nm);
    row.slack.assign(robot.numCables(), 0);
    result.samples.push_back(row);
    return opt.on_sample ? opt.on_sample(result.samples.back()) : true;
  };

  const double rtol = opt.accuracy, atol = opt.accuracy;
  const long nSamples = static_cast<long>(std::floor(opt.duration_s * opt.sample_hz + 1e-9));
  const long nControl = sampled ? static_cast<long>(std::floor(opt.duration_s * rate + 1e-9)) : 0;
  long kSample = 0, kControl = 1;
  double t = 0.0, h = 1e-4;
  if (!record(0.0)) { result.failure = "stopped at t = 0 s"; return result; }
  kSample = 1;

  State k1 = f(t, y);
  while (t < opt.duration_s) {
    // Stop exactly at the next output sample and the next control sample.
    double tStop = opt.duration_s;
    if (kSample <= nSamples) tStop = std::min(tStop, kSample / opt.sample_hz);
    if (sampled && kControl <= nControl) tStop = std::min(tStop, kControl / rate);
    while (t < tStop - 1e-14) {
      const double hStep = std::min(h, tStop - t);
      const State k2 = f(t + c2 * hStep, y + hStep * (a21 * k1));
      const State k3 = f(t + c3 * hStep, y + hStep * (a31 * k1 + a32 * k2));
      const State k4 = f(t + c4 * hStep, y + hStep * (a41 * k1 + a42 * k2 + a43 * k3));
      const State k5 = f(t + c5 * hStep, y + hStep * (a51 * k1 + a52 * k2 + a53 * k3 + a54 * k4));
      const State k6 = f(t + hStep, y + hStep * (a61 * k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5));
      const State yNew = y + hStep * (b1 * k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
      const State k7 = f(t + hStep, yNew);
      const State err = hStep * (e1 * k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
      double errNorm = 0;
      for (int i = 0; i < 4; ++i)
        errNorm = std::max(errNorm, std::abs(err[i]) / (atol + rtol * std::max(std::abs(y[i]), std::abs(yNew[i]))));
      if (!std::isfinite(errNorm)) {
        result.failure = "reduced model: non-finite state at t = " + std::to_string(t) + " s";
        return result;
      }
      if (errNorm <= 1.0) {
        t += hStep;
        y = yNew;
        k1 = k7;  // first-same-as-last
      }
      const double factor = errNorm > 0 ? 0.9 * std::pow(errNorm, -0.2) : 5.0;
      h = hStep * std::clamp(factor, 0.2, 5.0);
      if (h < 1e-12) {
        result.failure = "reduced model: step size underflow at t = " + std::to_string(t) + " s";
        return result;
      }
    }
    t = tStop;
    if (sampled && kControl <= nControl && std::abs(t - kControl / rate) < 1e-12) {
      held = control(t, y, &held);
      k1 = f(t, y);  // the held torque changed: restart the FSAL derivative
      ++kControl;
    }
    if (kSample <= nSamples && std::abs(t - kSample / opt.sample_hz) < 1e-12) {
      if (!record(t)) { result.failure = "stopped at t = " + std::to_string(t) + " s"; return result; }
      ++kSample;
    }
  }
  result.completed = true;
  return result;
}

}  // namespace cddr
