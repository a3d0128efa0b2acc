#include "run_files.hpp"

#include "scene_file.hpp"
#include "scenario_keys.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <limits>
#include <stdexcept>

namespace cddr::runfiles {

std::vector<std::string> runOutputs() {
  return {kTimeSeries, kSummary, kScenario, kScene, kVideo, kReport, kPlots, kFrames};
}

std::string columnName(Column c, bool torque) {
  switch (c) {
    case Column::Time: return "t_s";
    case Column::X: return "x_m";
    case Column::Y: return "y_m";
    case Column::Vx: return "vx_mps";
    case Column::Vy: return "vy_mps";
    case Column::XR: return "xr_m";
    case Column::YR: return "yr_m";
    case Column::VxR: return "vxr_mps";
    case Column::VyR: return "vyr_mps";
    case Column::Ex: return "ex_m";
    case Column::Ey: return "ey_m";
    case Column::XRdd: return "xrdd_mps2";
    case Column::YRdd: return "yrdd_mps2";
    case Column::FVx: return torque ? "fvx_Nm" : "fvx_N";
    case Column::FVy: return torque ? "fvy_Nm" : "fvy_N";
    case Column::CtrlTime: return "ctrl_t_s";
    case Column::XHat: return "xhat_m";
    case Column::YHat: return "yhat_m";
    case Column::CtrlXR: return "ctrl_xr_m";
    case Column::CtrlYR: return "ctrl_yr_m";
    case Column::CtrlEx: return "ctrl_ex_m";
    case Column::CtrlEy: return "ctrl_ey_m";
    case Column::Theta: return "theta_rad";
    case Column::Thetad: return "thetad_radps";
    case Column::ThetaR: return "thetar_rad";
    case Column::ThetadR: return "thetadr_radps";
    case Column::ETheta: return "etheta_rad";
    case Column::FVm: return torque ? "fvm_Nm2" : "fvm_Nm";
    case Column::Moment: return "moment_Nm";
    case Column::ThetaHat: return "thetahat_rad";
    case Column::CtrlETheta: return "ctrl_etheta_rad";
    case Column::AllocOk: return "alloc_ok";
    case Column::Saturated: return "saturated";
    case Column::AccelShortfall: return "accel_shortfall_mps2";
  }
  throw std::logic_error("runfiles: unknown column");
}

std::string columnName(CableColumn c, int cable) {
  const std::string i = std::to_string(cable);
  switch (c) {
    case CableColumn::TensionCmd: return "tcmd" + i + "_N";
    case CableColumn::Tension: return "t" + i + "_N";
    case CableColumn::Torque: return "tau" + i + "_Nm";
    case CableColumn::Angle: return "beta" + i + "_rad";
    case CableColumn::Rate: return "betad" + i + "_radps";
    case CableColumn::Slack: return "slack" + i;
  }
  throw std::logic_error("runfiles: unknown cable column");
}

std::string columnName(const ColumnRef& c, bool torque) {
  return c.per_cable ? columnName(c.cable_column, c.cable) : columnName(c.column, torque);
}

std::vector<ColumnRef> layout(int cables, bool platform) {
  std::vector<ColumnRef> cols;
  auto scalar = [&](Column c) { cols.push_back(ColumnRef{false, c, CableColumn::Tension, 0}); };
  for (Column c : {Column::Time, Column::X, Column::Y, Column::Vx, Column::Vy, Column::XR, Column::YR, Column::VxR,
                   Column::VyR, Column::Ex, Column::Ey, Column::XRdd, Column::YRdd, Column::FVx, Column::FVy,
                   Column::CtrlTime, Column::XHat, Column::YHat, Column::CtrlXR, Column::CtrlYR, Column::CtrlEx,
                   Column::CtrlEy})
    scalar(c);
  if (platform)
    for (Column c : {Column::Theta, Column::Thetad, Column::ThetaR, Column::ThetadR, Column::ETheta, Column::FVm,
                     Column::Moment, Column::ThetaHat, Column::CtrlETheta})
      scalar(c);
  for (CableColumn c : {CableColumn::TensionCmd, CableColumn::Tension, CableColumn::Torque, CableColumn::Angle,
                        CableColumn::Rate, CableColumn::Slack})
    for (int i = 1; i <= cables; ++i) cols.push_back(ColumnRef{true, Column::Time, c, i});
  for (Column c : {Column::AllocOk, Column::Saturated, Column::AccelShortfall}) scalar(c);
  return cols;
}

std::vector<std::string> header(int cables, bool torque, bool platform) {
  std::vector<std::string> names;
  for (const ColumnRef& c : layout(cables, platform)) names.push_back(columnName(c, torque));
  return names;
}

std::string columnMeaning(Column c) {
  switch (c) {
    case Column::Time: return "sample time";
    case Column::X: return "true end-effector position X, x";
    case Column::Y: return "true end-effector position X, y";
    case Column::Vx: return "true end-effector velocity, x";
    case Column::Vy: return "true end-effector velocity, y";
    case Column::XR: return "reference X_R at the row's time, x";
    case Column::YR: return "reference X_R at the row's time, y";
    case Column::VxR: return "reference velocity, x";
    case Column::VyR: return "reference velocity, y";
    case Column::Ex: return "tracking error e = X_R - X, x";
    case Column::Ey: return "tracking error e = X_R - X, y";
    case Column::XRdd: return "reference acceleration, x";
    case Column::YRdd: return "reference acceleration, y";
    case Column::FVx: return "virtual input F_V of eq. (14), x (N, or N m under the torque reading)";
    case Column::FVy: return "virtual input F_V of eq. (14), y";
    case Column::CtrlTime: return "time of the reading the applied controller output was computed from (the last tick)";
    case Column::XHat: return "the controller's estimate X^ (forward kinematics), x";
    case Column::YHat: return "the controller's estimate X^, y";
    case Column::CtrlXR: return "the reference the controller used, x";
    case Column::CtrlYR: return "the reference the controller used, y";
    case Column::CtrlEx: return "the controller's error X_R - X^, x";
    case Column::CtrlEy: return "the controller's error X_R - X^, y";
    case Column::Theta: return "platform only: true orientation theta";
    case Column::Thetad: return "platform only: its rate";
    case Column::ThetaR: return "platform only: reference theta_R at the row's time";
    case Column::ThetadR: return "platform only: reference rate";
    case Column::ETheta: return "platform only: orientation error theta_R - theta at the row's time";
    case Column::FVm: return "platform only: moment entry of F_V (N m, or N m² under the torque reading)";
    case Column::Moment: return "platform only: the moment asked of the allocator, third row of S T";
    case Column::ThetaHat: return "platform only: the controller's estimate theta^ (forward kinematics)";
    case Column::CtrlETheta: return "platform only: the controller's error theta_R - theta^";
    case Column::AllocOk: return "1 when the allocation was Optimal";
    case Column::Saturated: return "1 when a motor torque sits at a limit";
    case Column::AccelShortfall: return "dynamic allocation at its limits: |delivered - commanded acceleration|";
  }
  return "";
}

std::string columnMeaning(CableColumn c) {
  switch (c) {
    case CableColumn::TensionCmd: return "allocated tension of cable i";
    case CableColumn::Tension: return "the plant's tension of cable i (Simbody multiplier, or eq. 4)";
    case CableColumn::Torque: return "motor torque of cable i";
    case CableColumn::Angle: return "pulley angle of cable i";
    case CableColumn::Rate: return "pulley rate of cable i";
    case CableColumn::Slack: return "1 when cable i is slack";
  }
  return "";
}

std::string columnsTable() {
  std::string t = "| column | meaning |\n|---|---|\n";
  for (const ColumnRef& c : layout(1, /*platform=*/true)) {
    std::string name = columnName(c);
    if (c.per_cable) name.replace(name.find('1'), 1, "<i>");
    t += "| `" + name + "` | " + (c.per_cable ? columnMeaning(c.cable_column) : columnMeaning(c.column)) + " |\n";
  }
  return t;
}

std::string summaryTable() {
  std::string t = "| key | unit | meaning |\n|---|---|---|\n";
  for (const SummaryNumber& n : summaryNumbers())
    t += "| `" + n.key + "` | " + (n.unit.empty() ? "—" : n.unit) + " | " + n.meaning + " |\n";
  for (const MotorNumber& n : motorNumbers())
    t += "| `motors[i]." + n.key + "` | " + n.unit + " | motor i: " + n.meaning + " |\n";
  return t;
}

std::string withOutputTables(const std::string& text) {
  std::string out = text;
  auto replace = [&](const std::string& name, const std::string& table) {
    const std::string open = "<!-- " + name + " -->", close = "<!-- /" + name + " -->";
    const std::size_t a = out.find(open), b = out.find(close);
    if (a == std::string::npos || b == std::string::npos || b < a)
      throw std::runtime_error("no `" + open + "` ... `" + close + "` block");
    out = out.substr(0, a + open.size()) + "\n" + table + out.substr(b);
  };
  replace("timeseries.csv", columnsTable());
  replace("summary.json", summaryTable());
  return out;
}

HeaderInfo checkHeader(const std::vector<std::string>& names) {
  auto has = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) != names.end(); };
  HeaderInfo info;
  while (has(columnName(CableColumn::Tension, info.cables + 1))) ++info.cables;
  info.torque_reading = has(columnName(Column::FVx, true));
  info.platform = has(columnName(Column::Theta));
  for (const std::string& n : header(info.cables, info.torque_reading, info.platform))
    if (!has(n)) throw std::runtime_error("missing column '" + n + "'");
  return info;
}

