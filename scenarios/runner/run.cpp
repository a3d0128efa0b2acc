#include "run.hpp"

#include "describe.hpp"
#include "scenario_keys.hpp"
#include "scenario_text.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cddr::runner {

SummaryAccumulator::SummaryAccumulator(const scenario::Model& model) {
  m_sum.scenario = model.scenario.name;
  m_sum.plant = scenario::plantName(model);
  m_sum.integrator = scenario::integratorName(model);
  m_polygon = model.scenario.robot.anchors_m;
  m_radius_m = model.robot->radii();
  const double inf = std::numeric_limits<double>::infinity();
  m_sum.min_tension_N = m_sum.min_cmd_tension_N = m_sum.min_torque_Nm = inf;
  m_sum.max_tension_N = m_sum.max_cmd_tension_N = m_sum.max_torque_Nm = -inf;
}

void SummaryAccumulator::add(const PlantSample& row) {
  Summary& sum = m_sum;
  const Vec2 e = row.ref.X - row.X;  // the reference at the row's own time
  sum.peak_error_x_m = std::max(sum.peak_error_x_m, std::abs(e.x()));
  sum.peak_error_y_m = std::max(sum.peak_error_y_m, std::abs(e.y()));
  if (e.norm() > sum.peak_error_m) {
    sum.peak_error_m = e.norm();
    sum.t_peak_s = row.t_s;
  }
  m_sumSq += e.squaredNorm();
  m_lastError = e;
  const double eTheta = row.ref.theta - row.theta_rad;  // zero for the point mass
  sum.peak_error_theta_rad = std::max(sum.peak_error_theta_rad, std::abs(eTheta));
  m_sumSqTheta += eTheta * eTheta;
  m_lastErrorTheta = eTheta;
  sum.min_tension_N = std::min(sum.min_tension_N, row.tension_N.minCoeff());
  sum.max_tension_N = std::max(sum.max_tension_N, row.tension_N.maxCoeff());
  sum.min_cmd_tension_N = std::min(sum.min_cmd_tension_N, row.control.tension_cmd_N.minCoeff());
  sum.max_cmd_tension_N = std::max(sum.max_cmd_tension_N, row.control.tension_cmd_N.maxCoeff());
  sum.min_torque_Nm = std::min(sum.min_torque_Nm, row.control.tau_Nm.minCoeff());
  sum.max_torque_Nm = std::max(sum.max_torque_Nm, row.control.tau_Nm.maxCoeff());
  // Drivetrain figures (runfiles::MotorFigures): the applied torque, the
  // plant's pulley rate and tension; one motor per torque of the first row.
  if (m_rows == 0) {
    const auto n = row.control.tau_Nm.size();
    sum.motors.assign(n, runfiles::MotorFigures{});
    m_sumSqTorque = m_sumPower = m_lastTension = VecN::Zero(n);
  }
  for (int i = 0; i < static_cast<int>(sum.motors.size()); ++i) {
    runfiles::MotorFigures& m = sum.motors[i];
    const double tau = row.control.tau_Nm[i], rate = row.betad_radps[i], power = tau * rate;
    m.peak_torque_Nm = std::max(m.peak_torque_Nm, std::abs(tau));
    m.peak_power_W = std::max(m.peak_power_W, std::abs(power));
    m.peak_speed_radps = std::max(m.peak_speed_radps, std::abs(rate));
    m.peak_cable_speed_mps = std::max(m.peak_cable_speed_mps, std::abs(m_radius_m[i] * rate));
    m_sumSqTorque[i] += tau * tau;
    m_sumPower[i] += power;
    if (m_rows > 0 && row.t_s > m_lastT)
      m.peak_tension_rate_Nps =
          std::max(m.peak_tension_rate_Nps, std::abs(row.tension_N[i] - m_lastTension[i]) / (row.t_s - m_lastT));
    m_lastTension[i] = row.tension_N[i];
  }
  if (row.control.status != AllocationStatus::Optimal) ++sum.allocator_failures;
  if (row.control.saturated) ++sum.saturated_samples;
  // Counted above round-off of the delivered acceleration (m/s^2).
  if (row.control.acceleration_shortfall_mps2 > 1e-9) ++sum.limited_samples;
  sum.max_acceleration_shortfall_mps2 =
      std::max(sum.max_acceleration_shortfall_mps2, row.control.acceleration_shortfall_mps2);
  // Outside the frame: the interval from a row outside to the next counts.
  const double inside = insideDistance(m_polygon, row.X);
  if (m_rows > 0 && m_lastInside < 0) sum.outside_time_s += row.t_s - m_lastT;
  if (inside < 0) sum.max_outside_m = std::max(sum.max_outside_m, -inside);
  // Slack from the sampled flags (used when the plant logs no events:
  // elastic cables): a cable slack at the first row, or becoming slack,
  // is an event; the interval from a slack row to the next is slack time.
  m_lastSlack.resize(row.slack.size(), 0);
  for (size_t i = 0; i < row.slack.size(); ++i) {
    if (m_rows > 0 && m_lastSlack[i]) m_slackTimeFromFlags += row.t_s - m_lastT;
    if (row.slack[i] && (m_rows == 0 || !m_lastSlack[i])) ++m_slackEventsFromFlags;
    m_lastSlack[i] = row.slack[i];
  }
  if (m_rows == 0) m_firstT = row.t_s;
  m_lastT = row.t_s;
  m_lastInside = inside;
  ++m_rows;
}

