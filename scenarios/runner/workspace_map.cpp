#include "workspace_map.hpp"

#include "run.hpp"

#include <cddr/workspace.hpp>

#include "workspace_file.hpp"

#include <algorithm>
#include <memory>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace cddr::runner {

namespace {

namespace fs = std::filesystem;

constexpr double kDeg = M_PI / 180.0;

/// Writes `text` to PATH.part and renames it to PATH (no half-written file).
void writeAtomically(const std::string& path, const std::string& text) {
  const std::string part = path + ".part";
  {
    std::ofstream out(part);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + part);
  }
  fs::rename(part, path);
}

/// A finite number in [lo, hi] (lo_open: in (lo, hi]; hi = inf: no upper
/// bound), else a message naming the option and the value.
double checkedOption(const char* option, double value, const char* unit, double lo, bool lo_open, double hi) {
  const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) && value <= hi;
  if (!ok) {
    char buf[200];
    if (std::isinf(hi))
      std::snprintf(buf, sizeof buf, "workspace: %s = %g %s must be finite and %s %g", option, value, unit,
                    lo_open ? ">" : ">=", lo);
    else
      std::snprintf(buf, sizeof buf, "workspace: %s = %g %s must be finite and in %c%g, %g]", option, value, unit,
                    lo_open ? '(' : '[', lo, hi);
    throw std::invalid_argument(buf);
  }
  return value;
}

/// The median of `v` (sorted here), 0 for an empty one.
double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double degOrMinusOne(double rad) { return rad < 0 ? -1.0 : rad / kDeg; }

/// The exact allocator of `limits`, with each cable's tension also bounded
/// by the motor torque limit at rest (tau_max / r_i, eq. 4) when tau_max is
/// finite.
std::shared_ptr<const TensionAllocator> mapAllocator(const Robot& robot, const TensionLimits& limits, double tau_max_Nm) {
  std::shared_ptr<const TensionAllocator> exact = makeExactAllocator(limits);
  if (!std::isfinite(tau_max_Nm)) return exact;
  return withTensionCeilings(exact, torqueTensionCeilings(robot, tau_max_Nm));
}

/// Points drawn over the maps: the reference every 1/kPathSamples of the
/// longer of the run and the path (the whole path, as the loader checks it).
constexpr int kPathSamples = 1000;
std::vector<std::array<double, 2>> samplePath(const scenario::Model& m) {
  const double until = std::max(m.scenario.simulation.duration_s, m.trajectory->duration());
  std::vector<std::array<double, 2>> path;
  for (int k = 0; k <= kPathSamples; ++k) {
    const Vec2 X = m.trajectory->at(until * k / kPathSamples).X;
    path.push_back({X.x(), X.y()});
  }
  return path;
}

/// The torque limit's part of the summary: tau_max and each cable's ceiling.
void recordTorqueLimit(const Robot& robot, double tau_max_Nm, runfiles::WorkspaceFile& w) {
  w.tau_max_Nm = tau_max_Nm;
  if (!std::isfinite(tau_max_Nm)) return;
  const Eigen::VectorXd c = torqueTensionCeilings(robot, tau_max_Nm);
  w.torque_ceilings_N.assign(c.data(), c.data() + c.size());
}

/// One platform map (at theta and the range) with one allocator, written
/// to DIR/workspace_<tensions>.csv.
PlatformMapFigures platformMap(const Robot& robot, const TensionLimits& limits, double tau_max_Nm,
                               const std::string& tensions, const PlatformWorkspaceParams& p, const std::string& dir) {
  const auto allocator = mapAllocator(robot, limits, tau_max_Nm);
  const PlatformWorkspaceGrid g = platformWorkspace(robot, *allocator, p);
  const WorkspaceGrid& at = g.at_theta;
  PlatformMapFigures f;
  f.tensions = tensions;
  f.min_tension_N = limits.min_N;
  f.max_tension_N = limits.max_N;
  f.inside = at.num_inside;
  f.pose_inside = g.num_pose_inside;
  f.feasible = at.num_feasible;
  f.fraction = at.feasibleFraction();
  f.range_defined = g.num_range_defined;
  std::vector<double> ranges_deg;
  for (const OrientationRange& r : g.range)
    if (r.feasible_at_zero) {
      ranges_deg.push_back(r.symmetric_rad() / kDeg);
      if (r.symmetric_rad() >= p.search.theta_max_rad) ++f.range_at_max;
    }
  double sum = 0;
  for (double r : ranges_deg) sum += r;
  f.range_mean_deg = ranges_deg.empty() ? 0.0 : sum / ranges_deg.size();
  f.range_median_deg = median(ranges_deg);
  f.range_max_deg = ranges_deg.empty() ? 0.0 : *std::max_element(ranges_deg.begin(), ranges_deg.end());

  f.csv_path = (fs::path(dir) / ("workspace_" + tensions + ".csv")).string();
  std::ostringstream out;
  out << "x_m,y_m,inside,pose_inside,feasible,wrenches_feasible,range_deg,range_pos_deg,range_neg_deg\n";
  char line[200];
  for (size_t k = 0; k < at.points_m.size(); ++k) {
    const OrientationRange& r = g.range[k];
    std::snprintf(line, sizeof line, "%.10g,%.10g,%d,%d,%d,%d,%.6g,%.6g,%.6g\n", at.points_m[k].x(),
                  at.points_m[k].y(), at.inside[k] ? 1 : 0, g.pose_inside[k] ? 1 : 0, at.feasible[k] ? 1 : 0,
                  at.forces_feasible[k], degOrMinusOne(r.symmetric_rad()), degOrMinusOne(r.positive_rad),
                  degOrMinusOne(r.negative_rad));
    out << line;
  }
  writeAtomically(f.csv_path, out.str());
  return f;
}

