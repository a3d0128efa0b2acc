// A tiny synthetic run directory for the render tests: scenario.yaml (the
// resolved defaults with a few overrides) and its scene.json, timeseries.csv
// with every column the runner writes, and summary.json. The mass goes once around a circle of
// radius 0.2 m in `duration_s`; cable 2 is slack for t in [0.10, 0.15) s.
// paperCase() gives the paper's setup (1 s circle of radius 0.2165 m, every
// other key at the paper's value), `overrides` change any key after that, and
// `completed = false` writes the failure fields of an unfinished run; the
// preflight* fields go into summary.json as they are, and
// `pre_preflight_summary` writes summary.json without the pre-flight keys,
// as runs from before the pre-flight check have it. `attachments` makes it
// a rigid platform's run: robot.platform in scenario.yaml (with per-axis
// gains) and the orientation columns in timeseries.csv (theta_R =
// 0.1 sin(w t), theta = theta_R - e_theta with e_theta = 0.01 cos(w t), rad).
#pragma once

#include "run_files.hpp"
#include "describe.hpp"
#include "scenario.hpp"

#include <nlohmann/json.hpp>

#include <unistd.h>

#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace cddr::render::test {

struct SyntheticRun {
  int cables = 3;
  double duration_s = 0.5;
  double sample_hz = 1000;
  double fps = 30;
  int width = 128, height = 96;
  bool feedforward = true;
  std::string name = "synthetic";
  double error_scale_m = 0.01;   ///< tracking error amplitude
  double radius_m = 0.2;         ///< trajectory.radius in scenario.yaml
  std::vector<std::string> overrides;   ///< "key.path=value", applied last
  bool completed = true;         ///< false: summary.json says the run failed
  std::string failure_kind = "non_finite";
  std::string failure = "state is not finite at t = 0.1 s";
  double failure_time_s = 0.1;
  std::string preflight;         ///< "", "ok" or "failed"
  std::string preflight_failure;
  double preflight_failed_fraction = 0;
  double preflight_first_failure_s = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::pair<double, double>> preflight_intervals;
  bool pre_preflight_summary = false;
  /// A rigid platform: b_i per cable (platform frame, m); empty = point mass.
  std::vector<std::array<double, 2>> attachments;
  double platform_inertia_kgm2 = 0.01;
};

/// The paper's 3- or 4-cable case of Section 5 (reduced plant, 1 s circle).
inline SyntheticRun paperCase(int cables, bool feedforward, const std::string& name) {
  SyntheticRun p;
  p.cables = cables;
  p.feedforward = feedforward;
  p.name = name;
  p.duration_s = 1.0;
  p.radius_m = 0.2165;
  return p;
}