Summary SummaryAccumulator::finish(const SimulationResult& r, double wall) const {
  Summary sum = m_sum;
  for (const CableEvent& e : r.events)
    sum.cable_events.push_back(
        {e.t_s, e.cable + 1, e.kind == CableEventKind::Slack ? "slack" : "taut", e.impact_speed_mps});
  sum.completed = r.completed;
  sum.failure = r.failure;
  sum.control_evaluations = r.control_evaluations;
  sum.continued_allocations = r.continued_allocations;
  sum.integrator_steps = r.integrator_steps;
  sum.integrator_evaluations = r.integrator_evaluations;
  sum.wall_time_s = wall;
  sum.end_time_s = m_rows > 0 ? m_lastT : 0.0;
  if (m_rows > 0) {
    sum.rms_error_m = std::sqrt(m_sumSq / m_rows);
    sum.final_error_m = m_lastError.norm();
    sum.rms_error_theta_rad = std::sqrt(m_sumSqTheta / m_rows);
    sum.final_error_theta_rad = std::abs(m_lastErrorTheta);
    for (std::size_t i = 0; i < sum.motors.size(); ++i) {
      sum.motors[i].rms_torque_Nm = std::sqrt(m_sumSqTorque[i] / m_rows);
      sum.motors[i].mean_power_W = m_sumPower[i] / m_rows;
    }
  }
  // Each drivetrain figure's largest value over the motors.
  for (const runfiles::MotorNumber& n : runfiles::motorNumbers()) {
    double& top = sum.*runfiles::summaryNumber(n.max_key).real;
    top = sum.motors.empty() ? 0.0 : -std::numeric_limits<double>::infinity();
    for (const runfiles::MotorFigures& m : sum.motors) top = std::max(top, m.*n.member);
  }
  // Slack: from the events where the plant reports them (rigid cables, exact
  // times; a cable slack from the start has its event at t = 0), else from
  // the sampled flags (elastic cables).
  // Both are measured up to the last row (a failed run's plant may have
  // logged events after it), so they describe the rows written.
  if (!r.events.empty()) {
    std::vector<double> since;
    const double end = sum.end_time_s;
    for (const CableEvent& e : r.events) {
      if (e.t_s > end) continue;
      if (static_cast<size_t>(e.cable) >= since.size()) since.resize(e.cable + 1, -1.0);
      if (e.kind == CableEventKind::Slack) {
        ++sum.slack_events;
        since[e.cable] = e.t_s;
      } else if (since[e.cable] >= 0) {
        sum.slack_time_s += e.t_s - since[e.cable];
        since[e.cable] = -1;
      }
    }
    for (double t0 : since)
      if (t0 >= 0) sum.slack_time_s += std::max(0.0, end - t0);
  } else {
    sum.slack_events = m_slackEventsFromFlags;
    sum.slack_time_s = m_slackTimeFromFlags;
  }
  sum.realtime_factor = wall > 0 ? (sum.end_time_s - m_firstT) / wall : 0.0;
  return sum;
}