/// The summary's scenario, polygon and request (the maps are the caller's).
runfiles::WorkspaceFile summaryOf(const scenario::Scenario& s, const WorkspaceMapResult& r, int grid) {
  runfiles::WorkspaceFile w;
  w.scenario = s.name;
  for (const Vec2& a : s.robot.anchors_m) w.anchors_m.push_back({a.x(), a.y()});
  w.platform = r.platform;
  w.force_N = r.force_N;
  w.directions = r.directions;
  w.grid = grid;
  w.moment_Nm = r.moment_Nm;
  w.theta_deg = r.theta_deg;
  w.theta_max_deg = r.theta_max_deg;
  w.theta_step_deg = r.theta_step_deg;
  w.wrenches = r.wrenches;
  return w;
}

/// The platform maps of a validated request: "bounded" when max_tension is
/// finite, then "unbounded"; DIR/workspace_summary.json.
runfiles::WorkspaceFile writePlatformMaps(const scenario::Scenario& s, const Robot& robot, const WorkspaceRequest& req,
                                          const std::string& dir, WorkspaceMapResult& r) {
  r.platform = true;
  r.force_N = req.force_N;
  r.directions = req.directions;
  r.theta_deg = checkedOption("--theta", req.theta_deg.value_or(0.0), "deg", -180, false, 180);
  r.moment_Nm = checkedOption("--moment", req.moment_Nm.value_or(kDefaultTestMoment_Nm), "N m", 0, false,
                              std::numeric_limits<double>::infinity());
  r.theta_max_deg = checkedOption("--theta-max", req.theta_max_deg.value_or(kDefaultThetaMax_deg), "deg", 0, true, 180);
  // At least 0.01 deg: at most 18000 steps of the search over 180 deg (a
  // step of 1e-9 deg would take hours).
  r.theta_step_deg = checkedOption("--theta-step", req.theta_step_deg.value_or(kDefaultThetaStep_deg), "deg", 0.01,
                                   false, r.theta_max_deg);

  PlatformWorkspaceParams p;
  p.nx = p.ny = req.grid;
  p.wrenches = testWrenches(forceDirections(req.directions, req.force_N), r.moment_Nm);
  p.static_load = staticWrench(robot);  // weight and environment force, always held
  p.theta_rad = r.theta_deg * kDeg;
  p.search.theta_max_rad = r.theta_max_deg * kDeg;
  p.search.step_rad = r.theta_step_deg * kDeg;
  p.search.bisections = kOrientationBisections;
  r.wrenches = static_cast<int>(p.wrenches.size());

  fs::create_directories(dir);
  const TensionLimits box = s.allocator.limits;
  const double inf = std::numeric_limits<double>::infinity(), tau_max = s.controller.tau_max_Nm;
  // "bounded": the scenario's limits, tension and torque; "unbounded": T >= T_min alone.
  if (std::isfinite(box.max_N) || std::isfinite(tau_max)) r.maps.push_back(platformMap(robot, box, tau_max, "bounded", p, dir));
  r.maps.push_back(platformMap(robot, TensionLimits{box.min_N, inf}, inf, "unbounded", p, dir));
  r.inside = r.maps.front().inside;
  r.feasible = r.maps.front().feasible;
  r.fraction = r.maps.front().fraction;
  r.csv_path = r.maps.front().csv_path;

  runfiles::WorkspaceFile w = summaryOf(s, r, req.grid);
  w.static_load = {p.static_load.x(), p.static_load.y(), p.static_load.z()};
  w.bisections = kOrientationBisections;
  recordTorqueLimit(robot, tau_max, w);
  for (const PlatformMapFigures& f : r.maps) {
    runfiles::WorkspaceFile::Map m;
    m.tensions = f.tensions;
    m.min_tension_N = f.min_tension_N;
    m.max_tension_N = f.max_tension_N;
    m.inside = f.inside;
    m.pose_inside = f.pose_inside;
    m.feasible = f.feasible;
    m.fraction = f.fraction;
    m.range_defined = f.range_defined;
    m.range_mean_deg = f.range_mean_deg;
    m.range_median_deg = f.range_median_deg;
    m.range_max_deg = f.range_max_deg;
    m.range_at_max = f.range_at_max;
    m.csv = fs::path(f.csv_path).filename().string();
    m.closure_only = f.tensions == "unbounded";
    w.maps.push_back(m);
  }
  return w;
}

}  // namespace

