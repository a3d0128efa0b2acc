#include "run.hpp"

#include <cddr/reduced_plant.hpp>
#include <cddr/simbody_plant.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace cddr::runner {

std::shared_ptr<const CartesianController> makeController(const scenario::Scenario& s) {
  RobotParams rp;
  for (const auto& a : scenario::anchorPositions(s.robot)) rp.anchors_m.emplace_back(a[0], a[1]);
  const int n = static_cast<int>(rp.anchors_m.size());
  Pulley pulley{s.robot.pulley.radius, s.robot.pulley.inertia, s.robot.pulley.damping};
  pulley.coulomb_Nm = s.robot.pulley.coulomb;
  pulley.coulomb_speed_radps = s.robot.pulley.coulomb_speed;
  rp.pulleys.assign(n, pulley);
  rp.mass_kg = s.robot.mass;
  rp.gravity_mps2 = Vec2(s.robot.gravity[0], s.robot.gravity[1]);
  rp.external_force_N = Vec2(s.robot.external_force[0], s.robot.external_force[1]);
  auto robot = std::make_shared<const Robot>(rp);

  std::shared_ptr<const Trajectory> trajectory;
  const auto& t = s.trajectory;
  if (t.type == "circle") {
    CircleParams cp;
    cp.center_m = Vec2(t.center[0], t.center[1]);
    cp.radius_m = t.radius;
    cp.period_s = t.period;
    cp.revolutions = t.revolutions;
    cp.start_angle_rad = t.start_angle_deg * M_PI / 180.0;
    cp.profile = t.profile == "smooth"     ? CircleProfile::Smooth
                 : t.profile == "constant" ? CircleProfile::Constant
                                           : CircleProfile::BangBang;
    trajectory = makeCircle(cp);
  } else {
    trajectory = makeHold(Vec2(t.center[0], t.center[1]), s.simulation.duration);
  }

  const TensionLimits limits{s.allocator.min_tension, s.allocator.max_tension};
  IpoptSettings ipopt;
  ipopt.seed_from_exact = s.allocator.ipopt_seed_from_exact;
  std::shared_ptr<const TensionAllocator> allocator =
      s.allocator.method == "exact" ? makeExactAllocator(limits) : makeIpoptAllocator(limits, ipopt);

  ControllerParams cp;
  cp.kp = s.controller.kp;
  cp.kd = s.controller.kd;
  cp.feedforward = s.controller.feedforward;
  cp.virtual_input = s.controller.virtual_input == "torque" ? VirtualInput::Torque : VirtualInput::Force;
  cp.rate_hz = s.controller.rate_hz;
  cp.law = s.controller.law == "computed_torque" ? ControlLaw::ComputedTorque : ControlLaw::PdFeedforward;
  cp.allocation = s.controller.allocation == "dynamic" ? Allocation::Dynamic : Allocation::Static;
  cp.tau_min_Nm = s.controller.tau_min;
  cp.tau_max_Nm = s.controller.tau_max;
  cp.encoder_counts_per_rev = s.controller.encoder_counts;
  cp.encoder_noise_rad = s.controller.encoder_noise;
  cp.noise_seed = static_cast<std::uint64_t>(s.controller.noise_seed);
  cp.rate_measurement =
      s.controller.rate_measurement == "differenced" ? RateMeasurement::Differenced : RateMeasurement::Exact;
  return std::make_shared<const CartesianController>(robot, trajectory, allocator, cp);
}

std::unique_ptr<Plant> makePlant(const scenario::Scenario& s, std::shared_ptr<const CartesianController> controller) {
  if (s.simulation.model == "reduced") return std::make_unique<ReducedPlant>(controller);
  SimbodyPlantOptions options;
  options.cable.model = s.robot.cable.model == "elastic" ? CableModel::Elastic : CableModel::Rigid;
  options.cable.stiffness_EA_N = s.robot.cable.stiffness_EA;
  options.cable.damping_Nspm = s.robot.cable.damping;
  return std::make_unique<SimbodyPlant>(controller, options);
}

