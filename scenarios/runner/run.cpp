#include "run.hpp"

#include "path_files.hpp"
#include "scenario_text.hpp"

#include <cddr/reduced_plant.hpp>
#include <cddr/paths.hpp>
#include <cddr/simbody_plant.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cddr::runner {

namespace {

// A choice key's library value, through the one table of choices.hpp (a
// name without a value throws ChoiceError: never a silent default).
template <class E>
E chosen(const scenario::Choices<E>& table, const char* key, const std::string& name) {
  return scenario::choiceValue(table, key, name);
}

}  // namespace

namespace {
/// The reference of a trajectory configuration; `hold_s` is how long a
/// `hold` lasts (the run's duration at the top level).
std::shared_ptr<const Trajectory> makeTrajectory(const scenario::TrajectoryConfig& t, double hold_s) {
  std::shared_ptr<const Trajectory> trajectory;

  switch (chosen(scenario::trajectoryTypes(), "trajectory.type", t.type)) {
    case scenario::TrajectoryType::Circle: {
      CircleParams cp;
      cp.center_m = Vec2(t.center[0], t.center[1]);
      cp.radius_m = t.radius;
      cp.period_s = t.period;
      cp.revolutions = t.revolutions;
      cp.start_angle_rad = t.start_angle_deg * M_PI / 180.0;
      cp.profile = chosen(scenario::circleProfiles(), "trajectory.profile", t.profile);
      trajectory = makeCircle(cp);
      break;
    }
    case scenario::TrajectoryType::Hold:
      trajectory = makeHold(Vec2(t.center[0], t.center[1]), hold_s);
      break;
    case scenario::TrajectoryType::Waypoints: {
      WaypointParams wp;
      for (const auto& p : t.points) wp.points_m.emplace_back(p[0], p[1]);
      wp.times_s = t.times;
      wp.interpolation = chosen(scenario::waypointInterpolations(), "trajectory.interpolation", t.interpolation);
      wp.max_speed_mps = t.max_speed;
      wp.max_acceleration_mps2 = t.max_acceleration;
      trajectory = makeWaypoints(wp);
      break;
    }
    case scenario::TrajectoryType::Lines: {
      LinesParams lp;
      for (const auto& p : t.points) lp.points_m.emplace_back(p[0], p[1]);
      lp.profile = chosen(scenario::speedProfiles(), "trajectory.speed_profile", t.speed_profile);
      lp.limits = MotionLimits{t.max_speed, t.max_acceleration, t.max_jerk};
      lp.blend_radius_m = t.blend_radius;
      trajectory = makeLines(lp);
      break;
    }
    case scenario::TrajectoryType::File: {
      const scenario::SampledPath path = scenario::readPathCsv(t.file);
      WaypointParams wp;
      wp.points_m = path.points_m;
      wp.times_s = path.t_s;
      wp.interpolation = WaypointInterpolation::Cubic;
      trajectory = makeWaypoints(wp);
      break;
    }
    case scenario::TrajectoryType::Gcode: {
      PathParams pp;
      pp.segments = scenario::readGcode(t.file, Vec2(t.center[0], t.center[1]));
      pp.profile = chosen(scenario::speedProfiles(), "trajectory.speed_profile", t.speed_profile);
      pp.limits = MotionLimits{t.max_speed, t.max_acceleration, t.max_jerk};
      trajectory = makePath(pp);
      break;
    }
    case scenario::TrajectoryType::Sequence: {
      // A hold inside a sequence lasts its own `duration`.
      std::vector<std::shared_ptr<const Trajectory>> pieces;
      for (const auto& piece : t.segments) pieces.push_back(makeTrajectory(piece, piece.duration));
      trajectory = makeSequence(std::move(pieces));
      break;
    }
    case scenario::TrajectoryType::Lissajous: {
      LissajousParams lp;
      lp.center_m = Vec2(t.center[0], t.center[1]);
      lp.amplitude_m = Vec2(t.amplitude[0], t.amplitude[1]);
      lp.frequency_hz = Vec2(t.frequency[0], t.frequency[1]);
      lp.phase_rad = t.phase_deg * M_PI / 180.0;
      lp.ramp_s = t.ramp;
      lp.duration_s = t.duration;
      trajectory = makeLissajous(lp);
      break;
    }
  }

  return trajectory;
}
}  // namespace

