// DIR/report.html of one run (report.hpp), from the run folder's files.
#include "report_parts.hpp"

#include "run_files.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>
#include <stdexcept>

namespace fs = std::filesystem;

namespace cddr::render {
namespace {

using html::escape;
std::string esc(const std::string& s) { return html::escape(s); }
std::string num(double v, const char* f = "%.4g") { return html::number(v, f); }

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

/// summary.json's failure_kind and failure as one line. Empty for a
/// completed run.
std::string failureText(const RunSummary& sum) {
  if (sum.completed) return "";
  // The runner's failure texts say when (failure_time_s), so that is not repeated.
  return (sum.failure_kind.empty() ? std::string("failed") : sum.failure_kind) + ": " +
         (sum.failure.empty() ? std::string("summary.json gives no failure text") : sum.failure);
}

}  // namespace

const std::vector<SummaryRow>& summaryRows() {
  static const std::vector<SummaryRow> rows = {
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
  return rows;
}

std::string scaled(const RunSummary& s, const SummaryRow& r) {
  const double v = runfiles::summaryNumber(r.key).value(s);
  return std::isfinite(v) ? num(v * r.scale, r.fmt) : num(v);
}

Run loadRun(const std::string& dir, bool allow_partial) {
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

std::string relativePath(const fs::path& target, const fs::path& base) {
  std::error_code ec;
  fs::path r = fs::relative(fs::absolute(target), fs::absolute(base), ec);
  return ec ? target.generic_string() : r.generic_string();
}

std::string writeRunReport(const std::string& run_dir) {
  const Run r = loadRun(run_dir);
  const fs::path d(run_dir);
  std::ostringstream h;
  h << html::pageStart(r.sc.name + " - cddr run report");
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
  for (const auto& sr : summaryRows())
    h << "<tr><th>" << sr.label << "</th><td class=\"n\">" << scaled(r.sum, sr) << "</td><td>" << sr.unit << "</td></tr>\n";
  h << "</table>\n" << preflightParagraph(r.sum, fs::exists(d / runfiles::kPlots / "tracking_error.png"));

  // The paper's figure numbers beside a caption only for one of its cases.
  struct P { const char* file; const char* caption; const char* figures; };
  const P plots[] = {{"tracking_error.png", "Tracking error e = X<sub>R</sub> &minus; X", "Figs. 8&ndash;11a"},
                     {"cable_tensions.png", "Cable tensions, actual and commanded", "Figs. 9c, 11c"},
                     {"motor_torques.png", "Actuator torques", "Figs. 9d, 11d"},
                     {"virtual_force.png", "Virtual Cartesian force F<sub>V</sub>", "Figs. 9b, 11b"},
                     {"reference_position.png", "Reference position", "Fig. 7a"},
                     {"reference_acceleration.png", "Reference acceleration", "Fig. 7b"},
                     {"path.png", "Path in the plane", "Figs. 5, 6"},
                     {"reference_limits.png", "Reference speed, acceleration and jerk (finite difference between "
                                              "rows) against the trajectory's limits", ""},
                     {"orientation.png", "Platform orientation &theta; and its reference &theta;<sub>R</sub>", ""},
                     {"orientation_error.png", "Orientation error e<sub>&theta;</sub> = &theta;<sub>R</sub> &minus; &theta;", ""},
                     {"moment.png", "Moment row of the virtual wrench F<sub>V</sub> and the moment asked of the "
                                    "allocator", ""}};
  bool any = false;
  for (const auto& p : plots)
    if (fs::exists(d / runfiles::kPlots / p.file)) {
      if (!any) h << "<h2>Plots</h2>\n<div class=\"grid\">\n";
      any = true;
      h << "<figure><img src=\"plots/" << p.file << "\" alt=\"" << p.file << "\"><figcaption>" << p.caption
        << (r.sc.paper.is && *p.figures ? std::string(" (") + p.figures + ")" : std::string()) << "</figcaption></figure>\n";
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
    << ".</p>\n" << html::pageEnd();

  const std::string out = (d / runfiles::kReport).string();
  std::ofstream f(out);
  if (!f) throw std::runtime_error("cannot write '" + out + "'");
  f << h.str();
  return out;
}

}  // namespace cddr::render
