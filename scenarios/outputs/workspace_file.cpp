// workspace_summary.json's writer and reader; see workspace_file.hpp.
#include "workspace_file.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace cddr::runfiles {

std::string workspaceJson(const WorkspaceFile& w) {
  nlohmann::ordered_json j;
  j["scenario"] = w.scenario;
  j["anchors_m"] = w.anchors_m;
  j["platform"] = w.platform;
  j["request"] = {{"force_N", w.force_N},       {"directions", w.directions},
                  {"grid", w.grid},             {"moment_Nm", w.moment_Nm},
                  {"wrenches", w.wrenches},     {"theta_deg", w.theta_deg},
                  {"theta_max_deg", w.theta_max_deg}, {"theta_step_deg", w.theta_step_deg},
                  {"bisections", w.bisections}};
  j["static_load"] = w.static_load;
  j["tau_max_Nm"] = std::isfinite(w.tau_max_Nm) ? nlohmann::ordered_json(w.tau_max_Nm) : nullptr;
  j["torque_ceilings_N"] = w.torque_ceilings_N;
  j["path_m"] = w.path_m;
  for (const WorkspaceFile::Map& m : w.maps) {
    nlohmann::ordered_json o;
    o["min_tension_N"] = m.min_tension_N;
    // JSON has no infinity: an unbounded maximum is null.
    o["max_tension_N"] = std::isfinite(m.max_tension_N) ? nlohmann::ordered_json(m.max_tension_N) : nullptr;
    o["inside"] = m.inside;
    o["pose_inside"] = m.pose_inside;
    o["feasible"] = m.feasible;
    o["feasible_fraction"] = m.fraction;
    o["range_defined"] = m.range_defined;
    o["range_mean_deg"] = m.range_mean_deg;
    o["range_median_deg"] = m.range_median_deg;
    o["range_max_deg"] = m.range_max_deg;
    o["range_at_theta_max"] = m.range_at_max;
    o["csv"] = m.csv;
    o["closure_only"] = m.closure_only;
    j["maps"][m.tensions] = o;
  }
  return j.dump(2) + "\n";
}

WorkspaceFile loadWorkspace(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "' (written by `cddr workspace`)");
  std::ostringstream text;
  text << in.rdbuf();
  WorkspaceFile w;
  std::string key;
  try {
    const nlohmann::ordered_json j = nlohmann::ordered_json::parse(text.str());
    auto at = [&](const nlohmann::ordered_json& o, const char* k) -> const nlohmann::ordered_json& {
      key = k;
      return o.at(k);
    };
    w.scenario = at(j, "scenario").get<std::string>();
    w.anchors_m = at(j, "anchors_m").get<std::vector<std::array<double, 2>>>();
    w.platform = at(j, "platform").get<bool>();
    const auto& r = at(j, "request");
    w.force_N = at(r, "force_N").get<double>();
    w.directions = at(r, "directions").get<int>();
    w.grid = at(r, "grid").get<int>();
    w.moment_Nm = at(r, "moment_Nm").get<double>();
    w.wrenches = at(r, "wrenches").get<int>();
    w.theta_deg = at(r, "theta_deg").get<double>();
    w.theta_max_deg = at(r, "theta_max_deg").get<double>();
    w.theta_step_deg = at(r, "theta_step_deg").get<double>();
    w.bisections = at(r, "bisections").get<int>();
    w.static_load = at(j, "static_load").get<std::array<double, 3>>();
    const auto& tau = at(j, "tau_max_Nm");
    w.tau_max_Nm = tau.is_null() ? std::numeric_limits<double>::infinity() : tau.get<double>();
    w.torque_ceilings_N = at(j, "torque_ceilings_N").get<std::vector<double>>();
    w.path_m = at(j, "path_m").get<std::vector<std::array<double, 2>>>();
    for (const auto& [tensions, o] : at(j, "maps").items()) {
      WorkspaceFile::Map m;
      m.tensions = tensions;
      m.min_tension_N = at(o, "min_tension_N").get<double>();
      const auto& max = at(o, "max_tension_N");
      m.max_tension_N = max.is_null() ? std::numeric_limits<double>::infinity() : max.get<double>();
      m.inside = at(o, "inside").get<int>();
      m.pose_inside = at(o, "pose_inside").get<int>();
      m.feasible = at(o, "feasible").get<int>();
      m.fraction = at(o, "feasible_fraction").get<double>();
      m.range_defined = at(o, "range_defined").get<int>();
      m.range_mean_deg = at(o, "range_mean_deg").get<double>();
      m.range_median_deg = at(o, "range_median_deg").get<double>();
      m.range_max_deg = at(o, "range_max_deg").get<double>();
      m.range_at_max = at(o, "range_at_theta_max").get<int>();
      m.csv = at(o, "csv").get<std::string>();
      m.closure_only = at(o, "closure_only").get<bool>();
      w.maps.push_back(m);
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": " + key + ": " + e.what());
  }
  return w;
}

}  // namespace cddr::runfiles