inline std::string makeRun(const std::filesystem::path& dir, const SyntheticRun& p) {
  namespace fs = std::filesystem;
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<std::string> keys = {
       "name=" + p.name, "robot.cables=" + std::to_string(p.cables),
       "robot.side=" + std::string(p.cables == 3 ? "1.0" : "0.658"),
       "simulation.duration=" + std::to_string(p.duration_s), "simulation.model=reduced",
       "trajectory.period=" + std::to_string(p.duration_s), "trajectory.radius=" + std::to_string(p.radius_m),
       "controller.feedforward=" + std::string(p.feedforward ? "true" : "false"),
       "output.video.fps=" + std::to_string(p.fps), "output.video.width=" + std::to_string(p.width),
       "output.video.height=" + std::to_string(p.height), "output.sample_hz=" + std::to_string(p.sample_hz)};
  const bool platform = !p.attachments.empty();
  if (platform) {
    std::string b;
    for (const auto& a : p.attachments)
      b += (b.empty() ? "[" : ", ") + std::string("[") + std::to_string(a[0]) + ", " + std::to_string(a[1]) + "]";
    keys.insert(keys.end(), {"robot.platform.attachments=" + b + "]",
                             "robot.platform.inertia=" + std::to_string(p.platform_inertia_kgm2),
                             "controller.kp=[2000, 2000, 50]", "controller.kd=[10, 10, 1]"});
  }
  keys.insert(keys.end(), p.overrides.begin(), p.overrides.end());
  const auto model = cddr::scenario::parse("", p.name, keys);
  const auto& sc = model.scenario;
  std::ofstream(dir / runfiles::kScenario) << cddr::scenario::toYaml(sc);
  std::ofstream(dir / runfiles::kScene) << runfiles::sceneJson(cddr::scenario::describe(model));

  const int n = p.cables;
  // Every column of the run-output contract, in its order.
  const bool torque = sc.controller.virtual_input == VirtualInput::Torque;
  const auto columns = runfiles::layout(n, platform);
  std::ofstream csv(dir / runfiles::kTimeSeries);
  const auto names = runfiles::header(n, torque, platform);
  for (size_t c = 0; c < names.size(); ++c) csv << (c ? "," : "") << names[c];
  csv << "\n";
  const int rows = int(std::lround(p.duration_s * p.sample_hz)) + 1;
  csv.precision(10);
  using Col = runfiles::Column;
  using CableCol = runfiles::CableColumn;
  for (int k = 0; k < rows; ++k) {
    const double t = k / p.sample_hz, w = 2 * M_PI / p.duration_s, ph = w * t;
    const double xr = 0.2 * std::cos(ph), yr = 0.2 * std::sin(ph);
    const double ex = p.error_scale_m * std::sin(ph), ey = -p.error_scale_m * std::sin(2 * ph);
    const bool slack2 = t >= 0.10 && t < 0.15;
    auto cableValue = [&](CableCol c, int i) -> double {
      switch (c) {
        case CableCol::TensionCmd: return 5 + 3 * std::sin(ph + i);
        case CableCol::Tension: return i == 2 && slack2 ? -0.5 : 5 + 3 * std::sin(ph + i);
        case CableCol::Torque: return 0.05 * (5 + 3 * std::sin(ph + i));
        case CableCol::Angle: return 0.5 * i * std::sin(ph);
        case CableCol::Rate: return 0.5 * i * w * std::cos(ph);
        case CableCol::Slack: return i == 2 && slack2 ? 1 : 0;
      }
      return 0;
    };
    auto value = [&](Col c) -> double {
      switch (c) {
        case Col::Time: case Col::CtrlTime: return t;
        case Col::X: case Col::XHat: return xr - ex;
        case Col::Y: case Col::YHat: return yr - ey;
        case Col::Vx: case Col::VxR: return -w * yr;
        case Col::Vy: case Col::VyR: return w * xr;
        case Col::XR: case Col::CtrlXR: return xr;
        case Col::YR: case Col::CtrlYR: return yr;
        case Col::Ex: case Col::CtrlEx: return ex;
        case Col::Ey: case Col::CtrlEy: return ey;
        case Col::XRdd: return -w * w * xr;
        case Col::YRdd: return -w * w * yr;
        case Col::FVx: return 10 * std::sin(ph) * (torque ? 0.05 : 1.0);
        case Col::FVy: return 10 * std::cos(ph) * (torque ? 0.05 : 1.0);
        case Col::AllocOk: return 1;
        case Col::Saturated: case Col::AccelShortfall: return 0;
        // A platform's columns (written only for a platform's layout).
        case Col::Theta: case Col::ThetaHat: return 0.1 * std::sin(ph) - 0.01 * std::cos(ph);
        case Col::Thetad: case Col::ThetadR: return 0.1 * w * std::cos(ph);
        case Col::ThetaR: return 0.1 * std::sin(ph);
        case Col::ETheta: case Col::CtrlETheta: return 0.01 * std::cos(ph);
        case Col::FVm: case Col::Moment: return 0.5 * std::sin(2 * ph);
      }
      return 0;
    };
    for (size_t c = 0; c < columns.size(); ++c)
      csv << (c ? "," : "") << (columns[c].per_cable ? cableValue(columns[c].cable_column, columns[c].cable)
                                                       : value(columns[c].column));
    csv << "\n";
  }
  // summary.json through the contract's writer.
  runfiles::Summary sum;
  sum.scenario = p.name;
  sum.plant = "reduced";
  sum.completed = p.completed;
  if (!p.completed) {
    sum.failure = p.failure;
    sum.failure_kind = p.failure_kind;
    sum.failure_time_s = p.failure_time_s;
  }
  sum.end_time_s = p.duration_s;
  sum.peak_error_x_m = sum.peak_error_y_m = p.error_scale_m;
  sum.peak_error_m = 1.3 * p.error_scale_m;
  sum.t_peak_s = 0.6 * p.duration_s;
  sum.rms_error_m = 0.7 * p.error_scale_m;
  sum.final_error_m = 0.0001;
  sum.min_tension_N = -0.5;
  sum.max_tension_N = 8;
  sum.min_torque_Nm = 0.1;
  sum.max_torque_Nm = 0.4;
  sum.slack_events = 1;
  sum.slack_time_s = 0.05;
  sum.wall_time_s = 0.01;
  sum.realtime_factor = 50;
  sum.cable_events = {{0.1, 2, "slack", 0.0}};
  sum.preflight = p.preflight;
  sum.preflight_failure = p.preflight_failure;
  sum.preflight_failed_fraction = p.preflight_failed_fraction;
  sum.preflight_first_failure_s = p.preflight_first_failure_s;
  sum.preflight_intervals = p.preflight_intervals;
  std::string json = runfiles::summaryJson(sum);
  if (p.pre_preflight_summary) {
    auto j = nlohmann::ordered_json::parse(json);
    for (const char* key : {"preflight", "preflight_failure", "preflight_failed_fraction",
                            "preflight_first_failure_s", "preflight_intervals"})
      j.erase(key);
    json = j.dump(2) + "\n";
  }
  std::ofstream(dir / runfiles::kSummary) << json;
  return dir.string();
}

/// The folder of this test process's scratch folders, removed when the
/// process exits: the pid keeps two suites that run at once (two build trees,
/// or ctest -j) out of each other's files.
struct ScratchRoot {
  std::filesystem::path path = std::filesystem::temp_directory_path() /
                               ("cddr_render_test_" + std::to_string(::getpid()));
  ~ScratchRoot() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};
inline const ScratchRoot kScratchRoot;

inline std::filesystem::path scratchDir(const std::string& name) { return kScratchRoot.path / name; }

}  // namespace cddr::render::test