std::shared_ptr<const CartesianController> makeController(const scenario::Scenario& s) {
  RobotParams rp;
  for (const auto& a : scenario::anchorPositions(s.robot)) rp.anchors_m.emplace_back(a[0], a[1]);
  const int n = static_cast<int>(rp.anchors_m.size());
  Pulley pulley{s.robot.pulley.radius, s.robot.pulley.inertia, s.robot.pulley.damping};
  pulley.coulomb_Nm = s.robot.pulley.coulomb;
  pulley.coulomb_speed_radps = s.robot.pulley.coulomb_speed;
  pulley.exit = chosen(scenario::pulleyExits(), "robot.pulley.exit", s.robot.pulley.exit);
  rp.pulleys.assign(n, pulley);
  for (int i = 0; i < n; ++i)
    rp.pulleys[i].wrap = chosen(scenario::pulleyWraps(), "robot.pulley.wrap", s.robot.pulley.wrapOf(i));
  rp.mass_kg = s.robot.mass;
  rp.gravity_mps2 = Vec2(s.robot.gravity[0], s.robot.gravity[1]);
  rp.external_force_N = Vec2(s.robot.external_force[0], s.robot.external_force[1]);
  if (!s.robot.platform.attachments.empty()) {
    PlatformParams platform;
    platform.inertia_kgm2 = s.robot.platform.inertia;
    for (const auto& b : s.robot.platform.attachments) platform.attachments_m.emplace_back(b[0], b[1]);
    rp.platform = platform;
  }
  auto robot = std::make_shared<const Robot>(rp);

  std::shared_ptr<const Trajectory> trajectory = makeTrajectory(s.trajectory, s.simulation.duration);
  if (robot->hasPlatform()) {
    OrientationParams orientation;
    orientation.profile =
        chosen(scenario::orientationProfiles(), "trajectory.orientation.profile", s.trajectory.orientation.profile);
    orientation.theta0_rad = s.trajectory.orientation.theta0_deg * M_PI / 180.0;
    orientation.amplitude_rad = s.trajectory.orientation.amplitude_deg * M_PI / 180.0;
    trajectory = withOrientation(trajectory, orientation);
  }

  const TensionLimits limits{s.allocator.min_tension, s.allocator.max_tension};
  std::shared_ptr<const TensionAllocator> allocator;
  switch (chosen(scenario::allocatorMethods(), "allocator.method", s.allocator.method)) {
    case scenario::AllocatorMethod::Exact: allocator = makeExactAllocator(limits); break;
    case scenario::AllocatorMethod::Ipopt: {
      IpoptSettings ipopt;
      ipopt.seed_from_exact = s.allocator.ipopt_seed_from_exact;
      allocator = makeIpoptAllocator(limits, ipopt);
      break;
    }
  }

  ControllerParams cp;
  cp.kp = s.controller.kp;
  cp.kd = s.controller.kd;
  cp.kp_axes = s.controller.kp_axes;
  cp.kd_axes = s.controller.kd_axes;
  cp.feedforward = s.controller.feedforward;
  cp.virtual_input = chosen(scenario::virtualInputs(), "controller.virtual_input", s.controller.virtual_input);
  cp.rate_hz = s.controller.rate_hz;
  cp.law = chosen(scenario::controlLaws(), "controller.law", s.controller.law);
  cp.allocation = chosen(scenario::allocations(), "controller.allocation", s.controller.allocation);
  cp.tau_min_Nm = s.controller.tau_min;
  cp.tau_max_Nm = s.controller.tau_max;
  cp.encoder_counts_per_rev = s.controller.encoder_counts;
  cp.encoder_noise_rad = s.controller.encoder_noise;
  cp.noise_seed = static_cast<std::uint64_t>(s.controller.noise_seed);
  cp.rate_measurement =
      chosen(scenario::rateMeasurements(), "controller.rate_measurement", s.controller.rate_measurement);
  cp.gravity_compensation = s.controller.gravity_compensation;
  return std::make_shared<const CartesianController>(robot, trajectory, allocator, cp);
}

namespace {

/// simulation.integrator with `auto` resolved.
scenario::Integrator resolvedIntegrator(const scenario::Scenario& s) {
  const auto named = chosen(scenario::integrators(), "simulation.integrator", s.simulation.integrator);
  if (named != scenario::Integrator::Auto) return named;
  // Measured (bench_integrators.cpp, the paper's cases): at 1 kHz ticks bound
  // both methods' steps to 1 ms, where RK3 needs 3 evaluations a step and
  // Merson 5 (3237 vs 5044 per simulated second at 1e-6, both under 4 nm of
  // a tight reference); at 500 Hz Merson is already cheaper (2546 vs 2802),
  // and at 1e-7 RK3's own steps are shorter than 1 ms (5867 vs 5044).
  const bool tickBound = s.controller.rate_hz >= 1000 && s.simulation.accuracy >= 1e-6;
  return tickBound ? scenario::Integrator::RungeKutta3 : scenario::Integrator::RungeKuttaMerson;
}

}  // namespace

SimbodyIntegrator simbodyIntegrator(const scenario::Scenario& s) {
  switch (resolvedIntegrator(s)) {
    case scenario::Integrator::RungeKutta3: return SimbodyIntegrator::RungeKutta3;
    case scenario::Integrator::RungeKuttaFeldberg: return SimbodyIntegrator::RungeKuttaFeldberg;
    case scenario::Integrator::Auto:  // resolved above
    case scenario::Integrator::RungeKuttaMerson: break;
  }
  return SimbodyIntegrator::RungeKuttaMerson;
}

std::string integratorName(const scenario::Scenario& s) {
  if (chosen(scenario::plantModels(), "simulation.model", s.simulation.model) == scenario::PlantModel::Reduced)
    return "dormand_prince";
  return scenario::choiceName(scenario::integrators(), "simulation.integrator", resolvedIntegrator(s));
}