Summary summarize(const scenario::Scenario& s, const SimulationResult& r, double wall) {
  Summary sum;
  sum.completed = r.completed;
  sum.failure = r.failure;
  sum.control_evaluations = r.control_evaluations;
  sum.wall_time_s = wall;
  const double inf = std::numeric_limits<double>::infinity();
  sum.min_tension_N = sum.min_cmd_tension_N = sum.min_torque_Nm = inf;
  sum.max_tension_N = sum.max_cmd_tension_N = sum.max_torque_Nm = -inf;
  double sumSq = 0;
  for (const PlantSample& row : r.samples) {
    const Vec2 e = row.ref.X - row.X;
    sum.peak_error_x_m = std::max(sum.peak_error_x_m, std::abs(e.x()));
    sum.peak_error_y_m = std::max(sum.peak_error_y_m, std::abs(e.y()));
    if (e.norm() > sum.peak_error_m) {
      sum.peak_error_m = e.norm();
      sum.t_peak_s = row.t_s;
    }
    sumSq += e.squaredNorm();
    sum.min_tension_N = std::min(sum.min_tension_N, row.tension_N.minCoeff());
    sum.max_tension_N = std::max(sum.max_tension_N, row.tension_N.maxCoeff());
    sum.min_cmd_tension_N = std::min(sum.min_cmd_tension_N, row.control.tension_cmd_N.minCoeff());
    sum.max_cmd_tension_N = std::max(sum.max_cmd_tension_N, row.control.tension_cmd_N.maxCoeff());
    sum.min_torque_Nm = std::min(sum.min_torque_Nm, row.control.tau_Nm.minCoeff());
    sum.max_torque_Nm = std::max(sum.max_torque_Nm, row.control.tau_Nm.maxCoeff());
    if (row.control.status != AllocationStatus::Optimal) ++sum.allocator_failures;
    if (row.control.saturated) ++sum.saturated_samples;
    // Counted above round-off of the delivered acceleration (m/s^2).
    if (row.control.acceleration_shortfall_mps2 > 1e-9) ++sum.limited_samples;
    sum.max_acceleration_shortfall_mps2 =
        std::max(sum.max_acceleration_shortfall_mps2, row.control.acceleration_shortfall_mps2);
  }
  if (!r.samples.empty()) {
    sum.rms_error_m = std::sqrt(sumSq / r.samples.size());
    const auto& last = r.samples.back();
    sum.final_error_m = (last.ref.X - last.X).norm();
  }
  // Slack: from the events where the plant reports them (rigid cables, exact
  // times), else from the sampled flags (elastic cables).
  const double tEnd = r.samples.empty() ? 0.0 : r.samples.back().t_s;
  if (!r.events.empty()) {
    std::vector<double> since(r.samples.empty() ? 0 : r.samples.front().tension_N.size(), -1.0);
    for (const CableEvent& e : r.events) {
      if (e.kind == CableEventKind::Slack) {
        ++sum.slack_events;
        since[e.cable] = e.t_s;
      } else if (since[e.cable] >= 0) {
        sum.slack_time_s += e.t_s - since[e.cable];
        since[e.cable] = -1;
      }
    }
    for (double t0 : since)
      if (t0 >= 0) sum.slack_time_s += tEnd - t0;
  } else if (r.samples.size() > 1) {
    const double dt = 1.0 / s.output.sample_hz;
    for (size_t k = 0; k < r.samples.size(); ++k)
      for (size_t i = 0; i < r.samples[k].slack.size(); ++i) {
        if (r.samples[k].slack[i]) sum.slack_time_s += (k + 1 < r.samples.size()) ? dt : 0.0;
        if (k > 0 && r.samples[k].slack[i] && !r.samples[k - 1].slack[i]) ++sum.slack_events;
      }
  }
  sum.realtime_factor = wall > 0 ? tEnd / wall : 0.0;
  return sum;
}

namespace {

bool finiteSample(const PlantSample& row) {
  return row.X.allFinite() && row.Xd.allFinite() && row.tension_N.allFinite() &&
         row.beta_rad.allFinite() && row.betad_radps.allFinite() &&
         row.control.tau_Nm.allFinite() && row.control.tension_cmd_N.allFinite() &&
         row.control.F_V.allFinite();
}

std::string at(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, " at t = %.6g s", t);
  return buf;
}

}  // namespace

RunOutput runScenario(const scenario::Scenario& s, std::function<bool(const PlantSample&)> on_sample) {
  RunOutput out;
  out.scenario = s;
  auto controller = makeController(s);
  auto plant = makePlant(s, controller);
  SimulationOptions opt;
  opt.duration_s = s.simulation.duration;
  opt.sample_hz = s.output.sample_hz;
  opt.accuracy = s.simulation.accuracy;
  if (std::isfinite(s.robot.initial_position[0]))
    opt.initial_position_m = Vec2(s.robot.initial_position[0], s.robot.initial_position[1]);

  // Our own checks on every sample, before the caller's. The rows are also
  // kept here so that an exception out of the plant does not lose them.
  std::string failure, kind;
  double failureTime = 0;
  int notOptimal = 0;
  double notOptimalSince = 0;
  std::vector<PlantSample> rows;
  opt.on_sample = [&](const PlantSample& row) {
    rows.push_back(row);
    if (!finiteSample(row)) {
      kind = "non_finite";
      failure = "non-finite value (NaN or infinity) in the state or the commands" + at(row.t_s);
      failureTime = row.t_s;
      return false;
    }
    if (row.control.status != AllocationStatus::Optimal) {
      if (notOptimal++ == 0) notOptimalSince = row.t_s;
      if (notOptimal > kMaxConsecutiveAllocatorFailures) {
        kind = "allocator_infeasible";
        failure = "tension allocation not Optimal (" + toString(row.control.status) + ") for " +
                  std::to_string(notOptimal) + " consecutive samples since t = " +
                  std::to_string(notOptimalSince) + " s; stopped" + at(row.t_s);
        failureTime = row.t_s;
        return false;
      }
    } else {
      notOptimal = 0;
    }
    if (on_sample && !on_sample(row)) {
      kind = "stopped";
      failure = "stopped by the caller" + at(row.t_s);
      failureTime = row.t_s;
      return false;
    }
    return true;
  };
  const auto start = std::chrono::steady_clock::now();
  try {
    out.result = plant->simulate(opt);
  } catch (const std::exception& e) {
    out.result = SimulationResult{};
    out.result.samples = std::move(rows);
    out.result.completed = false;
    kind = "exception";
    failureTime = out.result.samples.empty() ? 0.0 : out.result.samples.back().t_s;
    failure = std::string(plant->name()) + " failed: " + e.what() + at(failureTime);
  }
  rows.clear();
  rows.shrink_to_fit();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!kind.empty()) {
    out.result.completed = false;
    out.result.failure = failure;
  }
  out.summary = summarize(s, out.result, wall);
  if (!out.summary.completed) {
    if (kind.empty()) {
      kind = "integrator";
      failureTime = out.result.samples.empty() ? 0.0 : out.result.samples.back().t_s;
    }
    out.summary.failure_kind = kind;
    out.summary.failure_time_s = failureTime;
    if (out.summary.failure.empty()) out.summary.failure = "the run stopped early" + at(failureTime);
  }
  return out;
}

}  // namespace cddr::runner
