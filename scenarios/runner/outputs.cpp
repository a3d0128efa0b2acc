// timeseries.csv, summary.json and the resolved scenario, each written under
// a temporary name and renamed when complete (no half-written outputs).
#include "run.hpp"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace cddr::runner {
namespace {

namespace fs = std::filesystem;

void writeAtomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".part";
  {
    std::ofstream os(tmp, std::ios::binary);
    if (!os) throw std::runtime_error("cannot write " + tmp.string());
    os << text;
    if (!os.flush()) throw std::runtime_error("write failed: " + tmp.string());
  }
  fs::rename(tmp, path);
}

// %.10g keeps the files byte-identical across runs and readable.
void put(std::string& line, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, ",%.10g", v);
  line += buf;
}


}  // namespace

std::string summaryJson(const RunOutput& run) {
  const Summary& s = run.summary;
  nlohmann::ordered_json j;
  j["scenario"] = run.scenario.name;
  j["plant"] = run.scenario.simulation.model;
  j["completed"] = s.completed;
  if (!s.completed) {
    j["failure"] = s.failure;
    j["failure_kind"] = s.failure_kind;
    j["failure_time_s"] = s.failure_time_s;
  }
  j["duration_s"] = run.result.samples.empty() ? 0.0 : run.result.samples.back().t_s;
  j["peak_error_x_m"] = s.peak_error_x_m;
  j["peak_error_y_m"] = s.peak_error_y_m;
  j["peak_error_m"] = s.peak_error_m;
  j["t_peak_s"] = s.t_peak_s;
  j["rms_error_m"] = s.rms_error_m;
  j["final_error_m"] = s.final_error_m;
  j["min_tension_N"] = s.min_tension_N;
  j["max_tension_N"] = s.max_tension_N;
  j["min_cmd_tension_N"] = s.min_cmd_tension_N;
  j["max_cmd_tension_N"] = s.max_cmd_tension_N;
  j["min_torque_Nm"] = s.min_torque_Nm;
  j["max_torque_Nm"] = s.max_torque_Nm;
  j["slack_events"] = s.slack_events;
  j["slack_time_s"] = s.slack_time_s;
  j["allocator_failures"] = s.allocator_failures;
  j["saturated_samples"] = s.saturated_samples;
  j["limited_samples"] = s.limited_samples;
  j["max_acceleration_shortfall_mps2"] = s.max_acceleration_shortfall_mps2;
  j["control_evaluations"] = s.control_evaluations;
  auto& events = j["cable_events"] = nlohmann::ordered_json::array();
  for (const CableEvent& e : run.result.events) {
    nlohmann::ordered_json ev;
    ev["t_s"] = e.t_s;
    ev["cable"] = e.cable + 1;
    ev["kind"] = e.kind == CableEventKind::Slack ? "slack" : "taut";
    if (e.kind == CableEventKind::Taut) ev["impact_speed_mps"] = e.impact_speed_mps;
    events.push_back(ev);
  }
  // Wall-time fields last: everything above is deterministic.
  j["wall_time_s"] = s.wall_time_s;
  j["realtime_factor"] = s.realtime_factor;
  return j.dump(2) + "\n";
}

std::vector<std::string> writeOutputs(const std::string& dirName, const RunOutput& run) {
  const fs::path dir(dirName);
  fs::create_directories(dir);
  const auto& samples = run.result.samples;
  const int n = samples.empty() ? 0 : static_cast<int>(samples.front().tension_N.size());
  const bool torque = run.scenario.controller.virtual_input == "torque";
  const char* fvUnit = torque ? "Nm" : "N";

  std::string csv;
  csv.reserve(samples.size() * (40 + 12 * 7 * n));
  csv += "t_s,x_m,y_m,xr_m,yr_m,ex_m,ey_m,xrdd_mps2,yrdd_mps2";
  csv += std::string(",fvx_") + fvUnit + ",fvy_" + fvUnit;
  auto cols = [&](const char* stem, const char* unit) {
    for (int i = 1; i <= n; ++i) csv += "," + std::string(stem) + std::to_string(i) + "_" + unit;
  };
  cols("tcmd", "N");
  cols("t", "N");
  cols("tau", "Nm");
  cols("beta", "rad");
  cols("betad", "radps");
  for (int i = 1; i <= n; ++i) csv += ",slack" + std::to_string(i);
  // saturated: a motor torque at a limit; accel_shortfall: dynamic allocation
  // at its limits, |delivered - commanded acceleration|.
  csv += ",alloc_ok,saturated,accel_shortfall_mps2\n";
  for (const PlantSample& row : samples) {
    std::string line;
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", row.t_s);
    line += buf;
    const Reference& ref = row.ref;
    for (double v : {row.X.x(), row.X.y(), ref.X.x(), ref.X.y(), ref.X.x() - row.X.x(), ref.X.y() - row.X.y(),
                     ref.Xdd.x(), ref.Xdd.y(), row.control.F_V.x(), row.control.F_V.y()})
      put(line, v);
    for (int i = 0; i < n; ++i) put(line, row.control.tension_cmd_N[i]);
    for (int i = 0; i < n; ++i) put(line, row.tension_N[i]);
    for (int i = 0; i < n; ++i) put(line, row.control.tau_Nm[i]);
    for (int i = 0; i < n; ++i) put(line, row.beta_rad[i]);
    for (int i = 0; i < n; ++i) put(line, row.betad_radps[i]);
    for (int i = 0; i < n; ++i) line += row.slack[i] ? ",1" : ",0";
    line += row.control.status == AllocationStatus::Optimal ? ",1" : ",0";
    line += row.control.saturated ? ",1" : ",0";
    put(line, row.control.acceleration_shortfall_mps2);
    line += "\n";
    csv += line;
  }
  std::vector<std::string> written;
  const fs::path ts = dir / "timeseries.csv", sj = dir / "summary.json", sc = dir / "scenario.yaml";
  writeAtomically(ts, csv);
  writeAtomically(sj, summaryJson(run));
  writeAtomically(sc, scenario::toYaml(run.scenario));
  return {ts.string(), sj.string(), sc.string()};
}

}  // namespace cddr::runner
