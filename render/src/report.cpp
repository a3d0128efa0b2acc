// HTML reports: one per run (DIR/report.html) and a comparison page across
// runs (OUT/index.html) that sets the paper's Section 5 statements beside
// what the runs show. Self-contained: inline CSS, no scripts, no web fonts.
#include "cddr/render/report.hpp"

#include "cddr/render/plots.hpp"
#include "cddr/render/timeseries.hpp"

#include "scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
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
)";

std::string pageStart(const std::string& title) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" + esc(title) +
         "</title>\n<style>" + kCss + "</style></head>\n<body><main>\n";
}
const char* kPageEnd = "</main></body></html>\n";

std::string point(const scenario::Point& p) {
  return "(" + num(p[0]) + ", " + num(p[1]) + ")";
}

void row(std::ostringstream& h, const std::string& k, const std::string& v, const std::string& unit = "") {
  h << "<tr><th>" << k << "</th><td>" << v << (unit.empty() ? "" : " " + unit) << "</td></tr>\n";
}

std::string parametersTable(const scenario::Scenario& s) {
  std::ostringstream h;
  h << "<table>\n";
  const auto anchors = scenario::anchorPositions(s.robot);
  std::string a;
  for (std::size_t i = 0; i < anchors.size(); ++i) a += (i ? ", " : "") + std::string("A") + std::to_string(i + 1) + " " + point(anchors[i]);
  row(h, "cables n", std::to_string(anchors.size()));
  row(h, "base side L<sub>B</sub>", s.robot.anchors.empty() ? num(s.robot.side) : "explicit anchors", s.robot.anchors.empty() ? "m" : "");
  row(h, "anchors A<sub>i</sub>", a, "m");
  row(h, "mass m", num(s.robot.mass), "kg");
  row(h, "gravity", point(s.robot.gravity), "m/s&sup2;");
  row(h, "pulley radius r", num(s.robot.pulley.radius), "m");
  row(h, "pulley inertia J<sub>i</sub>", num(s.robot.pulley.inertia), "kg m&sup2;");
  row(h, "pulley damping c<sub>i</sub>", num(s.robot.pulley.damping), "N m s");
  row(h, "cable model", esc(s.robot.cable.model) +
                            (s.robot.cable.model == "elastic" ? " (EA " + num(s.robot.cable.stiffness_EA) + " N, damping " + num(s.robot.cable.damping) + " N s/m)" : ""));
  std::string traj = esc(s.trajectory.type) + ", centre " + point(s.trajectory.center);
  if (s.trajectory.type == "circle")
    traj += ", radius " + num(s.trajectory.radius) + " m, period " + num(s.trajectory.period) + " s, profile " +
            esc(s.trajectory.profile) + ", start " + num(s.trajectory.start_angle_deg) + "&deg;, " +
            num(s.trajectory.revolutions) + " rev";
  row(h, "trajectory", traj);
  row(h, "controller", esc(s.controller.law) + ", K<sub>P</sub> " + num(s.controller.kp) + ", K<sub>D</sub> " +
                           num(s.controller.kd) + ", feedforward " + (s.controller.feedforward ? "on" : "off") +
                           ", virtual input " + esc(s.controller.virtual_input) +
                           (s.controller.rate_hz > 0 ? ", " + num(s.controller.rate_hz) + " Hz" : ", continuous"));
  row(h, "allocator", esc(s.allocator.method) + ", tension " + num(s.allocator.min_tension) + " .. " +
                          num(s.allocator.max_tension) + " N");
  row(h, "simulation", "plant " + esc(s.simulation.model) + ", duration " + num(s.simulation.duration) +
                           " s, accuracy " + num(s.simulation.accuracy));
  row(h, "output", num(s.output.sample_hz) + " Hz samples; video " +
                       (s.output.video.enabled ? std::to_string(s.output.video.width) + "x" + std::to_string(s.output.video.height) + " at " + num(s.output.video.fps) + " fps" : "off"));
  h << "</table>\n";
  return h.str();
}

