#include "workspace_map.hpp"

#include "run.hpp"

#include <cddr/workspace.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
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

/// One platform map (at theta and the range) with one allocator, written
/// to DIR/workspace_<tensions>.csv.
PlatformMapFigures platformMap(const Robot& robot, const TensionLimits& limits, const std::string& tensions,
                               const PlatformWorkspaceParams& p, const std::string& dir) {
  const auto allocator = makeExactAllocator(limits);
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

/// The platform maps of a validated request: "bounded" when max_tension is
/// finite, then "unbounded"; DIR/workspace_summary.json.
WorkspaceMapResult writePlatformMaps(const scenario::Scenario& s, const Robot& robot, const WorkspaceRequest& req,
                                     const std::string& dir) {
  WorkspaceMapResult r;
  r.platform = true;
  r.force_N = req.force_N;
  r.directions = req.directions;
  r.theta_deg = checkedOption("--theta", req.theta_deg.value_or(0.0), "deg", -180, false, 180);
  r.moment_Nm = checkedOption("--moment", req.moment_Nm.value_or(kDefaultTestMoment_Nm), "N m", 0, false,
                              std::numeric_limits<double>::infinity());
  r.theta_max_deg = checkedOption("--theta-max", req.theta_max_deg.value_or(kDefaultThetaMax_deg), "deg", 0, true, 180);
  r.theta_step_deg =
      checkedOption("--theta-step", req.theta_step_deg.value_or(kDefaultThetaStep_deg), "deg", 0, true, r.theta_max_deg);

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
  if (std::isfinite(box.max_N)) r.maps.push_back(platformMap(robot, box, "bounded", p, dir));
  r.maps.push_back(platformMap(robot, TensionLimits{box.min_N, std::numeric_limits<double>::infinity()},
                               "unbounded", p, dir));
  r.inside = r.maps.front().inside;
  r.feasible = r.maps.front().feasible;
  r.fraction = r.maps.front().fraction;
  r.csv_path = r.maps.front().csv_path;

  nlohmann::ordered_json j;
  j["scenario"] = s.name;
  j["request"] = {{"force_N", req.force_N},         {"directions", req.directions},
                  {"moment_Nm", r.moment_Nm},       {"wrenches", r.wrenches},
                  {"grid", req.grid},               {"theta_deg", r.theta_deg},
                  {"theta_max_deg", r.theta_max_deg}, {"theta_step_deg", r.theta_step_deg},
                  {"bisections", kOrientationBisections}};
  j["static_load"] = {p.static_load.x(), p.static_load.y(), p.static_load.z()};
  for (const PlatformMapFigures& f : r.maps) {
    nlohmann::ordered_json m;
    m["min_tension_N"] = f.min_tension_N;
    m["max_tension_N"] = std::isfinite(f.max_tension_N) ? nlohmann::ordered_json(f.max_tension_N) : nullptr;
    m["inside"] = f.inside;
    m["pose_inside"] = f.pose_inside;
    m["feasible"] = f.feasible;
    m["feasible_fraction"] = f.fraction;
    m["range_defined"] = f.range_defined;
    m["range_mean_deg"] = f.range_mean_deg;
    m["range_median_deg"] = f.range_median_deg;
    m["range_max_deg"] = f.range_max_deg;
    m["range_at_theta_max"] = f.range_at_max;
    m["csv"] = fs::path(f.csv_path).filename().string();
    j["maps"][f.tensions] = m;
  }
  r.summary_path = (fs::path(dir) / "workspace_summary.json").string();
  writeAtomically(r.summary_path, j.dump(2) + "\n");
  return r;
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
  if (robot.hasPlatform() && !robot.momentless()) return writePlatformMaps(s, robot, request, dir);
  for (const auto& [option, given] :
       {std::pair{"--theta", request.theta_deg.has_value()}, std::pair{"--moment", request.moment_Nm.has_value()},
        std::pair{"--theta-max", request.theta_max_deg.has_value()},
        std::pair{"--theta-step", request.theta_step_deg.has_value()}})
    if (given)
      throw std::invalid_argument(std::string("workspace: ") + option + " applies to a rigid platform, and " +
                                  s.name + "'s cables " +
                                  (robot.hasPlatform() ? "all meet at the platform's centre (no moment)"
                                                       : "meet at a point mass (no robot.platform)"));
  const auto allocator = makeExactAllocator(s.allocator.limits);
  WorkspaceGridParams p;
  p.nx = p.ny = request.grid;
  p.forces_N = forceDirections(request.directions, request.force_N);
  p.static_load_N = staticLoad(robot);  // weight and environment force, always held
  const WorkspaceGrid g = wrenchFeasibleWorkspace(robot, *allocator, p);

  std::filesystem::create_directories(dir);
  WorkspaceMapResult r;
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
  return r;
}

// ------------------------------------------------------------ platform plots

namespace {

/// A string for a gnuplot double-quoted literal (noenhanced text; a
/// newline becomes gnuplot's \n).
std::string gpQuoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

std::string shellQuoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string tensionText(const PlatformMapFigures& f) {
  char buf[96];
  if (std::isfinite(f.max_tension_N)) std::snprintf(buf, sizeof buf, "T in [%g, %g] N", f.min_tension_N, f.max_tension_N);
  else std::snprintf(buf, sizeof buf, "T >= %g N, no upper limit", f.min_tension_N);
  return buf;
}

}  // namespace

std::vector<std::string> writePlatformWorkspacePlots(const scenario::Scenario& s, const WorkspaceMapResult& r,
                                                     const std::string& dir) {
  if (!r.platform) throw std::invalid_argument("workspace plots: not a platform's maps");
  std::ostringstream polygon;  // the base polygon, closed
  const auto& anchors = s.robot.anchors_m;
  for (const auto& a : anchors) polygon << a[0] << "," << a[1] << "\n";
  if (!anchors.empty()) polygon << anchors.front()[0] << "," << anchors.front()[1] << "\n";
  std::vector<std::string> pngs;
  std::ostringstream g;
  g << "# generated by cddr workspace: a platform's wrench-feasible maps\n"
    << "set terminal pngcairo size 860,600 font 'DejaVu Sans,11' background rgb '#ffffff'\n"
    << "set datafile separator ','\nset size ratio -1\nset key below\n"
    << "set xlabel 'x (m)'\nset ylabel 'y (m)'\n"
    << "$polygon << EOD\n" << polygon.str() << "EOD\n";
  for (const PlatformMapFigures& f : r.maps) {
    const std::string csv = fs::path(f.csv_path).filename().string();
    const std::string map_png = "workspace_" + f.tensions + ".png";
    const std::string range_png = "orientation_range_" + f.tensions + ".png";
    char head[400];
    std::snprintf(head, sizeof head, "%s, %s (%s)\n%g N in %d directions, each with M = +-%g N m", s.name.c_str(),
                  f.tensions.c_str(), tensionText(f).c_str(), r.force_N, r.directions, r.moment_Nm);
    char line2[200];
    std::snprintf(line2, sizeof line2, "theta = %g deg: %.1f %% of the inside points feasible", r.theta_deg,
                  100 * f.fraction);
    // Classes: 0 X outside, 1 the platform leaves the frame, 2 some wrench
    // infeasible, 3 every wrench feasible (inside + pose_inside + feasible).
    g << "set output '" << map_png << "'\n"
      << "set title " << gpQuoted(std::string(head) + "\n" + line2) << " noenhanced\n"
      << "unset colorbox\nset palette defined (0 '#ffffff', 1 '#b0b0b0', 2 '#e4572e', 3 '#4caf50')\n"
      << "set cbrange [0:3]\n"
      << "plot '" << csv << "' skip 1 using 1:2:($3 + $4 + $5) with image notitle, \\\n"
      << "  NaN with boxes fs solid lc rgb '#4caf50' title 'every wrench feasible', \\\n"
      << "  NaN with boxes fs solid lc rgb '#e4572e' title 'some wrench infeasible', \\\n"
      << "  NaN with boxes fs solid lc rgb '#b0b0b0' title 'platform outside the frame', \\\n"
      << "  $polygon using 1:2 with linespoints lw 2 pt 7 lc rgb '#333333' title 'base polygon (anchors)'\n";
    char line3[200];
    std::snprintf(line3, sizeof line3, "orientation range |theta| (deg): mean %.1f, median %.1f over %d points",
                  f.range_mean_deg, f.range_median_deg, f.range_defined);
    g << "set output '" << range_png << "'\n"
      << "set title " << gpQuoted(std::string(head) + "\n" + line3) << " noenhanced\n"
      << "set colorbox\nset cblabel 'largest |theta| with [-|theta|, |theta|] feasible (deg)'\n"
      << "set palette defined (0 '#440154', 0.25 '#3b528b', 0.5 '#21918c', 0.75 '#5ec962', 1 '#fde725')\n"
      // The colour bar up to the largest range, in whole degrees (so a map
      // of 3-degree ranges is not one dark colour on a 90-degree scale).
      << "set cbrange [0:" << std::min(r.theta_max_deg, std::max(1.0, std::ceil(f.range_max_deg))) << "]\n"
      << "plot '" << csv << "' skip 1 using 1:2:($7 < 0 ? NaN : $7) with image notitle, \\\n"
      << "  $polygon using 1:2 with linespoints lw 2 pt 7 lc rgb '#333333' title 'base polygon (anchors); "
      << "white: infeasible at theta = 0'\n"
      << "unset cblabel\n";
    pngs.push_back((fs::path(dir) / map_png).string());
    pngs.push_back((fs::path(dir) / range_png).string());
  }
  const std::string script = "workspace_platform.gp";
  writeAtomically((fs::path(dir) / script).string(), g.str());
  const std::string cmd =
      "cd " + shellQuoted(dir) + " && gnuplot " + script + " > /dev/null 2> workspace_gnuplot.log";
  const int rc = std::system(cmd.c_str());
  const fs::path log = fs::path(dir) / "workspace_gnuplot.log";
  std::ifstream in(log);
  std::stringstream err;
  err << in.rdbuf();
  in.close();
  if (rc != 0)
    throw std::runtime_error("gnuplot failed on " + (fs::path(dir) / script).string() + " (exit " +
                             std::to_string(rc) + "; Debian package gnuplot-nox): " + err.str());
  std::error_code ec;
  fs::remove(log, ec);
  for (const std::string& png : pngs)
    if (!fs::is_regular_file(png) || fs::file_size(png) == 0)
      throw std::runtime_error("workspace plots: gnuplot wrote no " + png);
  return pngs;
}

}  // namespace cddr::runner
