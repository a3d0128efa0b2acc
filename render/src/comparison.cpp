// OUT/index.html: one comparison page across run folders (report.hpp),
// with the paper's Section 5 statements beside what its cases' runs show
// (the claims and their tolerances from scenarios/paper/paper.json).
#include "report_parts.hpp"

#include "paper.hpp"
#include "run_files.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <stdexcept>

namespace fs = std::filesystem;

namespace cddr::render {
namespace {

std::string esc(const std::string& s) { return html::escape(s); }
std::string num(double v, const char* f = "%.4g") { return html::number(v, f); }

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
  h += fs::exists(rep) ? "<a href=\"" + esc(relativePath(rep, out)) + "\">" + esc(r.label) + "</a>" : esc(r.label);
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
  for (const auto& r : runs) cases.push_back(r.sc.paper);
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
  h << html::pageStart("cddr comparison report");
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
  for (const auto& sr : summaryRows()) {
    h << "<tr><th>" << sr.label << "</th>";
    for (const auto& r : runs) h << cell(r, "n") << scaled(r.sum, sr) << "</td>";
    h << "<td>" << sr.unit << "</td></tr>\n";
  }
  h << "</table>\n";
  if (failed)
    h << "<p class=\"sub\">Shaded columns: runs that did not complete; their figures are over the samples written "
         "before the failure.</p>\n";

  const ParamDiff diff = differingKeys(run_dirs);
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
      h << "<figure" << (r.sum.completed ? "" : " class=\"fail\"") << "><img src=\"" << esc(relativePath(img, out)) << "\" alt=\""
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
      << (fs::exists(rep) ? "<a href=\"" + esc(relativePath(rep, out)) + "\">report</a>" : std::string("<code>") + esc(r.dir) + "</code>")
      << (r.sum.completed ? "" : " &mdash; <span class=\"bad\">did not complete: " + esc(r.failure) + "</span>") << "</li>\n";
  }
  h << "</ul>\n" << html::pageEnd();

  const std::string index = (out / "index.html").string();
  std::ofstream f(index);
  if (!f) throw std::runtime_error("cannot write '" + index + "'");
  f << h.str();
  files.insert(files.begin(), index);
  return files;
}

}  // namespace cddr::render