struct SummaryRow {
  std::string label, unit;
  double RunSummary::*field;
  double scale;
  const char* fmt;
};
const SummaryRow kSummaryRows[] = {
    {"peak |e<sub>x</sub>|", "mm", &RunSummary::peak_error_x_m, 1000, "%.2f"},
    {"peak |e<sub>y</sub>|", "mm", &RunSummary::peak_error_y_m, 1000, "%.2f"},
    {"peak |e|", "mm", &RunSummary::peak_error_m, 1000, "%.2f"},
    {"time of peak |e|", "s", &RunSummary::t_peak_s, 1, "%.3f"},
    {"rms |e|", "mm", &RunSummary::rms_error_m, 1000, "%.2f"},
    {"final |e|", "mm", &RunSummary::final_error_m, 1000, "%.2f"},
    {"min tension", "N", &RunSummary::min_tension_N, 1, "%.2f"},
    {"max tension", "N", &RunSummary::max_tension_N, 1, "%.2f"},
    {"min torque", "N m", &RunSummary::min_torque_Nm, 1, "%.3f"},
    {"max torque", "N m", &RunSummary::max_torque_Nm, 1, "%.3f"},
    {"slack events", "", &RunSummary::slack_events, 1, "%.0f"},
    {"slack time (all cables)", "ms", &RunSummary::slack_time_s, 1000, "%.1f"},
    {"allocator failures", "", &RunSummary::allocator_failures, 1, "%.0f"},
    {"wall time", "s", &RunSummary::wall_time_s, 1, "%.3f"},
    {"real-time factor", "&times;", &RunSummary::realtime_factor, 1, "%.1f"},
};

std::string scaled(const RunSummary& s, const SummaryRow& r) {
  const double v = s.*(r.field);
  return std::isfinite(v) ? num(v * r.scale, r.fmt) : num(v);
}

struct Run {
  std::string dir, label;
  scenario::Scenario sc;
  RunSummary sum;
  TimeSeries ts;
  int cables() const { return ts.numCables(); }
  bool ff() const { return sc.controller.feedforward; }
  std::string plant() const { return sum.plant.empty() ? sc.simulation.model : sum.plant; }
  double peak_m() const { return std::max(sum.peak_error_x_m, sum.peak_error_y_m); }
};

Run loadRun(const std::string& dir) {
  const fs::path d(dir);
  for (const char* f : {"scenario.yaml", "timeseries.csv", "summary.json"})
    if (!fs::exists(d / f)) throw std::runtime_error("missing '" + (d / f).string() + "' (written by `cddr run`)");
  Run r{dir, "", scenario::loadScenario((d / "scenario.yaml").string()), loadSummary((d / "summary.json").string()),
        TimeSeries::load((d / "timeseries.csv").string())};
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
  h << "<h1>" << esc(r.sc.name) << "</h1>\n<p class=\"sub\">" << esc(r.sc.description) << "<br>plant: <b>"
    << esc(r.plant()) << "</b>; " << r.cables() << " cables; feedforward " << (r.ff() ? "on" : "off")
    << (r.sum.completed ? "" : "; <span class=\"bad\">run did not complete</span>") << "</p>\n";

  if (fs::exists(d / "video.mp4"))
    h << "<h2>Animation</h2>\n<video src=\"video.mp4\" controls loop preload=\"metadata\" width=\""
      << r.sc.output.video.width << "\"></video>\n<p class=\"sub\">Cables coloured by tension (grey dashed = slack); "
      << "red mark = pulley angle &beta;<sub>i</sub>; orange ring = reference X<sub>R</sub>(t).</p>\n";

  h << "<h2>Summary</h2>\n<table>\n";
  for (const auto& sr : kSummaryRows)
    h << "<tr><th>" << sr.label << "</th><td class=\"n\">" << scaled(r.sum, sr) << "</td><td>" << sr.unit << "</td></tr>\n";
  h << "</table>\n";

  struct P { const char* file; const char* caption; };
  const P plots[] = {{"tracking_error.png", "Tracking error e = X<sub>R</sub> &minus; X (Figs. 8&ndash;11a)"},
                     {"cable_tensions.png", "Cable tensions, actual and commanded (Figs. 9c, 11c)"},
                     {"motor_torques.png", "Actuator torques (Figs. 9d, 11d)"},
                     {"virtual_force.png", "Virtual Cartesian force F<sub>V</sub> (Figs. 9b, 11b)"},
                     {"reference_position.png", "Reference position (Fig. 7a)"},
                     {"reference_acceleration.png", "Reference acceleration (Fig. 7b)"},
                     {"path.png", "Path in the plane (Figs. 5, 6)"}};
  bool any = false;
  for (const auto& p : plots)
    if (fs::exists(d / "plots" / p.file)) {
      if (!any) h << "<h2>Plots</h2>\n<div class=\"grid\">\n";
      any = true;
      h << "<figure><img src=\"plots/" << p.file << "\" alt=\"" << p.file << "\"><figcaption>" << p.caption
        << "</figcaption></figure>\n";
    }
  if (any) h << "</div>\n";

  h << "<h2>Parameters</h2>\n" << parametersTable(r.sc);
  h << "<details><summary>resolved scenario.yaml</summary><pre>" << esc(scenario::toYaml(r.sc)) << "</pre></details>\n";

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

  const std::string out = (d / "report.html").string();
  std::ofstream f(out);
  if (!f) throw std::runtime_error("cannot write '" + out + "'");
  f << h.str();
  return out;
}