WorkspaceMapResult writeWorkspaceMap(const scenario::Model& model, const WorkspaceRequest& request,
                                     const std::string& dir) {
  const scenario::Scenario& s = model.scenario;
  if (!(request.force_N > 0) || !std::isfinite(request.force_N))
    throw std::invalid_argument("workspace: --force = " + std::to_string(request.force_N) +
                                " N must be finite and > 0");
  if (request.directions < 1 || request.directions > 360)
    throw std::invalid_argument("workspace: --directions = " + std::to_string(request.directions) +
                                " must be in [1, 360]");
  if (request.grid < 2 || request.grid > 2001)
    throw std::invalid_argument("workspace: --grid = " + std::to_string(request.grid) +
                                " must be in [2, 2001]");
  const Robot& robot = *model.robot;
  WorkspaceMapResult r;
  const std::string summaryPath = (fs::path(dir) / runfiles::kWorkspaceSummary).string();
  if (robot.hasPlatform() && !robot.momentless()) {
    r.written = writePlatformMaps(s, robot, request, dir, r);
    r.written.path_m = samplePath(model);
    r.summary_path = summaryPath;
    writeAtomically(r.summary_path, runfiles::workspaceJson(r.written));
    return r;
  }
  for (const auto& [option, given] :
       {std::pair{"--theta", request.theta_deg.has_value()}, std::pair{"--moment", request.moment_Nm.has_value()},
        std::pair{"--theta-max", request.theta_max_deg.has_value()},
        std::pair{"--theta-step", request.theta_step_deg.has_value()}})
    if (given)
      throw std::invalid_argument(std::string("workspace: ") + option + " applies to a rigid platform, and " +
                                  s.name + "'s cables " +
                                  (robot.hasPlatform() ? "all meet at the platform's centre (no moment)"
                                                       : "meet at a point mass (no robot.platform)"));
  const auto allocator = mapAllocator(robot, s.allocator.limits, s.controller.tau_max_Nm);
  WorkspaceGridParams p;
  p.nx = p.ny = request.grid;
  p.forces_N = forceDirections(request.directions, request.force_N);
  p.static_load_N = staticLoad(robot);  // weight and environment force, always held
  const WorkspaceGrid g = wrenchFeasibleWorkspace(robot, *allocator, p);

  std::filesystem::create_directories(dir);
  r.inside = g.num_inside;
  r.feasible = g.num_feasible;
  r.fraction = g.feasibleFraction();
  r.csv_path = (std::filesystem::path(dir) / "workspace.csv").string();
  const std::string part = r.csv_path + ".part";
  {
    std::ofstream out(part);
    out << "x_m,y_m,inside,feasible,forces_feasible\n";
    char line[128];
    for (size_t k = 0; k < g.points_m.size(); ++k) {
      std::snprintf(line, sizeof line, "%.10g,%.10g,%d,%d,%d\n", g.points_m[k].x(), g.points_m[k].y(),
                    g.inside[k] ? 1 : 0, g.feasible[k] ? 1 : 0, g.forces_feasible[k]);
      out << line;
    }
    if (!out) throw std::runtime_error("cannot write " + part);
  }
  std::filesystem::rename(part, r.csv_path);
  r.force_N = request.force_N;
  r.directions = request.directions;
  r.wrenches = request.directions;
  runfiles::WorkspaceFile w = summaryOf(s, r, request.grid);
  w.static_load = {p.static_load_N.x(), p.static_load_N.y(), 0.0};
  runfiles::WorkspaceFile::Map m;
  m.tensions = "bounded";
  m.min_tension_N = s.allocator.limits.min_N;
  m.max_tension_N = s.allocator.limits.max_N;
  m.inside = m.pose_inside = r.inside;
  m.feasible = r.feasible;
  m.fraction = r.fraction;
  m.csv = fs::path(r.csv_path).filename().string();
  m.closure_only = !std::isfinite(m.max_tension_N) && !std::isfinite(s.controller.tau_max_Nm);
  w.maps.push_back(m);
  recordTorqueLimit(robot, s.controller.tau_max_Nm, w);
  w.path_m = samplePath(model);
  r.written = w;
  r.summary_path = summaryPath;
  writeAtomically(r.summary_path, runfiles::workspaceJson(w));
  return r;
}

}  // namespace cddr::runner