std::unique_ptr<Plant> makePlant(const scenario::Scenario& s, std::shared_ptr<const CartesianController> controller) {
  switch (chosen(scenario::plantModels(), "simulation.model", s.simulation.model)) {
    case scenario::PlantModel::Reduced: {
      ReducedPlantOptions options;
      options.anchor_allocations = s.allocator.anchor_per_step;
      return std::make_unique<ReducedPlant>(controller, options);
    }
    case scenario::PlantModel::Simbody: break;
  }
  SimbodyPlantOptions options;
  options.cable.model = chosen(scenario::cableModels(), "robot.cable.model", s.robot.cable.model);
  options.cable.stiffness_EA_N = s.robot.cable.stiffness_EA;
  options.cable.damping_Nspm = s.robot.cable.damping;
  options.integrator = simbodyIntegrator(s);
  options.anchor_allocations = s.allocator.anchor_per_step;
  return std::make_unique<SimbodyPlant>(controller, options);
}

SummaryAccumulator::SummaryAccumulator(const scenario::Scenario& s) {
  m_sum.scenario = s.name;
  m_sum.plant = s.simulation.model;
  m_sum.integrator = integratorName(s);
  for (const auto& a : scenario::anchorPositions(s.robot)) m_polygon.emplace_back(a[0], a[1]);
  m_radius_m = s.robot.pulley.radius;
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
    m.peak_cable_speed_mps = std::max(m.peak_cable_speed_mps, std::abs(m_radius_m * rate));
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
  if (!r.events.empty()) {
    std::vector<double> since;
    for (const CableEvent& e : r.events) {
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
      if (t0 >= 0) sum.slack_time_s += sum.end_time_s - t0;
  } else {
    sum.slack_events = m_slackEventsFromFlags;
    sum.slack_time_s = m_slackTimeFromFlags;
  }
  sum.realtime_factor = wall > 0 ? (sum.end_time_s - m_firstT) / wall : 0.0;
  return sum;
}

Summary summarize(const scenario::Scenario& s, const SimulationResult& r, double wall) {
  SummaryAccumulator acc(s);
  for (const PlantSample& row : r.samples) acc.add(row);
  return acc.finish(r, wall);
}

double estimatedCsvBytes(const scenario::Scenario& s) {
  const double rows = s.simulation.duration * s.output.sample_hz + 2;
  const double columns = static_cast<double>(runfiles::layout(static_cast<int>(scenario::anchorPositions(s.robot).size()),
                                                          !s.robot.platform.attachments.empty())
                                             .size());
  return rows * columns * 14.0;
}

RunOutput runScenario(const scenario::Scenario& s, std::function<bool(const PlantSample&)> on_sample) {
  RunOptions options;
  options.on_sample = std::move(on_sample);
  return runScenario(s, options);
}

PreflightReport preflightScenario(const scenario::Scenario& s) {
  return preflight(*makeController(s), s.simulation.duration);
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
  sum.preflight = r.ok() ? "ok" : "failed";
  sum.preflight_failure = preflightText(r);
  sum.preflight_failed_fraction = r.failedFraction();
  const PreflightCondition* first = r.firstFailure();
  sum.preflight_first_failure_s = first ? first->first_failure_s : std::numeric_limits<double>::quiet_NaN();
  sum.preflight_intervals = r.failingStretches();
}

RunOutput runScenario(const scenario::Scenario& s, const RunOptions& options) {
  RunOutput out;
  out.scenario = s;
  auto controller = makeController(s);
  auto plant = makePlant(s, controller);
  const PreflightReport pre = options.preflight ? *options.preflight : preflight(*controller, s.simulation.duration);
  SimulationOptions opt;
  opt.duration_s = s.simulation.duration;
  opt.sample_hz = s.output.sample_hz;
  opt.accuracy = s.simulation.accuracy;
  opt.keep_samples = options.writer == nullptr;
  if (std::isfinite(s.robot.initial_position[0]))
    opt.initial_position_m = Vec2(s.robot.initial_position[0], s.robot.initial_position[1]);

  // The failure policy is the plants' (SimulationOptions); here the rows go
  // to the writer and the summary, then to the caller.
  opt.max_consecutive_allocator_failures = kMaxConsecutiveAllocatorFailures;
  opt.stop_outside = s.simulation.stop_outside;
  SummaryAccumulator summary(s);
  opt.on_sample = [&](const PlantSample& row) {
    if (options.writer) options.writer->add(row);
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
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!kind.empty()) {
    out.result.completed = false;
    out.result.failure = failure;
    out.result.failure_kind = kind;
  }
  out.summary = summary.finish(out.result, wall);
  recordPreflight(pre, out.summary);
  if (!out.summary.completed) {  // the driver (or the start-up above) says why
    out.summary.failure_kind = out.result.failure_kind;
    out.summary.failure_time_s = out.result.failure_time_s;
  }
  return out;
}

}  // namespace cddr::runner