namespace {

struct Verdict {
  std::string measured;
  int state;   // 1 agrees, 0 differs, -1 not tested
};

std::string verdictCell(int state) {
  return state == 1 ? "<td class=\"ok\">agrees</td>" : state == 0 ? "<td class=\"bad\">differs</td>"
                                                                   : "<td class=\"na\">not tested</td>";
}

}  // namespace

std::vector<std::string> writeComparisonReport(const std::string& out_dir, const std::vector<std::string>& run_dirs) {
  if (run_dirs.empty()) throw std::runtime_error("comparison report: no run directories given");
  fs::create_directories(fs::path(out_dir) / "plots");
  std::vector<std::string> files;
  std::vector<Run> runs;
  for (const auto& d : run_dirs) runs.push_back(loadRun(d));
  // Unique labels (two runs of the same scenario and plant: add the folder).
  std::map<std::string, int> count;
  for (const auto& r : runs) ++count[r.label];
  for (auto& r : runs)
    if (count[r.label] > 1) r.label += " [" + fs::path(r.dir).filename().string() + "]";
  // Each run's own plots, if missing.
  for (const auto& r : runs)
    if (!fs::exists(fs::path(r.dir) / "plots" / "tracking_error.png"))
      for (auto& f : writeRunPlots((fs::path(r.dir) / "plots").string(), r.sc, r.ts)) files.push_back(f);

  // Overlay plots of the error (Figs. 8-11a) and of the sign checks.
  std::vector<OverlayRun> ov;
  for (const auto& r : runs) ov.push_back({r.label, &r.ts});
  struct O { const char* file; OverlayQuantity q; const char* title; };
  const O overlays[] = {
      {"error_x.png", OverlayQuantity::ErrorX_mm, "Tracking error e_x across runs (Figs. 8-11a, solid)"},
      {"error_y.png", OverlayQuantity::ErrorY_mm, "Tracking error e_y across runs (Figs. 8-11a, dash)"},
      {"error_norm.png", OverlayQuantity::ErrorNorm_mm, "Tracking error magnitude |e| across runs"},
      {"min_tension.png", OverlayQuantity::MinTension_N, "Smallest cable tension across runs (Figs. 9c, 11c)"},
      {"min_torque.png", OverlayQuantity::MinTorque_Nm, "Smallest actuator torque across runs (Figs. 9d, 11d)"}};
  const fs::path plots = fs::path(out_dir) / "plots";
  for (const auto& o : overlays) {
    writeOverlayPlot((plots / o.file).string(), o.q, ov, o.title);
    files.push_back((plots / o.file).string());
  }

  // The paper's statements (Section 5) against the runs.
  auto cm = [](double m) { return num(100 * m, "%.2f") + " cm"; };
  auto find = [&](int n, bool ff) {
    std::vector<const Run*> v;
    for (const auto& r : runs)
      if (r.cables() == n && r.ff() == ff) v.push_back(&r);
    return v;
  };
  struct S { std::string paper; Verdict v; std::string criterion; };
  std::vector<S> st;
  auto near = [&](int n, bool ff, double paper_m, const std::string& text) {
    Verdict v{"", -1};
    for (const Run* r : find(n, ff)) {
      const bool ok = std::abs(r->peak_m() - paper_m) <= 0.3 * paper_m;
      v.measured += esc(r->label) + ": peak e<sub>x</sub> " + cm(r->sum.peak_error_x_m) + ", e<sub>y</sub> " +
                    cm(r->sum.peak_error_y_m) + "<br>";
      v.state = v.state == -1 ? ok : (v.state && ok);
    }
    st.push_back({text, v, "larger peak of |e<sub>x</sub>|, |e<sub>y</sub>| within &plusmn;30% of " + cm(paper_m)});
  };
  near(3, false, 0.04, "3-cable, without feedforward: peak errors approximately &plusmn;4 cm (Fig. 8)");
  near(3, true, 0.02, "3-cable, with feedforward: peak errors approximately &plusmn;2 cm (Fig. 9a)");
  {
    Verdict v{"", -1};
    for (const auto& r : runs) {
      if (r.sc.trajectory.type != "circle") continue;
      const double half = 0.5 * r.sc.trajectory.period * r.sc.trajectory.revolutions;
      const bool ok = r.sum.t_peak_s > half;
      v.measured += esc(r.label) + ": t<sub>peak</sub> = " + num(r.sum.t_peak_s, "%.3f") + " s (half: " + num(half, "%.3f") + " s)<br>";
      v.state = v.state == -1 ? ok : (v.state && ok);
    }
    st.push_back({"The peak errors occur after the halfway point of the circle, when the velocity is greatest (Figs. 8, 9a)",
                  v, "t of peak |e| &gt; half the motion time, every circle run"});
  }
  {
    Verdict v{"", -1};
    for (const auto& a : runs)
      for (const auto& b : runs)
        if (!a.ff() && b.ff() && a.cables() == b.cables() && a.plant() == b.plant()) {
          const double ratio = a.peak_m() / b.peak_m();
          const bool ok = ratio >= 1.5;
          v.measured += std::to_string(a.cables()) + "-cable " + esc(a.plant()) + ": peak without / with = " + num(ratio, "%.2f") + "<br>";
          v.state = v.state == -1 ? ok : (v.state && ok);
        }
    st.push_back({"The feedforward term cuts the tracking error nearly in half (3- and 4-cable)", v,
                  "peak error ratio without/with feedforward &ge; 1.5 (same cables, plant)"});
  }
  {
    Verdict v{"", -1};
    for (const auto& a : runs)
      for (const auto& b : runs)
        if (a.cables() == 4 && b.cables() == 3 && a.ff() == b.ff() && a.plant() == b.plant()) {
          const bool ok = a.peak_m() > b.peak_m();
          v.measured += std::string(a.ff() ? "with" : "without") + " FF, " + esc(a.plant()) + ": 4-cable " + cm(a.peak_m()) +
                        " vs 3-cable " + cm(b.peak_m()) + "<br>";
          v.state = v.state == -1 ? ok : (v.state && ok);
        }
    st.push_back({"The 4-cable tracking errors are worse than the 3-cable ones (extra pulley inertia)", v,
                  "peak error 4-cable &gt; 3-cable (same feedforward, plant)"});
  }
  {
    Verdict v{"", -1};
    for (const auto& a : runs)
      for (const auto& b : runs)
        if (a.cables() == 4 && b.cables() == 3 && a.ff() && b.ff() && a.plant() == b.plant()) {
          const bool ok = a.sum.max_tension_N > b.sum.max_tension_N && a.sum.max_torque_Nm > b.sum.max_torque_Nm;
          v.measured += esc(a.plant()) + ": max tension " + num(a.sum.max_tension_N, "%.1f") + " vs " + num(b.sum.max_tension_N, "%.1f") +
                        " N; max torque " + num(a.sum.max_torque_Nm, "%.2f") + " vs " + num(b.sum.max_torque_Nm, "%.2f") + " N m<br>";
          v.state = v.state == -1 ? ok : (v.state && ok);
        }
    st.push_back({"With feedforward, 4-cable tensions and torques are higher than 3-cable (Figs. 11c, 11d vs 9c, 9d)", v,
                  "max tension and max torque, 4-cable &gt; 3-cable"});
  }
  {
    Verdict v{"", -1};
    for (const auto& r : runs) {
      const bool ok = r.sum.min_tension_N < 0 || r.sum.slack_events > 0;
      v.measured += esc(r.label) + ": min tension " + num(r.sum.min_tension_N, "%.2f") + " N, slack events " + num(r.sum.slack_events, "%.0f") + "<br>";
      v.state = v.state == -1 ? ok : (v.state && ok);
    }
    st.push_back({"Despite the 1 N allocator minimum, cable tensions dip below zero at times, due to dynamics (Figs. 9c, 11c)", v,
                  "min tension &lt; 0 N (reduced plant) or a slack event (Simbody), every run"});
  }
  {
    Verdict v{"", -1};
    for (const auto& r : runs) {
      const bool ok = r.sum.min_torque_Nm > 0;
      v.measured += esc(r.label) + ": min torque " + num(r.sum.min_torque_Nm, "%.3f") + " N m<br>";
      v.state = v.state == -1 ? ok : (v.state && ok);
    }
    st.push_back({"All actuator torques remain positive (Figs. 9d, 11d)", v, "min torque &gt; 0, every run"});
  }

  const fs::path out(out_dir);
  std::ostringstream h;
  h << pageStart("cddr comparison report");
  h << "<h1>Comparison of " << runs.size() << " runs</h1>\n<p class=\"sub\">Planar cable-direct-driven robots, "
    << "Part II: dynamics and control &mdash; the paper's Section 5 results beside this simulator's.</p>\n";

  h << "<h2>The paper's statements</h2>\n<table><tr><th>paper (Section 5)</th><th>this simulator</th><th>criterion</th><th>verdict</th></tr>\n";
  for (const auto& s : st)
    h << "<tr><td>" << s.paper << "</td><td>" << (s.v.measured.empty() ? "<span class=\"na\">no matching run</span>" : s.v.measured)
      << "</td><td>" << s.criterion << "</td>" << verdictCell(s.v.state) << "</tr>\n";
  h << "</table>\n";

  h << "<h2>Summary figures</h2>\n<table><tr><th></th>";
  for (const auto& r : runs) {
    const fs::path rep = fs::path(r.dir) / "report.html";
    h << "<th>" << (fs::exists(rep) ? "<a href=\"" + esc(rel(rep, out)) + "\">" + esc(r.label) + "</a>" : esc(r.label))
      << "</th>";
  }
  h << "<th>unit</th></tr>\n<tr><th>cables / feedforward</th>";
  for (const auto& r : runs) h << "<td>" << r.cables() << " / " << (r.ff() ? "on" : "off") << "</td>";
  h << "<td></td></tr>\n";
  for (const auto& sr : kSummaryRows) {
    h << "<tr><th>" << sr.label << "</th>";
    for (const auto& r : runs) h << "<td class=\"n\">" << scaled(r.sum, sr) << "</td>";
    h << "<td>" << sr.unit << "</td></tr>\n";
  }
  h << "</table>\n";

  h << "<h2>Tracking error across runs</h2>\n<div class=\"grid\">\n";
  for (const auto& o : overlays)
    h << "<figure><img src=\"plots/" << o.file << "\" alt=\"" << o.file << "\"><figcaption>" << esc(o.title) << "</figcaption></figure>\n";
  h << "</div>\n";

  struct P { const char* file; const char* caption; };
  const P per_run[] = {{"tracking_error.png", "tracking error"}, {"cable_tensions.png", "cable tensions"},
                       {"motor_torques.png", "actuator torques"}, {"virtual_force.png", "virtual force"}};
  for (const auto& p : per_run) {
    h << "<h2>Side by side: " << p.caption << "</h2>\n<div class=\"cmp\" style=\"grid-template-columns:repeat("
      << std::min<std::size_t>(runs.size(), 2) << ",1fr)\">\n";
    for (const auto& r : runs) {
      const fs::path img = fs::path(r.dir) / "plots" / p.file;
      if (!fs::exists(img)) continue;
      h << "<figure><img src=\"" << esc(rel(img, out)) << "\" alt=\"" << esc(r.label) << "\"><figcaption>" << esc(r.label)
        << "</figcaption></figure>\n";
    }
    h << "</div>\n";
  }
  h << "<h2>Runs</h2>\n<ul>\n";
  for (const auto& r : runs) {
    const fs::path rep = fs::path(r.dir) / "report.html";
    h << "<li>" << esc(r.label) << ": " << esc(r.sc.description) << " &mdash; "
      << (fs::exists(rep) ? "<a href=\"" + esc(rel(rep, out)) + "\">report</a>" : std::string("<code>") + esc(r.dir) + "</code>")
      << "</li>\n";
  }
  h << "</ul>\n" << kPageEnd;

  const std::string index = (out / "index.html").string();
  std::ofstream f(index);
  if (!f) throw std::runtime_error("cannot write '" + index + "'");
  f << h.str();
  files.insert(files.begin(), index);
  return files;
}

}  // namespace cddr::render