Summary summarize(const scenario::Model& m, const SimulationResult& r, double wall) {
  SummaryAccumulator acc(m);
  for (const PlantSample& row : r.samples) acc.add(row);
  return acc.finish(r, wall);
}

double estimatedCsvBytes(const scenario::Scenario& s) {
  const double rows = s.simulation.duration_s * s.simulation.sample_hz + 2;
  const double columns =
      static_cast<double>(runfiles::layout(static_cast<int>(s.robot.anchors_m.size()), s.robot.platform.has_value()).size());
  return rows * columns * 14.0;
}

RunOutput runScenario(const scenario::Model& m, std::function<bool(const PlantSample&)> on_sample) {
  RunOptions options;
  options.on_sample = std::move(on_sample);
  return runScenario(m, options);
}

namespace {

/// The finest step the reference's own timing asks for (s), and whether
/// that timing is known: a circle's period and a Lissajous figure's
/// highest frequency (kPreflightSamplesPerPeriod per period), the shortest
/// time between timed points (waypoints with times, a path CSV; a quarter
/// of it). `lines` and G-code are timed by the library from their limits:
/// not known here.
double referenceStep(const TrajectorySpec& t, bool& known) {
  constexpr double kPreflightSamplesPerPeriod = 40;
  const double inf = std::numeric_limits<double>::infinity();
  auto shortestGap = [](const std::vector<double>& times) {
    double g = std::numeric_limits<double>::infinity();
    for (std::size_t i = 1; i < times.size(); ++i) g = std::min(g, times[i] - times[i - 1]);
    return g / 4;
  };
  switch (t.type) {
    case TrajectoryType::Circle: return t.circle.period_s / kPreflightSamplesPerPeriod;
    case TrajectoryType::Lissajous:
      return 1.0 / (kPreflightSamplesPerPeriod * t.lissajous.frequency_hz.cwiseAbs().maxCoeff());
    case TrajectoryType::Hold: return inf;
    case TrajectoryType::Waypoints:
      if (t.waypoints.times_s.empty()) break;
      return shortestGap(t.waypoints.times_s);
    case TrajectoryType::File: return shortestGap(t.samples.times_s);
    case TrajectoryType::Sequence: {
      double step = inf;
      for (const TrajectorySpec& piece : t.pieces) step = std::min(step, referenceStep(piece, known));
      return step;
    }
    case TrajectoryType::Lines:
    case TrajectoryType::Gcode: break;
  }
  known = false;
  return inf;
}

}  // namespace

double preflightStep(const scenario::Scenario& s, std::string* coverage) {
  bool known = true;
  const double fine = referenceStep(s.trajectory, known);
  double step = std::min(kPreflightStep_s, fine);
  // At most kMaxPreflightSamples, but never coarser than 1 ms.
  const double duration = s.simulation.duration_s;
  if (duration / step > kMaxPreflightSamples)
    step = std::max(step, std::min(kPreflightStep_s, duration / kMaxPreflightSamples));
  if (coverage) {
    char buf[200];
    if (!known)
      std::snprintf(buf, sizeof buf,
                    "sampled every %g ms (the reference's segment times are not known here): features faster than "
                    "that may be missed",
                    1e3 * step);
    else if (step > fine * (1 + 1e-12))
      std::snprintf(buf, sizeof buf,
                    "sampled every %g ms, coarser than the reference's own timing (%g ms; at most %.0f samples): "
                    "features faster than that may be missed",
                    1e3 * step, 1e3 * fine, kMaxPreflightSamples);
    else
      buf[0] = '\0';
    *coverage = buf;
  }
  return step;
}

PreflightReport preflightScenario(const scenario::Model& m, const std::function<bool()>& should_stop) {
  return preflight(*m.controller, m.scenario.simulation.duration_s, preflightStep(m.scenario), should_stop);
}

std::string preflightText(const PreflightReport& r) {
  const PreflightCondition* c = r.firstFailure();
  if (!c) return "";
  const char* what = c->name == "inside" ? "outside the frame"
                     : c->name == "wrench" ? "wrench infeasible within the tension limits"
                                            : "torque limits exceeded";
  return c->name + " (" + what + ") at t = " + scenario::text::shortNumber(c->first_failure_s) + " s, X_R = (" +
         scenario::text::shortNumber(c->first_failure_point.x()) + ", " +
         scenario::text::shortNumber(c->first_failure_point.y()) + ") m";
}