double SummaryNumber::value(const Summary& s) const {
  if (real) return s.*real;
  if (count) return s.*count;
  return static_cast<double>(s.*large);
}

const std::vector<MotorNumber>& motorNumbers() {
  static const std::vector<MotorNumber> numbers = {
      {"peak_torque_Nm", "N m", "peak |τ_i|", &MotorFigures::peak_torque_Nm, "motor_peak_torque_Nm"},
      {"rms_torque_Nm", "N m", "RMS of τ_i over the samples", &MotorFigures::rms_torque_Nm, "motor_rms_torque_Nm"},
      {"peak_power_W", "W", "peak |τ_i β̇_i|, mechanical power at the shaft", &MotorFigures::peak_power_W,
       "motor_peak_power_W"},
      {"mean_power_W", "W", "mean of τ_i β̇_i over the samples (net; < 0: the motor absorbs energy)",
       &MotorFigures::mean_power_W, "motor_mean_power_W"},
      {"peak_speed_radps", "rad/s", "peak |β̇_i|", &MotorFigures::peak_speed_radps, "peak_pulley_speed_radps"},
      {"peak_cable_speed_mps", "m/s", "peak |r_i β̇_i|, the cable's speed on its drum",
       &MotorFigures::peak_cable_speed_mps, "peak_cable_speed_mps"},
      {"peak_tension_rate_Nps", "N/s", "peak |Δt_i / Δt| of the plant's tension between consecutive samples",
       &MotorFigures::peak_tension_rate_Nps, "peak_tension_rate_Nps"},
  };
  return numbers;
}

