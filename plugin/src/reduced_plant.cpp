#include "cddr/reduced_plant.hpp"

#include "run_clock.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

namespace cddr {
namespace {

/// {q, qd}: 2 d entries (d = 2 for the point mass, 3 for a platform).
using State = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;

/// q and v = dq/dt (planar robots: both of d entries).
VecQ poseOf(const State& y) { return y.head(y.size() / 2); }
VecD rateOf(const State& y) { return y.tail(y.size() / 2); }

struct Measured {
  VecN beta, betad;
};

// Encoders read the pulley angles, which in the reduced model follow q
// exactly: eq. (7) and (8).
Measured measure(const Robot& robot, const State& y) {
  const VecQ q = poseOf(y);
  return {robot.pulleyAngles(q), robot.dBetadq(q) * rateOf(y)};
}

// eq. (11'): M(q) qdd + N(q, qd) = S R^-1 tau + {m g + F_ext; 0} (both zero
// in the paper; F_ext = -F_R, the environment's force on the end effector),
// solved for qdd (Robot::accelerationFromTorques). N includes the pulley
// friction -S R^-1 tau_f(betad) (Robot::nonlinearForce).
VecD acceleration(const Robot& robot, const State& y, const VecN& tau) {
  return robot.accelerationFromTorques(poseOf(y), rateOf(y), tau);
}

// eq. (4) with eq. (8) (Robot::tensionsFromTorques): T = R^-1 (tau + tau_f -
// J betadd - C betad); may be negative. tau_f is the pulley friction
// (robot.hpp), zero when tau_c = 0.
VecN tensions(const Robot& robot, const State& y, const VecN& tau) {
  const VecQ q = poseOf(y);
  const VecD qd = rateOf(y);
  const VecD qdd = acceleration(robot, y, tau);
  const MatND dBeta = robot.dBetadq(q);
  const VecN betad = dBeta * qd;
  const VecN betadd = robot.dBetadqDot(q, qd) * qd + dBeta * qdd;
  return robot.tensionsFromTorques(tau, betad, betadd);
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

ReducedPlant::ReducedPlant(std::shared_ptr<const CartesianController> controller, ReducedPlantOptions options)
    : m_controller(std::move(controller)), m_options(options) {
  if (!m_controller) throw std::invalid_argument("reduced plant: a controller is required");
}

namespace {

// One run of eq. (11') through the instants of a RunClock (run_clock.hpp),
// integrated by adaptive Dormand-Prince 5(4) that stops exactly at every
// instant asked for.
//
// Continuous control: the controller output at (m_t, m_y) is the one of the
// last stage of the step that ended there (first-same-as-last), kept in
// m_out, so a sample there reuses it. Anchored (ReducedPlantOptions): that
// last stage's allocation is a full one and is the anchor that the next
// step's stages k2..k6 offer to the allocator as `near`.
class ReducedRun final : public detail::SteppedPlant {
 public:
  ReducedRun(const CartesianController& ctrl, const SimulationOptions& opt, bool anchor, long& evaluations,
             long& continued)
      : m_ctrl(ctrl), m_robot(ctrl.robot()), m_sampled(ctrl.params().rate_hz > 0), m_tol(opt.accuracy),
        m_anchored(anchor && !m_sampled && ctrl.usesNear()), m_evaluations(evaluations), m_continued(continued),
        m_options(opt), m_budget(opt.max_steps_per_interval) {
    const Reference start = ctrl.trajectory().at(0);
    const Vec2 X0 = opt.initial_position_m.allFinite() ? opt.initial_position_m : start.X;
    const double theta0 = std::isfinite(opt.initial_theta_rad) ? opt.initial_theta_rad : start.theta;
    const int d = m_robot.dofs();
    m_y = State::Zero(2 * d);
    m_y.head(d) = m_robot.pose(X0, theta0);
    if (m_sampled) m_held = control(0.0, m_y);  // the first held output
    m_k1 = f(m_t, m_y, nullptr, &m_out);
  }

  double time() const override { return m_t; }

  void advanceTo(double tStop, double /*limit: this plant stops exactly at tStop*/) override {
    m_budget.start(m_t, tStop);
    while (m_t < tStop - 1e-14) {
      detail::checkStop(m_options);  // between steps: a stop asked for ends the run within one step
      m_budget.step();
      const double h = std::min(m_h, tStop - m_t);
      // The step's anchor: the full allocation at its start (m_out).
      const AllocationResult anchor = m_anchored ? allocationOf(m_out) : AllocationResult{};
      const AllocationResult* near = m_anchored ? &anchor : nullptr;
      const State k2 = f(m_t + c2 * h, m_y + h * (a21 * m_k1), near);
      const State k3 = f(m_t + c3 * h, m_y + h * (a31 * m_k1 + a32 * k2), near);
      const State k4 = f(m_t + c4 * h, m_y + h * (a41 * m_k1 + a42 * k2 + a43 * k3), near);
      const State k5 = f(m_t + c5 * h, m_y + h * (a51 * m_k1 + a52 * k2 + a53 * k3 + a54 * k4), near);
      const State k6 = f(m_t + h, m_y + h * (a61 * m_k1 + a62 * k2 + a63 * k3 + a64 * k4 + a65 * k5), near);
      const State yNew = m_y + h * (b1 * m_k1 + b3 * k3 + b4 * k4 + b5 * k5 + b6 * k6);
      ControlOutput endOut;  // a full allocation: the next step's anchor
      const State k7 = f(m_t + h, yNew, nullptr, &endOut);
      const State err = h * (e1 * m_k1 + e3 * k3 + e4 * k4 + e5 * k5 + e6 * k6 + e7 * k7);
      double errNorm = 0;
      for (Eigen::Index i = 0; i < m_y.size(); ++i)
        errNorm = std::max(errNorm, std::abs(err[i]) / (m_tol + m_tol * std::max(std::abs(m_y[i]), std::abs(yNew[i]))));
      if (!std::isfinite(errNorm)) throw std::runtime_error("non-finite state");
      if (errNorm <= 1.0) {
        ++m_steps;
        m_t += h;
        m_y = yNew;
        m_k1 = k7;  // first-same-as-last
        m_out = std::move(endOut);
      }
      const double factor = errNorm > 0 ? 0.9 * std::pow(errNorm, -0.2) : 5.0;
      m_h = h * std::clamp(factor, 0.2, 5.0);
      if (m_h < 1e-12) throw std::runtime_error("step size underflow");
    }
    if (m_t < tStop) {  // within 1e-14 s of it: the state is taken as tStop's
      m_t = tStop;
      if (!m_sampled) m_out = control(m_t, m_y);
    }
  }

  void controlTick() override {
    m_held = control(m_t, m_y, &m_held);
    m_k1 = f(m_t, m_y);  // the held torque changed: restart the FSAL derivative
  }

  long stepsTaken() const { return m_steps; }
  long rhsEvaluations() const { return m_rhs; }

  PlantSample sample() override {
    PlantSample row;
    row.t_s = m_t;
    const int d = m_robot.dofs();
    row.X = m_y.head<2>();
    row.Xd = m_y.segment<2>(d);
    if (d == 3) {
      row.theta_rad = m_y[2];
      row.thetad_radps = m_y[5];
    }
    const Measured m = measure(m_robot, m_y);
    row.beta_rad = m.beta;
    row.betad_radps = m.betad;
    // (m_t, m_y) is a step's end: its output is the step's last stage's.
    row.control = m_sampled ? m_held : m_out;
    row.tension_N = tensions(m_robot, m_y, row.control.tau_Nm);
    row.slack.assign(m_robot.numCables(), 0);
    return row;
  }

 private:
  ControlOutput control(double t, const State& s, const ControlOutput* previous = nullptr,
                        const AllocationResult* near = nullptr) const {
    ++m_evaluations;
    const Measured m = measure(m_robot, s);
    ControlOutput out = m_ctrl.compute(t, m.beta, m.betad, previous, near);
    if (out.allocation_continued) ++m_continued;
    return out;
  }
  // dy/dt at (t, s). Continuous control evaluates the controller there
  // (offering `near` to the allocator) and, if asked, returns its output.
  State f(double t, const State& s, const AllocationResult* near = nullptr, ControlOutput* out = nullptr) const {
    ++m_rhs;
    State dy(s.size());
    if (m_sampled) {
      dy << rateOf(s), acceleration(m_robot, s, m_held.tau_Nm);
      return dy;
    }
    ControlOutput c = control(t, s, nullptr, near);
    dy << rateOf(s), acceleration(m_robot, s, c.tau_Nm);
    if (out) *out = std::move(c);
    return dy;
  }

  const CartesianController& m_ctrl;
  const Robot& m_robot;
  bool m_sampled;
  double m_tol;  ///< relative and absolute tolerance
  bool m_anchored;  ///< continuous control, anchor_allocations and an allocator that uses `near`
  long& m_evaluations;
  long& m_continued;  ///< of those, allocations that continued the anchor's active set
  const SimulationOptions& m_options;  ///< should_stop, asked between steps
  detail::StepBudget m_budget;         ///< steps (tried) between two instants
  long m_steps = 0;         ///< accepted steps
  mutable long m_rhs = 0;   ///< right-hand sides evaluated
  State m_y, m_k1;
  double m_t = 0.0, m_h = 1e-4;
  ControlOutput m_held;
  ControlOutput m_out;  ///< continuous control: the output at (m_t, m_y), the last stage's
};

}  // namespace

SimulationResult ReducedPlant::simulate(const SimulationOptions& opt) const {
  const detail::RunClock clock(opt.duration_s, opt.sample_hz, m_controller->params().rate_hz);
  SimulationResult result;
  ReducedRun plant(*m_controller, opt, m_options.anchor_allocations, result.control_evaluations,
                   result.continued_allocations);
  detail::driveRun(plant, clock, m_controller->robot(), &m_controller->trajectory(), opt, "reduced model", result);
  result.integrator_steps = plant.stepsTaken();
  result.integrator_evaluations = plant.rhsEvaluations();
  return result;
}

}  // namespace cddr