void recordPreflight(const PreflightReport& r, Summary& sum) {
  sum.preflight = !r.ok() ? "failed" : r.interrupted ? "interrupted" : "ok";
  sum.preflight_failure = preflightText(r);
  sum.preflight_failed_fraction = r.failedFraction();
  const PreflightCondition* first = r.firstFailure();
  sum.preflight_first_failure_s = first ? first->first_failure_s : std::numeric_limits<double>::quiet_NaN();
  sum.preflight_intervals = r.failingStretches();
}

RunOutput runScenario(const scenario::Model& m, const RunOptions& options) {
  const scenario::Scenario& s = m.scenario;
  RunOutput out;
  out.scenario = s;
  out.scene = scenario::describe(m);
  auto plant = m.makePlant();
  const PreflightReport pre = options.preflight ? *options.preflight : preflightScenario(m);
  SimulationOptions opt = s.simulation;
  opt.keep_samples = options.writer == nullptr;
  // The failure policy is the plants' (SimulationOptions); here the rows go
  // to the writer and the summary, then to the caller.
  opt.max_consecutive_allocator_failures = kMaxConsecutiveAllocatorFailures;
  opt.should_stop = options.should_stop;
  SummaryAccumulator summary(m);
  std::string writeFailure;  // a write error: the run fails as "output"
  opt.on_sample = [&](const PlantSample& row) {
    if (options.writer) try {
        options.writer->add(row);
      } catch (const std::exception& e) {
        writeFailure = e.what();
        return false;
      }
    summary.add(row);
    return options.on_sample ? options.on_sample(row) : true;
  };
  std::string failure, kind;
  const auto start = std::chrono::steady_clock::now();
  try {
    out.result = plant->simulate(opt);
  } catch (const std::exception& e) {
    // The plants catch what happens while they run; this is a failure to
    // start (building the model, the first evaluation).
    out.result = SimulationResult{};
    out.result.completed = false;
    kind = "exception";
    failure = std::string(plant->name()) + " failed: " + e.what() + " at t = 0 s";
  }
  if (options.writer && writeFailure.empty()) try {
      options.writer->flush();
    } catch (const std::exception& e) {
      writeFailure = e.what();
    }
  if (!writeFailure.empty()) {
    kind = "output";
    const double t = options.writer->lastWrittenTime();
    failure = writeFailure + "; timeseries.csv ends on its last whole row" +
              (std::isnan(t) ? std::string(" (none)") : ", t = " + scenario::text::shortNumber(t) + " s");
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!kind.empty()) {
    out.result.completed = false;
    out.result.failure = failure;
    out.result.failure_kind = kind;
  }
  out.summary = summary.finish(out.result, wall);
  if (kind == "output") {
    // The file's rows, not the rows made: its last whole row's time.
    const double t = options.writer->lastWrittenTime();
    out.summary.end_time_s = std::isnan(t) ? 0.0 : t;
    out.result.failure_time_s = out.summary.end_time_s;
  }
  recordPreflight(pre, out.summary);
  // `completed` means the plant reached the duration: a last row short of it
  // (by more than the grid's round-off) is a failure, whatever the plant said.
  const double duration = s.simulation.duration_s;
  if (out.summary.completed && !(out.summary.end_time_s >= duration - 1e-9 * std::max(1.0, duration))) {
    out.summary.completed = false;
    out.result.completed = false;
    out.result.failure_kind = "integrator";
    out.result.failure_time_s = out.summary.end_time_s;
    out.result.failure = "the plant ended at t = " + scenario::text::shortNumber(out.summary.end_time_s) +
                         " s, short of " + scenario::keys::simulation::duration + " " +
                         scenario::text::shortNumber(duration) + " s";
    out.summary.failure = out.result.failure;
  }
  if (!out.summary.completed) {  // the driver (or the start-up above) says why
    out.summary.failure_kind = out.result.failure_kind;
    out.summary.failure_time_s = out.result.failure_time_s;
  }
  return out;
}

}  // namespace cddr::runner