const std::vector<SummaryNumber>& summaryNumbers() {
  static const std::vector<SummaryNumber> numbers = [] {
    std::vector<SummaryNumber> n;
    auto real = [&](const char* key, const char* unit, const char* meaning, double Summary::*m) {
      n.push_back({key, unit, meaning, m, nullptr, nullptr});
    };
    auto count = [&](const char* key, const char* meaning, int Summary::*m) {
      n.push_back({key, "", meaning, nullptr, m, nullptr});
    };
    real("duration_s", "s", "time of the last sample", &Summary::end_time_s);
    real("peak_error_x_m", "m", "peak |e_x|", &Summary::peak_error_x_m);
    real("peak_error_y_m", "m", "peak |e_y|", &Summary::peak_error_y_m);
    real("peak_error_m", "m", "peak |e|", &Summary::peak_error_m);
    real("t_peak_s", "s", "time of the peak |e|", &Summary::t_peak_s);
    real("rms_error_m", "m", "RMS of |e| over the samples", &Summary::rms_error_m);
    real("final_error_m", "m", "|e| at the last sample", &Summary::final_error_m);
    real("peak_error_theta_rad", "rad", "platform: peak |e_θ| = |θ_R − θ| (0 for the point mass)",
         &Summary::peak_error_theta_rad);
    real("rms_error_theta_rad", "rad", "platform: RMS of e_θ over the samples", &Summary::rms_error_theta_rad);
    real("final_error_theta_rad", "rad", "platform: |e_θ| at the last sample", &Summary::final_error_theta_rad);
    real("min_tension_N", "N", "lowest plant tension", &Summary::min_tension_N);
    real("max_tension_N", "N", "highest plant tension", &Summary::max_tension_N);
    real("min_cmd_tension_N", "N", "lowest allocated tension", &Summary::min_cmd_tension_N);
    real("max_cmd_tension_N", "N", "highest allocated tension", &Summary::max_cmd_tension_N);
    real("min_torque_Nm", "N m", "lowest motor torque", &Summary::min_torque_Nm);
    real("max_torque_Nm", "N m", "highest motor torque", &Summary::max_torque_Nm);
    count("slack_events", "taut-to-slack transitions, cables slack at t = 0 included", &Summary::slack_events);
    real("slack_time_s", "s", "slack time summed over the cables", &Summary::slack_time_s);
    real("outside_time_s", "s", "time outside the anchors' polygon", &Summary::outside_time_s);
    real("max_outside_m", "m", "largest distance beyond an edge of the anchors' polygon", &Summary::max_outside_m);
    count("allocator_failures", "samples whose allocation was not Optimal", &Summary::allocator_failures);
    count("saturated_samples", "samples with a motor torque at a limit", &Summary::saturated_samples);
    count("limited_samples", "samples whose commanded acceleration the limits cut back", &Summary::limited_samples);
    real("max_acceleration_shortfall_mps2", "m/s^2", "largest acceleration cut back by the limits",
         &Summary::max_acceleration_shortfall_mps2);
    real("motor_peak_torque_Nm", "N m", "largest peak |τ_i| over the motors", &Summary::motor_peak_torque_Nm);
    real("motor_rms_torque_Nm", "N m", "largest RMS torque over the motors", &Summary::motor_rms_torque_Nm);
    real("motor_peak_power_W", "W", "largest peak |τ_i β̇_i| over the motors", &Summary::motor_peak_power_W);
    real("motor_mean_power_W", "W", "largest mean τ_i β̇_i over the motors", &Summary::motor_mean_power_W);
    real("peak_pulley_speed_radps", "rad/s", "largest |β̇_i| over the pulleys", &Summary::peak_pulley_speed_radps);
    real("peak_cable_speed_mps", "m/s", "largest |r_i β̇_i| over the cables", &Summary::peak_cable_speed_mps);
    real("peak_tension_rate_Nps", "N/s", "largest tension rate over the cables (between consecutive samples)",
         &Summary::peak_tension_rate_Nps);
    n.push_back({"control_evaluations", "",
                 "controller evaluations (with " + scenario::keys::allocator::anchor_per_step +
                     " on the Simbody plant, one more per "
                 "integrator step unless the step's start had a full allocation)",
                 nullptr, nullptr, &Summary::control_evaluations});
    n.push_back({"continued_allocations", "",
                 "of those, allocations that continued the integrator step's anchor without a solve", nullptr,
                 nullptr, &Summary::continued_allocations});
    n.push_back({"integrator_steps", "", "steps of the plant's integrator", nullptr, nullptr, &Summary::integrator_steps});
    n.push_back({"integrator_evaluations", "", "evaluations of the equations of motion by the plant's integrator",
                 nullptr, nullptr, &Summary::integrator_evaluations});
    real("preflight_failed_fraction", "", "fraction of the pre-flight's 1 ms reference samples that fail a condition",
         &Summary::preflight_failed_fraction);
    real("preflight_first_failure_s", "s", "first failing pre-flight sample (null when none fails)",
         &Summary::preflight_first_failure_s);
    real("wall_time_s", "s", "wall time of the simulation", &Summary::wall_time_s);
    real("realtime_factor", "", "simulated seconds per wall second", &Summary::realtime_factor);
    return n;
  }();
  return numbers;
}

