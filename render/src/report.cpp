// HTML reports: one per run (DIR/report.html) and a comparison page across
// runs (OUT/index.html) that sets the paper's Section 5 statements beside
// what the runs show. Self-contained: inline CSS, no scripts, no web fonts.
#include "cddr/render/report.hpp"

#include "cddr/render/plots.hpp"
#include "cddr/render/timeseries.hpp"

#include "paper.hpp"
#include "run_files.hpp"
#include "scene_file.hpp"

#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

namespace fs = std::filesystem;

namespace cddr::render {
namespace {

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '&': o += "&amp;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

std::string num(double v, const char* f = "%.4g") {
  if (!std::isfinite(v)) return std::isnan(v) ? "n/a" : (v > 0 ? "&infin;" : "&minus;&infin;");
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

const char* kCss = R"(
body{font-family:"DejaVu Sans",Helvetica,Arial,sans-serif;margin:0;color:#222;background:#fafaf7;line-height:1.45}
main{max-width:1200px;margin:0 auto;padding:24px 32px 64px}
h1{font-size:1.7em;margin:.2em 0 .1em}h2{font-size:1.25em;margin-top:2em;border-bottom:1px solid #ccc;padding-bottom:4px}
h3{font-size:1.05em;margin:1.2em 0 .4em}
p.sub{color:#555;margin-top:0}
table{border-collapse:collapse;margin:.5em 0 1em;font-size:.92em;background:#fff}
th,td{border:1px solid #d4d4d0;padding:4px 10px;text-align:left;vertical-align:top}
th{background:#efefea;font-weight:600}td.n{text-align:right;font-variant-numeric:tabular-nums}
.grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(520px,1fr));gap:18px}
.cmp{display:grid;gap:14px}
figure{margin:0;background:#fff;border:1px solid #ddd;padding:8px}
figure img{width:100%;height:auto;display:block}figcaption{font-size:.85em;color:#555;margin-top:4px}
video{max-width:100%;border:1px solid #ccc;background:#000}
.ok{color:#1a7f37;font-weight:600}.bad{color:#b42318;font-weight:600}.na{color:#777}
pre{background:#fff;border:1px solid #ddd;padding:10px;overflow-x:auto;font-size:.85em}
details summary{cursor:pointer;color:#345}
td.fail,th.fail{background:#fdf0ee}figure.fail{border-color:#e8a39b}
)";

std::string pageStart(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" + esc(title) +
         "</title>\n<style>" + kCss + "</style></head>\n<body><main>\n";
}
const char* kPageEnd = "</main></body></html>\n";

void row(std::ostringstream& h, const std::string& k, const std::string& v, const std::string& unit = "") {
  h << "<tr><th>" << k << "</th><td>" << v << (unit.empty() ? "" : " " + unit) << "</td></tr>\n";
}

/// Escaped text with the paper's one-letter subscripts set as such: K_P,
/// θ_R, b_i (a letter, `_`, a letter, alone), and nothing else (file names
/// keep their underscores).
std::string withSubscripts(const std::string& text) {
  static const std::regex sub("(^|[^A-Za-z0-9_])([A-Za-z]|\xCE\xB8)_([A-Za-z])(?![A-Za-z0-9_])");
  return std::regex_replace(esc(text), sub, "$1$2<sub>$3</sub>");
}

/// The run's parameters as the run described them (scene.json).
std::string parametersTable(const runfiles::SceneFile& s) {
  std::ostringstream h;
  h << "<table>\n";
  for (const auto& p : s.parameters) row(h, withSubscripts(p.label), withSubscripts(p.value), esc(p.unit));
  h << "</table>\n";
  return h.str();
}

/// A row of the summary table: a number of summary.json (by its key in the
/// run-output contract), shown scaled.
struct SummaryRow {
  std::string label, unit, key;
  double scale;
  const char* fmt;
};
const SummaryRow kSummaryRows[] = {
    {"peak |e<sub>x</sub>|", "mm", "peak_error_x_m", 1000, "%.2f"},
    {"peak |e<sub>y</sub>|", "mm", "peak_error_y_m", 1000, "%.2f"},
    {"peak |e|", "mm", "peak_error_m", 1000, "%.2f"},
    {"time of peak |e|", "s", "t_peak_s", 1, "%.3f"},
    {"rms |e|", "mm", "rms_error_m", 1000, "%.2f"},
    {"final |e|", "mm", "final_error_m", 1000, "%.2f"},
    {"min tension", "N", "min_tension_N", 1, "%.2f"},
    {"max tension", "N", "max_tension_N", 1, "%.2f"},
    {"min torque", "N m", "min_torque_Nm", 1, "%.3f"},
    {"max torque", "N m", "max_torque_Nm", 1, "%.3f"},
    {"slack events", "", "slack_events", 1, "%.0f"},
    {"slack time (all cables)", "ms", "slack_time_s", 1000, "%.1f"},
    {"time outside the frame", "ms", "outside_time_s", 1000, "%.1f"},
    {"allocator failures", "", "allocator_failures", 1, "%.0f"},
    {"wall time", "s", "wall_time_s", 1, "%.3f"},
    {"real-time factor", "&times;", "realtime_factor", 1, "%.1f"},
};

std::string scaled(const RunSummary& s, const SummaryRow& r) {
  const double v = runfiles::summaryNumber(r.key).value(s);
  return std::isfinite(v) ? num(v * r.scale, r.fmt) : num(v);
}

/// The pre-flight check's result (summary.json's preflight fields) as a
/// paragraph of the summary section; `plotted`: the plots (which shade the
/// failing stretches) are there.
std::string preflightParagraph(const RunSummary& s, bool plotted) {
  std::ostringstream h;
  if (s.preflight == "failed") {
    h << "<p class=\"preflight\"><span class=\"bad\">Pre-flight check failed:</span> "
      << esc(s.preflight_failure.empty() ? std::string("summary.json gives no failure text") : s.preflight_failure)
      << ". Failing fraction: " << num(100 * s.preflight_failed_fraction, "%.3g")
      << "&nbsp;% of the 1&nbsp;ms reference samples fail a condition";
    if (std::isfinite(s.preflight_first_failure_s))
      h << ", the first at t = " << num(s.preflight_first_failure_s, "%.3f") << "&nbsp;s";
    h << ".";
    if (!s.preflight_intervals.empty() && plotted)
      h << " The " << s.preflight_intervals.size() << " failing stretch"
        << (s.preflight_intervals.size() == 1 ? " is" : "es are") << " shaded grey in the plots over time.";
    h << "</p>\n";
  } else if (s.preflight == "ok") {
    h << "<p class=\"preflight\"><span class=\"ok\">Pre-flight check passed:</span> every 1&nbsp;ms sample of the "
         "reference is inside the frame, within the tension limits and within any torque limits.</p>\n";
  } else if (s.preflight.empty()) {
    h << "<p class=\"preflight na\">Pre-flight check: not run (summary.json has no pre-flight result).</p>\n";
  } else {
    h << "<p class=\"preflight\">Pre-flight check: " << esc(s.preflight) << "</p>\n";
  }
  return h.str();
}

struct Run {
  std::string dir, label;
  runfiles::SceneFile sc;   ///< scene.json: what the run says of its model
  RunSummary sum;
  TimeSeries ts;
  bool has_ts = true;            ///< false: an incomplete run whose timeseries.csv cannot be read
  std::string ts_error;          ///< why, when !has_ts
  std::string failure;           ///< summary.json's failure_kind and failure, when !sum.completed
  int cables() const { return static_cast<int>(sc.anchors_m.size()); }
  bool ff() const { return sc.feedforward; }
  std::string plant() const { return sum.plant.empty() ? sc.plant : sum.plant; }
  bool torqueReading() const { return sc.torque_reading; }
  double peak_m() const { return std::max(sum.peak_error_x_m, sum.peak_error_y_m); }
};

/// summary.json's failure_kind and failure as one line. Empty for a
/// completed run.
std::string failureText(const RunSummary& sum) {
  if (sum.completed) return "";
  // The runner's failure texts say when (failure_time_s), so that is not repeated.
  return (sum.failure_kind.empty() ? std::string("failed") : sum.failure_kind) + ": " +
         (sum.failure.empty() ? std::string("summary.json gives no failure text") : sum.failure);
}

/// The run folder's three files. With `allow_partial`, a run that did not
/// complete is kept even when its time series cannot be read (too few rows).
Run loadRun(const std::string& dir, bool allow_partial = false) {
  const fs::path d(dir);
  for (const std::string& f : {runfiles::kScene, runfiles::kTimeSeries, runfiles::kSummary})
    if (!fs::exists(d / f)) throw std::runtime_error("missing '" + (d / f).string() + "' (written by `cddr run`)");
  Run r;
  r.dir = dir;
  r.sc = runfiles::loadScene((d / runfiles::kScene).string());
  r.sum = loadSummary((d / runfiles::kSummary).string());
  r.failure = failureText(r.sum);
  try {
    r.ts = TimeSeries::load((d / runfiles::kTimeSeries).string());
  } catch (const std::runtime_error& e) {
    if (!allow_partial || r.sum.completed) throw;
    r.has_ts = false;
    r.ts_error = e.what();
  }
  r.label = r.sc.name + " (" + r.plant() + ")";
  return r;
}

std::string rel(const fs::path& target, const fs::path& base) {
  std::error_code ec;
  fs::path r = fs::relative(fs::absolute(target), fs::absolute(base), ec);
  return ec ? target.generic_string() : r.generic_string();
}

}  // namespace

std::string writeRunReport(const std::string& run_dir) {
  const Run r = loadRun(run_dir);
  const fs::path d(run_dir);
  std::ostringstream h;
  h << pageStart(r.sc.name + " - cddr run report");
  const bool platform = !r.sc.attachments_m.empty();
  h << "<h1>" << esc(r.sc.name) << "</h1>\n<p class=\"sub\">" << esc(r.sc.description) << "<br>plant: <b>"
    << esc(r.plant()) << "</b>; " << r.cables() << " cables" << (platform ? " on a rigid platform" : "")
    << "; feedforward " << (r.ff() ? "on" : "off")
    << (r.sum.completed ? "" : "; <span class=\"bad\">run did not complete</span>") << "</p>\n";

  if (fs::exists(d / runfiles::kVideo))
    h << "<h2>Animation</h2>\n<video src=\"video.mp4\" controls loop preload=\"metadata\" width=\""
      << r.sc.video.width << "\"></video>\n<p class=\"sub\">Cables coloured by tension (grey dashed = slack); "
      << "red mark = pulley angle &beta;<sub>i</sub>; orange ring = reference X<sub>R</sub>(t)"
      << (platform ? "; the platform drawn at its pose with the cables at its attachment points P<sub>i</sub> (dots) and "
                     "its x axis (dark arrow, &theta;), the reference pose (X<sub>R</sub>, &theta;<sub>R</sub>) as a "
                     "faint dashed outline"
                   : "")
      << ".</p>\n";

  h << "<h2>Summary</h2>\n<table>\n";
  for (const auto& sr : kSummaryRows)
    h << "<tr><th>" << sr.label << "</th><td class=\"n\">" << scaled(r.sum, sr) << "</td><td>" << sr.unit << "</td></tr>\n";
  h << "</table>\n" << preflightParagraph(r.sum, fs::exists(d / runfiles::kPlots / "tracking_error.png"));

  struct P { const char* file; const char* caption; };
  const P plots[] = {{"tracking_error.png", "Tracking error e = X<sub>R</sub> &minus; X (Figs. 8&ndash;11a)"},
                     {"cable_tensions.png", "Cable tensions, actual and commanded (Figs. 9c, 11c)"},
                     {"motor_torques.png", "Actuator torques (Figs. 9d, 11d)"},
                     {"virtual_force.png", "Virtual Cartesian force F<sub>V</sub> (Figs. 9b, 11b)"},
                     {"reference_position.png", "Reference position (Fig. 7a)"},
                     {"reference_acceleration.png", "Reference acceleration (Fig. 7b)"},
                     {"path.png", "Path in the plane (Figs. 5, 6)"},
                     {"reference_limits.png", "Reference speed, acceleration and jerk (finite difference between "
                                              "rows) against the trajectory's limits"},
                     {"orientation.png", "Platform orientation &theta; and its reference &theta;<sub>R</sub>"},
                     {"orientation_error.png", "Orientation error e<sub>&theta;</sub> = &theta;<sub>R</sub> &minus; &theta;"},
                     {"moment.png", "Moment row of the virtual wrench F<sub>V</sub> and the moment asked of the "
                                    "allocator"}};
  bool any = false;
  for (const auto& p : plots)
    if (fs::exists(d / runfiles::kPlots / p.file)) {
      if (!any) h << "<h2>Plots</h2>\n<div class=\"grid\">\n";
      any = true;
      h << "<figure><img src=\"plots/" << p.file << "\" alt=\"" << p.file << "\"><figcaption>" << p.caption
        << "</figcaption></figure>\n";
    }
  if (any) h << "</div>\n";

  h << "<h2>Parameters</h2>\n" << parametersTable(r.sc);
  {
    std::ifstream yaml(d / runfiles::kScenario, std::ios::binary);
    std::ostringstream text;
    text << yaml.rdbuf();
    h << "<details><summary>resolved scenario.yaml</summary><pre>" << esc(text.str()) << "</pre></details>\n";
  }

  h << "<h2>Cable events</h2>\n";
  if (r.sum.cable_events.empty()) h << "<p>None: every cable stayed taut.</p>\n";
  else {
    h << "<table><tr><th>t (s)</th><th>cable</th><th>kind</th><th>impact speed (m/s)</th></tr>\n";
    const std::size_t shown = std::min<std::size_t>(r.sum.cable_events.size(), 200);
    for (std::size_t i = 0; i < shown; ++i) {
      const auto& e = r.sum.cable_events[i];
      h << "<tr><td class=\"n\">" << num(e.t_s, "%.4f") << "</td><td class=\"n\">" << e.cable << "</td><td>"
        << esc(e.kind) << "</td><td class=\"n\">" << num(e.impact_speed_mps, "%.4f") << "</td></tr>\n";
    }
    h << "</table>\n";
    if (shown < r.sum.cable_events.size())
      h << "<p>&hellip; and " << r.sum.cable_events.size() - shown << " more (see summary.json).</p>\n";
  }
  h << "<p class=\"sub\">Files: <a href=\"timeseries.csv\">timeseries.csv</a>, <a href=\"summary.json\">summary.json</a>, "
    << "<a href=\"scenario.yaml\">scenario.yaml</a>" << (any ? ", <a href=\"plots/plots.gp\">plots/plots.gp</a>" : "")
    << ".</p>\n" << kPageEnd;

  const std::string out = (d / runfiles::kReport).string();
  std::ofstream f(out);
  if (!f) throw std::runtime_error("cannot write '" + out + "'");
  f << h.str();
  return out;
}

namespace {

using PaperCase = runfiles::SceneFile::PaperCase;

/// The paper-case cell: its name, or why not (the first three reasons).
std::string paperCaseCell(const PaperCase& pc) {
  if (pc.is) return "<td class=\"ok\">yes: " + esc(pc.name) + "</td>";
  std::string h = "<td>no: ";
  const std::size_t shown = std::min<std::size_t>(pc.mismatches.size(), 3);
  for (std::size_t i = 0; i < shown; ++i) h += (i ? "; " : "") + esc(pc.mismatches[i]);
  if (shown < pc.mismatches.size()) h += "; and " + std::to_string(pc.mismatches.size() - shown) + " more";
  return h + "</td>";
}

// ---------------------------------------------------------------------------
// The scenario keys that differ between runs, from scenario.yaml read with
// yaml-cpp: maps are walked into key paths ("robot.pulley.radius"); a scalar,
// a null or a sequence (gravity, anchors) is one value.

/// Two numbers are the same parameter when within this relative distance
/// (scenario.yaml writes the shortest text that reads back exactly, so equal
/// values are equal; this only forgives hand-written rounding).
constexpr double kSameValueRelTol = 1e-9;

using KeyValues = std::vector<std::pair<std::string, YAML::Node>>;

void flatten(const YAML::Node& n, const std::string& path, KeyValues& out, int depth, const std::string& file) {
  // A resolved scenario is 3 levels deep with about 50 keys; aliases could
  // make a hand-edited file a huge tree, so stop well above that.
  if (depth > 16 || out.size() > 10000)
    throw std::runtime_error(file + ": too deeply nested or too many keys to compare");
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string k = it->first.IsScalar() ? it->first.Scalar() : "?";
      flatten(it->second, path.empty() ? k : path + "." + k, out, depth + 1, file);
    }
  } else if (!path.empty()) {
    out.emplace_back(path, n);
  }
}

KeyValues scenarioKeys(const std::string& run_dir) {
  const std::string file = (fs::path(run_dir) / runfiles::kScenario).string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(file + ": " + e.what());
  }
  KeyValues out;
  flatten(root, "", out, 0, file);
  return out;
}

bool sameNumber(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  if (a == b) return true;   // also the infinities
  return std::abs(a - b) <= kSameValueRelTol * std::max(std::abs(a), std::abs(b));
}

bool sameValue(const YAML::Node& a, const YAML::Node& b) {
  if (a.Type() != b.Type()) return false;
  switch (a.Type()) {
    case YAML::NodeType::Scalar: {
      double x, y;
      if (YAML::convert<double>::decode(a, x) && YAML::convert<double>::decode(b, y)) return sameNumber(x, y);
      return a.Scalar() == b.Scalar();
    }
    case YAML::NodeType::Sequence:
      if (a.size() != b.size()) return false;
      for (std::size_t i = 0; i < a.size(); ++i)
        if (!sameValue(a[i], b[i])) return false;
      return true;
    case YAML::NodeType::Map: {
      if (a.size() != b.size()) return false;
      for (auto it = a.begin(); it != a.end(); ++it) {
        const YAML::Node other = b[it->first.Scalar()];
        if (!other || !sameValue(it->second, other)) return false;
      }
      return true;
    }
    default:
      return true;   // null, undefined
  }
}

std::string yamlText(const YAML::Node& n) {
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

struct ParamDiff {
  std::vector<std::string> keys;                 ///< differing key paths, in document order
  std::vector<std::vector<std::string>> values;  ///< [key][run]: YAML text, or "" if absent
  std::size_t identical = 0;                     ///< keys with one value in every run
};

ParamDiff differingKeys(const std::vector<KeyValues>& runs) {
  std::vector<std::string> order;
  std::set<std::string> seen;
  std::vector<std::map<std::string, YAML::Node>> byKey(runs.size());
  for (std::size_t r = 0; r < runs.size(); ++r)
    for (const auto& [k, v] : runs[r]) {
      byKey[r][k] = v;
      if (seen.insert(k).second) order.push_back(k);
    }
  ParamDiff d;
  for (const auto& k : order) {
    bool same = true;
    for (std::size_t r = 0; r < runs.size() && same; ++r) {
      const auto a = byKey[0].find(k), b = byKey[r].find(k);
      same = a != byKey[0].end() && b != byKey[r].end() && sameValue(a->second, b->second);
    }
    if (same) {
      ++d.identical;
      continue;
    }
    d.keys.push_back(k);
    std::vector<std::string> row;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const auto it = byKey[r].find(k);
      row.push_back(it == byKey[r].end() ? "" : yamlText(it->second));
    }
    d.values.push_back(row);
  }
  return d;
}

// ---------------------------------------------------------------------------

struct Verdict {
  std::string measured;
  int state;   // 1 agrees, 0 differs, -1 not tested
  void add(const std::string& line, bool ok) {
    measured += line + "<br>";
    state = state == -1 ? ok : (state && ok);
  }
};

std::string verdictCell(int state) {
  return state == 1 ? "<td class=\"ok\">agrees</td>" : state == 0 ? "<td class=\"bad\">differs</td>"
                                                                   : "<td class=\"na\">not tested</td>";
}

/// A run's column header: its label (linked to its report), flagged with the
/// failure text when it did not complete.
std::string runHeader(const Run& r, const fs::path& out) {
  const fs::path rep = fs::path(r.dir) / runfiles::kReport;
  std::string h = r.sum.completed ? "<th>" : "<th class=\"fail\">";
  h += fs::exists(rep) ? "<a href=\"" + esc(rel(rep, out)) + "\">" + esc(r.label) + "</a>" : esc(r.label);
  if (!r.sum.completed) h += "<br><span class=\"bad\">did not complete</span> &mdash; " + esc(r.failure);
  return h + "</th>";
}

}  // namespace

std::vector<std::string> writeComparisonReport(const std::string& out_dir, const std::vector<std::string>& run_dirs) {
  if (run_dirs.empty()) throw std::runtime_error("comparison report: no run directories given");
  fs::create_directories(fs::path(out_dir) / "plots");
  std::vector<std::string> files;
  std::vector<Run> runs;
  for (const auto& d : run_dirs) runs.push_back(loadRun(d, /*allow_partial=*/true));
  // Unique labels (two runs of the same scenario and plant: add the folder).
  std::map<std::string, int> count;
  for (const auto& r : runs) ++count[r.label];
  for (auto& r : runs)
    if (count[r.label] > 1) r.label += " [" + fs::path(r.dir).filename().string() + "]";
  // Runs that did not complete carry the flag into every legend and caption.
  for (auto& r : runs)
    if (!r.sum.completed) r.label += " [incomplete]";
  std::vector<PaperCase> cases;
  std::vector<KeyValues> keys;
  for (const auto& r : runs) {
    cases.push_back(r.sc.paper);
    keys.push_back(scenarioKeys(r.dir));
  }
  // The paper's statements are checked on the completed paper-case runs only.
  std::vector<const Run*> paper, paper_incomplete;
  for (std::size_t i = 0; i < runs.size(); ++i)
    if (cases[i].is) (runs[i].sum.completed ? paper : paper_incomplete).push_back(&runs[i]);
  const bool any_paper = !paper.empty() || !paper_incomplete.empty();

  // Each run's own plots, if missing.
  for (const auto& r : runs)
    if (r.has_ts && !fs::exists(fs::path(r.dir) / runfiles::kPlots / "tracking_error.png"))
      for (auto& f : writeRunPlots((fs::path(r.dir) / runfiles::kPlots).string(), r.sc, r.ts, &r.sum)) files.push_back(f);

  // Overlay plots of the error (Figs. 8-11a) and of the sign checks.
  std::vector<OverlayRun> ov;
  for (const auto& r : runs)
    if (r.has_ts) ov.push_back({r.label, &r.ts});
  struct O { const char* file; OverlayQuantity q; const char* title; const char* plain_title; };
  const O overlays[] = {
      {"error_x.png", OverlayQuantity::ErrorX_mm, "Tracking error e_x across runs (Figs. 8-11a, solid)", "Tracking error e_x across runs"},
      {"error_y.png", OverlayQuantity::ErrorY_mm, "Tracking error e_y across runs (Figs. 8-11a, dash)", "Tracking error e_y across runs"},
      {"error_norm.png", OverlayQuantity::ErrorNorm_mm, "Tracking error magnitude |e| across runs", "Tracking error magnitude |e| across runs"},
      {"min_tension.png", OverlayQuantity::MinTension_N, "Smallest cable tension across runs (Figs. 9c, 11c)", "Smallest cable tension across runs"},
      {"min_torque.png", OverlayQuantity::MinTorque_Nm, "Smallest actuator torque across runs (Figs. 9d, 11d)", "Smallest actuator torque across runs"}};
  auto title = [&](const O& o) { return any_paper ? o.title : o.plain_title; };
  const fs::path plots = fs::path(out_dir) / "plots";
  if (!ov.empty())
    for (const auto& o : overlays) {
      writeOverlayPlot((plots / o.file).string(), o.q, ov, title(o));
      files.push_back((plots / o.file).string());
    }

  // The paper's statements (Section 5) against the paper-case runs.
  const runfiles::PaperData& claims = runfiles::paperData();
  auto cm = [](double m) { return num(100 * m, "%.2f") + " cm"; };
  auto reading = [](const Run& r) { return r.torqueReading() ? std::string(" (torque reading)") : std::string(); };
  auto find = [&](int n, bool ff) {
    std::vector<const Run*> v;
    for (const Run* r : paper)
      if (r->cables() == n && r->ff() == ff) v.push_back(r);
    return v;
  };
  // Runs compared with each other: same cables or feedforward as asked, same plant and reading.
  auto comparable = [](const Run& a, const Run& b) {
    return a.plant() == b.plant() && a.torqueReading() == b.torqueReading();
  };
  // Which two runs a paired line compares (several runs may share cables and plant).
  auto pair = [](const Run& a, const Run& b) { return " <span class=\"na\">(" + esc(a.label) + " / " + esc(b.label) + ")</span>"; };
  struct S { std::string paper; Verdict v; std::string criterion; };
  std::vector<S> st;
  // The paper's peak errors (paper.json), each within its band.
  for (const runfiles::PaperCase& c : claims.cases) {
    if (std::isnan(c.peak_error_m)) continue;
    Verdict v{"", -1};
    for (const Run* r : find(c.cables, c.feedforward))
      v.add(esc(r->label) + ": peak e<sub>x</sub> " + cm(r->sum.peak_error_x_m) + ", e<sub>y</sub> " + cm(r->sum.peak_error_y_m),
            std::abs(r->peak_m() - c.peak_error_m) <= claims.peak_error_band * c.peak_error_m);
    st.push_back({std::to_string(c.cables) + "-cable, " + (c.feedforward ? "with" : "without") + " feedforward: " +
                      esc(c.paper) + " (" + esc(c.figure) + ")",
                  v,
                  "larger peak of |e<sub>x</sub>|, |e<sub>y</sub>| within &plusmn;" + num(100 * claims.peak_error_band, "%.0f") +
                      "% of " + cm(c.peak_error_m)});
  }
  {
    Verdict v{"", -1};
    for (const Run* r : paper) {
      const double half = r->sc.half_motion_s;
      v.add(esc(r->label) + ": t<sub>peak</sub> = " + num(r->sum.t_peak_s, "%.3f") + " s (half: " + num(half, "%.3f") + " s)",
            r->sum.t_peak_s > half);
    }
    st.push_back({"The peak errors occur after the halfway point of the circle, when the velocity is greatest (Figs. 8, 9a)",
                  v, "t of peak |e| &gt; half the motion time, every run"});
  }
  {
    Verdict v{"", -1};
    for (const Run* a : paper)
      for (const Run* b : paper)
        if (!a->ff() && b->ff() && a->cables() == b->cables() && comparable(*a, *b)) {
          const double ratio = a->peak_m() / b->peak_m();
          v.add(std::to_string(a->cables()) + "-cable " + esc(a->plant()) + reading(*a) + ": peak without / with = " + num(ratio, "%.2f") + pair(*a, *b),
                ratio >= claims.feedforward_ratio_min);
        }
    st.push_back({"The feedforward term cuts the tracking error nearly in half (3- and 4-cable)", v,
                  "peak error ratio without/with feedforward &ge; " + num(claims.feedforward_ratio_min, "%g") +
                      " (same cables, plant, reading)"});
  }
  {
    Verdict v{"", -1};
    for (const Run* a : paper)
      for (const Run* b : paper)
        if (a->cables() == 4 && b->cables() == 3 && a->ff() == b->ff() && comparable(*a, *b))
          v.add(std::string(a->ff() ? "with" : "without") + " FF, " + esc(a->plant()) + reading(*a) + ": 4-cable " + cm(a->peak_m()) +
                    " vs 3-cable " + cm(b->peak_m()) + pair(*a, *b),
                a->peak_m() > b->peak_m());
    st.push_back({"The 4-cable tracking errors are worse than the 3-cable ones (extra pulley inertia)", v,
                  "peak error 4-cable &gt; 3-cable (same feedforward, plant, reading)"});
  }
  {
    Verdict v{"", -1};
    for (const Run* a : paper)
      for (const Run* b : paper)
        if (a->cables() == 4 && b->cables() == 3 && a->ff() && b->ff() && comparable(*a, *b))
          v.add(esc(a->plant()) + reading(*a) + ": max tension " + num(a->sum.max_tension_N, "%.1f") + " vs " +
                    num(b->sum.max_tension_N, "%.1f") + " N; max torque " + num(a->sum.max_torque_Nm, "%.2f") + " vs " +
                    num(b->sum.max_torque_Nm, "%.2f") + " N m" + pair(*a, *b),
                a->sum.max_tension_N > b->sum.max_tension_N && a->sum.max_torque_Nm > b->sum.max_torque_Nm);
    st.push_back({"With feedforward, 4-cable tensions and torques are higher than 3-cable (Figs. 11c, 11d vs 9c, 9d)", v,
                  "max tension and max torque, 4-cable &gt; 3-cable (same plant, reading)"});
  }
  {
    Verdict v{"", -1};
    for (const Run* r : paper)
      v.add(esc(r->label) + ": min tension " + num(r->sum.min_tension_N, "%.2f") + " N, slack events " + num(r->sum.slack_events, "%.0f"),
            r->sum.min_tension_N < 0 || r->sum.slack_events > 0);
    st.push_back({"Despite the 1 N allocator minimum, cable tensions dip below zero at times, due to dynamics (Figs. 9c, 11c)", v,
                  "min tension &lt; 0 N (reduced plant) or a slack event (Simbody), every run"});
  }
  {
    Verdict v{"", -1};
    for (const Run* r : paper) v.add(esc(r->label) + ": min torque " + num(r->sum.min_torque_Nm, "%.3f") + " N m", r->sum.min_torque_Nm > 0);
    st.push_back({"All actuator torques remain positive (Figs. 9d, 11d)", v, "min torque &gt; 0, every run"});
  }

  const fs::path out(out_dir);
  std::ostringstream h;
  h << pageStart("cddr comparison report");
  h << "<h1>Comparison of " << runs.size() << " runs</h1>\n<p class=\"sub\">Planar cable-direct-driven robots"
    << (any_paper ? ", Part II: dynamics and control &mdash; the paper's Section 5 results beside this simulator's."
                  : ": the runs' summary figures, the parameters that differ and their plots.")
    << "</p>\n";
  std::size_t failed = 0;
  for (const auto& r : runs) failed += !r.sum.completed;
  if (failed)
    h << "<p class=\"bad\">" << failed << " of " << runs.size()
      << " runs did not complete; their figures cover only the time up to the failure and are flagged below.</p>\n";

  h << "<h2>The paper's statements</h2>\n";
  if (paper.empty()) {
    h << "<p class=\"na\" id=\"no-paper-case\">"
      << (paper_incomplete.empty() ? "None of these runs is one of the paper's cases (see &ldquo;paper case&rdquo; in the summary figures), so the paper's statements are not shown."
                                   : "No paper-case run completed (see &ldquo;completed&rdquo; in the summary figures), so the paper's statements are not shown.")
      << "</p>\n";
  } else {
    h << "<table id=\"paper-statements\"><tr><th>paper (Section 5)</th><th>this simulator</th><th>criterion</th><th>verdict</th></tr>\n";
    for (const auto& s : st)
      h << "<tr><td>" << s.paper << "</td><td>" << (s.v.measured.empty() ? "<span class=\"na\">no matching run</span>" : s.v.measured)
        << "</td><td>" << s.criterion << "</td>" << verdictCell(s.v.state) << "</tr>\n";
    h << "</table>\n<p class=\"sub\">Checked on " << paper.size() << " of " << runs.size() << " runs (the paper's cases";
    if (!paper_incomplete.empty()) h << "; " << paper_incomplete.size() << " paper-case run(s) did not complete and are left out";
    h << "); see &ldquo;paper case&rdquo; in the summary figures.</p>\n";
  }
  h << "<details><summary>which runs are the paper's cases</summary><p>" << esc(claims.rule()) << "</p></details>\n";

  h << "<h2>Summary figures</h2>\n<table id=\"summary\"><tr><th></th>";
  for (const auto& r : runs) h << runHeader(r, out);
  // A value cell; shaded for a run that did not complete.
  const auto cell = [](const Run& r, const std::string& cls = "") {
    const std::string c = r.sum.completed ? cls : cls.empty() ? "fail" : "fail " + cls;
    return c.empty() ? std::string("<td>") : "<td class=\"" + c + "\">";
  };
  h << "<th>unit</th></tr>\n<tr><th>completed</th>";
  for (const auto& r : runs)
    h << (r.sum.completed ? "<td class=\"ok\">yes</td>" : "<td class=\"fail bad\">no &mdash; " + esc(r.failure) + "</td>");
  h << "<td></td></tr>\n<tr><th>paper case</th>";
  for (const auto& pc : cases) h << paperCaseCell(pc);
  h << "<td></td></tr>\n<tr><th>cables / feedforward</th>";
  for (const auto& r : runs) h << cell(r) << r.cables() << " / " << (r.ff() ? "on" : "off") << "</td>";
  h << "<td></td></tr>\n<tr><th>pre-flight check</th>";
  for (const auto& r : runs)
    h << cell(r) << (r.sum.preflight == "failed" ? "<span class=\"bad\">failed</span>, " +
                                                      num(100 * r.sum.preflight_failed_fraction, "%.3g") +
                                                      "&nbsp;% of the samples"
                     : r.sum.preflight == "ok" ? std::string("<span class=\"ok\">ok</span>")
                     : r.sum.preflight.empty() ? std::string("<span class=\"na\">not run</span>")
                                               : esc(r.sum.preflight))
      << "</td>";
  h << "<td></td></tr>\n";
  for (const auto& sr : kSummaryRows) {
    h << "<tr><th>" << sr.label << "</th>";
    for (const auto& r : runs) h << cell(r, "n") << scaled(r.sum, sr) << "</td>";
    h << "<td>" << sr.unit << "</td></tr>\n";
  }
  h << "</table>\n";
  if (failed)
    h << "<p class=\"sub\">Shaded columns: runs that did not complete; their figures are over the samples written "
         "before the failure.</p>\n";

  const ParamDiff diff = differingKeys(keys);
  h << "<h2>Parameters that differ</h2>\n";
  if (diff.keys.empty()) {
    h << "<p id=\"no-differing-parameters\">" << (runs.size() == 1 ? "One run: nothing to compare; its " : "All ")
      << diff.identical << " scenario keys are the same in every run.</p>\n";
  } else {
    h << "<table id=\"differing-parameters\"><tr><th>scenario key</th>";
    for (const auto& r : runs) h << runHeader(r, out);
    h << "</tr>\n";
    for (std::size_t k = 0; k < diff.keys.size(); ++k) {
      h << "<tr><th><code>" << esc(diff.keys[k]) << "</code></th>";
      for (std::size_t r = 0; r < runs.size(); ++r)
        h << cell(runs[r])
          << (diff.values[k][r].empty() ? "<span class=\"na\">absent</span>" : "<code>" + esc(diff.values[k][r]) + "</code>")
          << "</td>";
      h << "</tr>\n";
    }
    h << "</table>\n<p class=\"sub\">" << diff.keys.size() << " of " << diff.keys.size() + diff.identical
      << " keys of the resolved scenario.yaml differ; the " << diff.identical
      << " keys that are the same in every run are not shown (numbers within 1e-9 relative count as the same).</p>\n";
  }

  if (!ov.empty()) {
    h << "<h2>Tracking error across runs</h2>\n<div class=\"grid\">\n";
    for (const auto& o : overlays)
      h << "<figure><img src=\"plots/" << o.file << "\" alt=\"" << o.file << "\"><figcaption>" << esc(title(o)) << "</figcaption></figure>\n";
    h << "</div>\n";
  }
  for (const auto& r : runs)
    if (!r.has_ts) h << "<p class=\"bad\">" << esc(r.label) << ": no plots, its time series cannot be read (" << esc(r.ts_error) << ").</p>\n";

  struct P { const char* file; const char* caption; };
  const P per_run[] = {{"tracking_error.png", "tracking error"}, {"cable_tensions.png", "cable tensions"},
                       {"motor_torques.png", "actuator torques"}, {"virtual_force.png", "virtual force"}};
  for (const auto& p : per_run) {
    h << "<h2>Side by side: " << p.caption << "</h2>\n<div class=\"cmp\" style=\"grid-template-columns:repeat("
      << std::min<std::size_t>(runs.size(), 2) << ",1fr)\">\n";
    for (const auto& r : runs) {
      const fs::path img = fs::path(r.dir) / runfiles::kPlots / p.file;
      if (!fs::exists(img)) continue;
      h << "<figure" << (r.sum.completed ? "" : " class=\"fail\"") << "><img src=\"" << esc(rel(img, out)) << "\" alt=\""
        << esc(r.label) << "\"><figcaption>" << esc(r.label)
        << (r.sum.completed ? "" : " &mdash; <span class=\"bad\">did not complete: " + esc(r.failure) + "</span>")
        << "</figcaption></figure>\n";
    }
    h << "</div>\n";
  }
  h << "<h2>Runs</h2>\n<ul>\n";
  for (const auto& r : runs) {
    const fs::path rep = fs::path(r.dir) / runfiles::kReport;
    h << "<li>" << esc(r.label) << ": " << esc(r.sc.description) << " &mdash; "
      << (fs::exists(rep) ? "<a href=\"" + esc(rel(rep, out)) + "\">report</a>" : std::string("<code>") + esc(r.dir) + "</code>")
      << (r.sum.completed ? "" : " &mdash; <span class=\"bad\">did not complete: " + esc(r.failure) + "</span>") << "</li>\n";
  }
  h << "</ul>\n" << kPageEnd;

  const std::string index = (out / "index.html").string();
  std::ofstream f(index);
  if (!f) throw std::runtime_error("cannot write '" + index + "'");
  f << h.str();
  files.insert(files.begin(), index);
  return files;
}

namespace html {
std::string escape(const std::string& s) { return esc(s); }
std::string pageStart(const std::string& title) { return render::pageStart(title); }
std::string pageEnd() { return kPageEnd; }
std::string number(double v) { return num(v); }
}  // namespace html

}  // namespace cddr::render
