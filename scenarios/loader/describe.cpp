// The model described for the renderer; see describe.hpp.
#include "describe.hpp"

#include "paper.hpp"
#include "scenario_keys.hpp"
#include "scenario_schema.hpp"
#include "scenario_text.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <mutex>

namespace cddr::scenario {
namespace {

namespace k = keys;

runfiles::Point pt(const Vec2& v) { return {v.x(), v.y()}; }

/// A number for the report: 4 significant digits, as the report's tables.
std::string num(double v) {
  if (std::isnan(v)) return "n/a";
  if (std::isinf(v)) return v > 0 ? "∞" : "−∞";
  char b[64];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}
std::string point(const Vec2& p) { return "(" + num(p.x()) + ", " + num(p.y()) + ")"; }

template <class E>
std::string name(const Choices<E>& table, const std::string& key, E value) {
  return choiceName(table, key, value);
}

std::string gains(double one, const std::vector<double>& axes) {
  if (axes.empty()) return num(one);
  std::string g = "[";
  for (std::size_t i = 0; i < axes.size(); ++i) g += (i ? ", " : "") + num(axes[i]);
  return g + "]";
}

/// The trajectory in words, for the parameters table.
std::string trajectoryText(const TrajectorySpec& t) {
  const std::string type = name(trajectoryTypes(), k::trajectory::type, t.type);
  auto pointsText = [&](const std::vector<Vec2>& ps) {
    std::string s = type + ", " + std::to_string(ps.size()) + " points";
    for (std::size_t i = 0; i < ps.size(); ++i) s += (i ? " " : ": ") + point(ps[i]);
    return s + " m";
  };
  auto limitsText = [&](double speed, double accel, const double* jerk) {
    std::string s = ", limits: speed " + num(speed) + " m/s, acceleration " + num(accel) + " m/s²";
    if (jerk) s += ", jerk " + num(*jerk) + " m/s³";
    return s;
  };
  switch (t.type) {
    case TrajectoryType::Circle:
      return type + ", centre " + point(t.circle.center_m) + ", radius " + num(t.circle.radius_m) + " m, period " +
             num(t.circle.period_s) + " s, profile " + name(circleProfiles(), k::trajectory::profile, t.circle.profile) +
             ", start " + num(text::degreesFromRadians(t.circle.start_angle_rad)) + "°, " + num(t.circle.revolutions) +
             " rev";
    case TrajectoryType::Hold: return type + ", at " + point(t.hold.point_m) + " m";
    case TrajectoryType::Waypoints: {
      std::string s = pointsText(t.waypoints.points_m) + ", " +
                      name(waypointInterpolations(), k::trajectory::interpolation, t.waypoints.interpolation) +
                      " interpolation";
      if (t.waypoints.times_s.empty())
        return s + ", timed from the" + limitsText(t.waypoints.max_speed_mps, t.waypoints.max_acceleration_mps2, nullptr);
      s += ", times";
      for (double v : t.waypoints.times_s) s += " " + num(v);
      return s + " s";
    }
    case TrajectoryType::Lines: {
      const bool jerk = t.lines.profile == SpeedProfile::SCurve;
      std::string s = pointsText(t.lines.points_m) + ", " +
                      name(speedProfiles(), k::trajectory::speed_profile, t.lines.profile) + " profile";
      if (t.lines.blend_radius_m > 0) s += ", blend radius " + num(t.lines.blend_radius_m) + " m";
      return s + ", timed from the" +
             limitsText(t.lines.limits.max_speed_mps, t.lines.limits.max_acceleration_mps2,
                        jerk ? &t.lines.limits.max_jerk_mps3 : nullptr);
    }
    case TrajectoryType::Lissajous:
      return type + ", centre " + point(t.lissajous.center_m) + ", amplitude " + point(t.lissajous.amplitude_m) +
             " m, frequency " + point(t.lissajous.frequency_hz) + " Hz, phase " +
             num(text::degreesFromRadians(t.lissajous.phase_rad)) + "°, ramp " + num(t.lissajous.ramp_s) +
             " s, duration " + num(t.lissajous.duration_s) + " s";
    case TrajectoryType::File: return type + " " + t.source_file;
    case TrajectoryType::Gcode: {
      const bool jerk = t.gcode.profile == SpeedProfile::SCurve;
      return type + " " + t.source_file + ", origin at " + point(t.gcode_origin_m) + " m, " +
             name(speedProfiles(), k::trajectory::speed_profile, t.gcode.profile) + " profile" +
             limitsText(t.gcode.limits.max_speed_mps, t.gcode.limits.max_acceleration_mps2,
                        jerk ? &t.gcode.limits.max_jerk_mps3 : nullptr);
    }
    case TrajectoryType::Sequence: {
      std::string s = "sequence of " + std::to_string(t.pieces.size()) + " pieces:";
      for (std::size_t i = 0; i < t.pieces.size(); ++i)
        s += (i ? ", " : " ") + name(trajectoryTypes(), k::trajectory::type, t.pieces[i].type);
      return s;
    }
  }
  return type;
}

std::vector<runfiles::SceneFile::Parameter> parameters(const Model& m) {
  const Scenario& s = m.scenario;
  const RobotParams& r = s.robot;
  std::vector<runfiles::SceneFile::Parameter> rows;
  auto row = [&](const std::string& label, const std::string& value, const std::string& unit = "") {
    rows.push_back({label, value, unit});
  };
  std::string a;
  for (std::size_t i = 0; i < r.anchors_m.size(); ++i) a += (i ? ", " : "") + ("A" + std::to_string(i + 1)) + " " + point(r.anchors_m[i]);
  row("cables n", std::to_string(r.anchors_m.size()));
  if (s.frame.anchors_m.empty()) row("base side L_B", num(s.frame.side_m), "m");
  else row("base side L_B", "explicit anchors");
  row("anchors A_i", a, "m");
  row("mass m", num(r.mass_kg), "kg");
  row("gravity", point(r.gravity_mps2), "m/s²");
  row("pulley radius r", num(s.pulley.radius_m), "m");
  row("pulley inertia J_i", num(s.pulley.inertia_kgm2), "kg m²");
  row("pulley damping c_i", num(s.pulley.damping_Nms), "N m s");
  if (r.platform) {
    std::string b;
    for (std::size_t i = 0; i < r.platform->attachments_m.size(); ++i)
      b += (i ? ", " : "") + ("b" + std::to_string(i + 1)) + " " + point(r.platform->attachments_m[i]);
    row("platform inertia I_G", num(r.platform->inertia_kgm2), "kg m²");
    row("platform attachments b_i", b, "m (platform frame)");
  }
  const CableParams& cable = s.plant.simbody.cable;
  row("cable model", name(cableModels(), k::robot::cable::model, cable.model) +
                         (cable.model == CableModel::Elastic ? " (EA " + num(cable.stiffness_EA_N) + " N, damping " +
                                                                   num(cable.damping_Nspm) + " N s/m)"
                                                             : ""));
  row("trajectory", trajectoryText(s.trajectory));
  if (r.platform) {
    const OrientationParams& o = s.trajectory.orientation;
    row("orientation reference θ_R",
        name(orientationProfiles(), k::trajectory::orientation::profile, o.profile) + ", θ_R(0) " +
            num(text::degreesFromRadians(o.theta0_rad)) + "°" +
            (o.profile == OrientationProfile::FollowPath
                 ? ", turn over the path " + num(text::degreesFromRadians(o.amplitude_rad)) + "°"
                 : ""));
  }
  const ControllerParams& c = s.controller;
  row("controller", name(controlLaws(), k::controller::law, c.law) + ", K_P " + gains(c.kp, c.kp_axes) + ", K_D " +
                        gains(c.kd, c.kd_axes) + ", feedforward " + (c.feedforward ? "on" : "off") + ", virtual input " +
                        name(virtualInputs(), k::controller::virtual_input, c.virtual_input) +
                        (c.rate_hz > 0 ? ", " + num(c.rate_hz) + " Hz" : ", continuous"));
  row("allocator", name(allocatorMethods(), k::allocator::method, s.allocator.method) + ", tension " +
                       num(s.allocator.limits.min_N) + " .. " + num(s.allocator.limits.max_N) + " N");
  row("simulation", "plant " + plantName(m) + ", duration " + num(s.simulation.duration_s) + " s, accuracy " +
                        num(s.simulation.accuracy));
  row("output", num(s.simulation.sample_hz) + " Hz samples; video " +
                    (s.video.enabled ? std::to_string(s.video.width) + "x" + std::to_string(s.video.height) + " at " +
                                           num(s.video.fps) + " fps"
                                     : "off"));
  return rows;
}

/// The limits a reference is timed from, for the plot of the reference
/// against them: `lines` and `gcode`, and `waypoints` without times.
runfiles::SceneFile::Limits limitsOf(const TrajectorySpec& t) {
  runfiles::SceneFile::Limits l;
  const std::string type = name(trajectoryTypes(), k::trajectory::type, t.type);
  auto path = [&](const SpeedProfile profile, const MotionLimits& limits, bool feed) {
    l.timed = true;
    l.what = type + ", " + name(speedProfiles(), k::trajectory::speed_profile, profile) + " profile" +
             (feed ? " (feed rates may cap it lower)" : "");
    l.max_speed_mps = limits.max_speed_mps;
    l.max_acceleration_mps2 = limits.max_acceleration_mps2;
    if (profile == SpeedProfile::SCurve) l.max_jerk_mps3 = limits.max_jerk_mps3;
    else l.jerk_note = "trapezoidal: no jerk limit";
  };
  switch (t.type) {
    case TrajectoryType::Lines: path(t.lines.profile, t.lines.limits, false); break;
    case TrajectoryType::Gcode: path(t.gcode.profile, t.gcode.limits, true); break;
    case TrajectoryType::Waypoints: {
      if (!t.waypoints.times_s.empty()) break;
      const std::string interpolation =
          name(waypointInterpolations(), k::trajectory::interpolation, t.waypoints.interpolation);
      l.timed = true;
      l.what = "waypoints timed from the limits, " + interpolation + " interpolation" +
               (t.waypoints.interpolation == WaypointInterpolation::QuinticStop
                    ? ""
                    : " (only " +
                          name(waypointInterpolations(), k::trajectory::interpolation, WaypointInterpolation::QuinticStop) +
                          " keeps them exactly)");
      l.max_speed_mps = t.waypoints.max_speed_mps;
      l.max_acceleration_mps2 = t.waypoints.max_acceleration_mps2;
      l.jerk_note = "waypoints: no jerk limit";
      break;
    }
    default: break;
  }
  return l;
}

}  // namespace

runfiles::SceneFile::PaperCase paperCase(const Model& m) {
  // Against the paper's case of the same cables and feedforward
  // (paper.json), key by key through the schema: a number within the data's
  // tolerances, anything else as the resolved file writes it; the anchors
  // as points (a regular polygon or the same explicit list).
  const runfiles::PaperData& paper = runfiles::paperData();
  const Scenario& s = m.scenario;
  runfiles::SceneFile::PaperCase pc;
  auto& mismatches = pc.mismatches;
  const int n = static_cast<int>(s.robot.anchors_m.size());
  const runfiles::PaperCase* c = paper.find(n, s.controller.feedforward);
  if (!c) {
    mismatches.push_back(k::robot::cables + " = " + std::to_string(n) + " (paper: 3 or 4)");
    return pc;
  }
  // The paper's scenario of this case, loaded once per process and only
  // when asked for (a run compares itself with one case, not four).
  static std::mutex mutex;
  static std::map<std::string, Scenario> loaded;
  const Scenario& p = [&]() -> const Scenario& {
    const std::lock_guard<std::mutex> lock(mutex);
    auto it = loaded.find(c->scenario);
    if (it == loaded.end()) it = loaded.emplace(c->scenario, parseValues(c->yaml, c->scenario)).first;
    return it->second;
  }();
  auto same = [&](double v, double want) {
    if (std::isinf(want) || std::isnan(want)) return v == want || (std::isnan(v) && std::isnan(want));
    if (want == 0) return std::abs(v) <= paper.same_absolute;
    return std::abs(v - want) <= paper.same_relative * std::abs(want);
  };
  // Enough digits to show any difference beyond same_relative.
  auto digits = [](double v) {
    char b[64];
    std::snprintf(b, sizeof b, "%.12g", v);
    return std::string(b);
  };
  for (const schema::Field& field : schema::fields()) {
    if (paper.mayDiffer(field.path)) continue;
    // (A gain's unit depends on the reading: left out.)
    const std::string unit = field.unit.empty() || field.kind == schema::Kind::Gains ? "" : " " + field.unit;
    const bool numbers = field.kind == schema::Kind::Number ||
                         (field.kind == schema::Kind::Gains && field.numbers.get(s).empty() && field.numbers.get(p).empty());
    if (numbers) {
      if (!same(field.number.get(s), field.number.get(p)))
        mismatches.push_back(field.path + " = " + digits(field.number.get(s)) + " (paper: " + digits(field.number.get(p)) + unit + ")");
    } else if (field.kind == schema::Kind::Point) {
      const Vec2 v = field.point.get(s), w = field.point.get(p);
      if (!same(v[0], w[0]) || !same(v[1], w[1]))
        mismatches.push_back(field.path + " = (" + digits(v[0]) + ", " + digits(v[1]) + ") (paper: (" + digits(w[0]) + ", " + digits(w[1]) + ")" +
                     unit + ")");
    } else {
      const std::string v = schema::yamlValue(field, s), w = schema::yamlValue(field, p);
      if (v != w) mismatches.push_back(field.path + " = " + v + " (paper: " + w + ")");
    }
  }
  const double side = p.frame.side_m;
  bool anchors = true;
  for (int i = 0; i < n; ++i)
    anchors = anchors && (s.robot.anchors_m[i] - p.robot.anchors_m[i]).lpNorm<Eigen::Infinity>() <=
                             paper.same_relative * side;
  if (!anchors)
    mismatches.push_back(s.frame.anchors_m.empty()
                     ? k::robot::side + " = " + digits(s.frame.side_m) + " m (paper, " + std::to_string(n) +
                           " cables: " + digits(side) + " m)"
                     : k::robot::anchors + " are not the regular " + std::to_string(n) + "-gon of side " + digits(side) +
                           " m");
  // The paper starts on the reference: no initial position, or the circle's start.
  const Vec2& X0 = s.simulation.initial_position_m;
  const Vec2 start = m.trajectory->at(0).X;
  if (!std::isnan(X0[0]) && !(same(X0[0], start[0]) && same(X0[1], start[1])))
    mismatches.push_back(k::robot::initial_position + " = (" + digits(X0[0]) + ", " + digits(X0[1]) + ") m (paper: the circle's start)");
  pc.is = mismatches.empty();
  if (pc.is)
    pc.name = std::to_string(n) + "-cable, " + (c->feedforward ? "feedforward" : "no feedforward") + " (" + c->figure +
              ")" +
              (s.controller.virtual_input == VirtualInput::Force
                   ? ""
                   : ", " + name(virtualInputs(), k::controller::virtual_input, s.controller.virtual_input) + " reading");
  return pc;
}

runfiles::SceneFile describe(const Model& m) {
  const Scenario& s = m.scenario;
  runfiles::SceneFile f;
  f.name = s.name;
  f.description = s.description;
  for (const Vec2& a : s.robot.anchors_m) f.anchors_m.push_back(pt(a));
  for (const Pulley& p : s.robot.pulleys) {
    f.pulley_radius_m.push_back(p.radius_m);
    f.tangent_wrap.push_back(p.exit != Exit::Tangent ? 0 : p.wrap == Wrap::Ccw ? 1 : -1);
  }
  if (s.robot.platform)
    for (const Vec2& b : s.robot.platform->attachments_m) f.attachments_m.push_back(pt(b));
  for (const Vec2& p : m.trajectory->markers()) f.markers_m.push_back(pt(p));
  if (s.trajectory.type == TrajectoryType::Circle)
    f.half_motion_s = s.trajectory.circle.period_s * s.trajectory.circle.revolutions / 2;
  f.limits = limitsOf(s.trajectory);
  f.feedforward = s.controller.feedforward;
  f.torque_reading = s.controller.virtual_input == VirtualInput::Torque;
  f.min_tension_N = s.allocator.limits.min_N;
  f.max_tension_N = s.allocator.limits.max_N;
  f.tau_min_Nm = s.controller.tau_min_Nm;
  f.tau_max_Nm = s.controller.tau_max_Nm;
  f.plant = plantName(m);
  f.parameters = parameters(m);
  f.paper = paperCase(m);
  f.video = {s.video.enabled, s.video.fps, s.video.width, s.video.height};
  return f;
}

}  // namespace cddr::scenario