const SummaryNumber& summaryNumber(const std::string& key) {
  for (const SummaryNumber& n : summaryNumbers())
    if (n.key == key) return n;
  throw std::logic_error("summary.json has no number '" + key + "'");
}

namespace {
/// The wall-clock numbers, written after the cable events.
bool isWallTime(const SummaryNumber& n) { return n.key == "wall_time_s" || n.key == "realtime_factor"; }
/// The pre-flight check's numbers, absent from a summary.json written
/// by older versions.
bool isPreflight(const SummaryNumber& n) {
  return n.real == &Summary::preflight_failed_fraction || n.real == &Summary::preflight_first_failure_s;
}
/// The drivetrain figures' maxima, absent from a summary.json written before
/// the `motors` list existed.
bool isDrivetrain(const SummaryNumber& n) {
  for (const MotorNumber& m : motorNumbers())
    if (m.max_key == n.key) return true;
  return false;
}

void put(nlohmann::ordered_json& j, const SummaryNumber& n, const Summary& s) {
  if (n.real) j[n.key] = s.*n.real;
  else if (n.count) j[n.key] = s.*n.count;
  else j[n.key] = s.*n.large;
}
}  // namespace

std::string summaryJson(const Summary& s) {
  nlohmann::ordered_json j;
  j["scenario"] = s.scenario;
  j["plant"] = s.plant;
  j["integrator"] = s.integrator;
  j["completed"] = s.completed;
  if (!s.completed) {
    j["failure"] = s.failure;
    j["failure_kind"] = s.failure_kind;
    j["failure_time_s"] = s.failure_time_s;
  }
  if (!s.rendering.empty()) j["rendering"] = s.rendering;
  for (const SummaryNumber& n : summaryNumbers())
    if (!isWallTime(n)) put(j, n, s);
  j["preflight"] = s.preflight;
  j["preflight_failure"] = s.preflight_failure;
  auto& stretches = j["preflight_intervals"] = nlohmann::ordered_json::array();
  for (const auto& [a, b] : s.preflight_intervals) stretches.push_back({a, b});
  auto& motors = j["motors"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < s.motors.size(); ++i) {
    nlohmann::ordered_json m;
    m["motor"] = i + 1;
    for (const MotorNumber& n : motorNumbers()) m[n.key] = s.motors[i].*n.member;
    motors.push_back(m);
  }
  auto& events = j["cable_events"] = nlohmann::ordered_json::array();
  for (const SummaryEvent& e : s.cable_events) {
    nlohmann::ordered_json ev;
    ev["t_s"] = e.t_s;
    ev["cable"] = e.cable;
    ev["kind"] = e.kind;
    if (e.kind == "taut") ev["impact_speed_mps"] = e.impact_speed_mps;
    events.push_back(ev);
  }
  // Wall-time fields last: everything above is deterministic.
  for (const SummaryNumber& n : summaryNumbers())
    if (isWallTime(n)) put(j, n, s);
  return j.dump(2) + "\n";
}

Summary parseSummary(const std::string& text, const std::string& origin) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(origin + ": invalid JSON: " + e.what());
  }
  if (!j.is_object()) throw std::runtime_error(origin + ": expected a JSON object");
  auto need = [&](const char* key) -> const nlohmann::json& {
    if (!j.contains(key)) throw std::runtime_error(origin + ": missing key '" + key + "'");
    return j[key];
  };
  auto string = [&](const char* key) {
    const auto& v = need(key);
    if (!v.is_string()) throw std::runtime_error(origin + ": '" + key + "' is not a string");
    return v.get<std::string>();
  };
  // A number; null is how JSON writes a non-finite double (the minimum of
  // no samples), read back as NaN.
  auto number = [&](const std::string& key) {
    const auto& v = need(key.c_str());
    if (v.is_null()) return std::numeric_limits<double>::quiet_NaN();
    if (!v.is_number()) throw std::runtime_error(origin + ": '" + key + "' is not a number");
    return v.get<double>();
  };
  Summary s;
  s.scenario = string("scenario");
  s.plant = string("plant");
  s.integrator = j.contains("integrator") ? string("integrator") : "";  // absent in older versions' files
  if (!need("completed").is_boolean()) throw std::runtime_error(origin + ": 'completed' is not true or false");
  s.completed = j["completed"].get<bool>();
  if (!s.completed) {
    s.failure = string("failure");
    s.failure_kind = string("failure_kind");
    s.failure_time_s = number("failure_time_s");
  }
  if (j.contains("rendering")) s.rendering = string("rendering");
  // A summary.json from before the pre-flight check has none of its keys:
  // it reads as a run whose pre-flight was not run (preflight "", the
  // Summary defaults). With "preflight" present, every pre-flight key is
  // required.
  const bool has_preflight = j.contains("preflight");
  // Likewise the drivetrain figures: without `motors`, none of them (zeros).
  const bool has_motors = j.contains("motors");
  for (const SummaryNumber& n : summaryNumbers()) {
    if (!has_preflight && isPreflight(n)) continue;
    if (!has_motors && isDrivetrain(n)) continue;
    const double v = number(n.key);
    if (n.real) s.*n.real = v;
    else if (n.count) s.*n.count = static_cast<int>(v);
    else s.*n.large = static_cast<long>(v);
  }
  if (has_preflight) {
    s.preflight = string("preflight");
    s.preflight_failure = string("preflight_failure");
    const auto& stretches = need("preflight_intervals");
    if (!stretches.is_array()) throw std::runtime_error(origin + ": 'preflight_intervals' is not a list");
    for (const auto& st : stretches) {
      if (!st.is_array() || st.size() != 2 || !st[0].is_number() || !st[1].is_number())
        throw std::runtime_error(origin + ": a 'preflight_intervals' item is not [t0, t1]");
      s.preflight_intervals.emplace_back(st[0].get<double>(), st[1].get<double>());
    }
  }
  if (has_motors) {
    const auto& motors = j["motors"];
    if (!motors.is_array()) throw std::runtime_error(origin + ": 'motors' is not a list");
    for (const auto& m : motors) {
      if (!m.is_object()) throw std::runtime_error(origin + ": a 'motors' item is not an object");
      MotorFigures f;
      for (const MotorNumber& n : motorNumbers()) {
        if (!m.contains(n.key) || !(m[n.key].is_number() || m[n.key].is_null()))
          throw std::runtime_error(origin + ": motor " + std::to_string(s.motors.size() + 1) + " has no number '" +
                                   n.key + "'");
        f.*n.member = m[n.key].is_null() ? std::numeric_limits<double>::quiet_NaN() : m[n.key].get<double>();
      }
      s.motors.push_back(f);
    }
  }
  const auto& events = need("cable_events");
  if (!events.is_array()) throw std::runtime_error(origin + ": 'cable_events' is not a list");
  for (const auto& e : events) {
    SummaryEvent ev;
    if (!e.is_object() || !e.contains("t_s") || !e.contains("cable") || !e.contains("kind"))
      throw std::runtime_error(origin + ": a cable event without t_s, cable and kind");
    ev.t_s = e["t_s"].get<double>();
    ev.cable = e["cable"].get<int>();
    ev.kind = e["kind"].get<std::string>();
    if (e.contains("impact_speed_mps")) ev.impact_speed_mps = e["impact_speed_mps"].get<double>();
    s.cable_events.push_back(ev);
  }
  return s;
}

Summary loadSummary(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open summary '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return parseSummary(text.str(), path);
}

}  // namespace cddr::runfiles
