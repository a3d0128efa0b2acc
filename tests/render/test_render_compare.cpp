// The comparison page (`cddr report A B ...`) for any robot: the paper's
// statements only where runs are the paper's cases, the table of scenario
// keys that differ between runs, and runs that did not complete marked.
// Run folders are synthetic (synthetic_run.hpp); the page is read back as text.
#include "synthetic_run.hpp"

#include <cddr/render/report.hpp>

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace fs = std::filesystem;
using namespace cddr::render;
namespace t = cddr::render::test;

namespace {

std::string readText(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Make the run folders `<tag>_0`, `<tag>_1`, ... and the page `<tag>_out`;
/// returns index.html's text.
std::string comparisonPage(const std::string& tag, const std::vector<t::SyntheticRun>& runs) {
  std::vector<std::string> dirs;
  for (std::size_t i = 0; i < runs.size(); ++i)
    dirs.push_back(t::makeRun(t::scratchDir(tag + "_" + std::to_string(i)), runs[i]));
  const fs::path out = t::scratchDir(tag + "_out");
  fs::remove_all(out);
  const auto files = writeComparisonReport(out.string(), dirs);
  EXPECT_EQ(files.at(0), (out / "index.html").string());
  return readText(files.at(0));
}

/// The HTML of <table id="ID">...</table>, or "" if the page has none.
std::string table(const std::string& html, const std::string& id) {
  const auto at = html.find("<table id=\"" + id + "\"");
  if (at == std::string::npos) return "";
  return html.substr(at, html.find("</table>", at) - at);
}

/// The key paths listed in the differing-parameters table (its row headers).
std::set<std::string> listedKeys(const std::string& html) {
  const std::string tab = table(html, "differing-parameters");
  std::set<std::string> keys;
  const std::regex row("<tr><th><code>([^<]+)</code></th>");
  for (auto it = std::sregex_iterator(tab.begin(), tab.end(), row); it != std::sregex_iterator(); ++it)
    keys.insert((*it)[1]);
  return keys;
}

/// One table row (from "<tr><th>LABEL" to "</tr>").
std::string rowOf(const std::string& tab, const std::string& label) {
  const auto at = tab.find("<tr><th>" + label);
  if (at == std::string::npos) return "";
  return tab.substr(at, tab.find("</tr>", at) - at);
}

std::string join(const std::set<std::string>& s) {
  std::string o;
  for (const auto& k : s) o += (o.empty() ? "" : ", ") + k;
  return "{" + o + "}";
}

/// Leaf key paths of a YAML file (maps walked, anything else one value):
/// the test's own count of the keys a page compares.
std::size_t leafKeys(const YAML::Node& n) {
  if (!n.IsMap()) return 1;
  std::size_t c = 0;
  for (auto it = n.begin(); it != n.end(); ++it) c += leafKeys(it->second);
  return c;
}

int count(const std::string& text, const std::string& what) {
  int c = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++c;
  return c;
}

}  // namespace

TEST(ComparisonPage, TwoNonPaperRunsShowNoPaperStatements) {
  // Both are the paper's 3-cable case with one change each: not paper cases.
  t::SyntheticRun a = t::paperCase(3, true, "soft_gains"), b = t::paperCase(3, true, "heavy");
  a.overrides = {"controller.kp=500"};
  b.overrides = {"robot.mass=2"};
  const std::string html = comparisonPage("cmpx_nonpaper", {a, b});
  EXPECT_EQ(table(html, "paper-statements"), "") << "found a paper-statements table for two non-paper runs";
  EXPECT_EQ(html.find("nearly in half"), std::string::npos) << "a paper statement is quoted";
  EXPECT_EQ(html.find("class=\"bad\">differs"), std::string::npos) << "a paper verdict is shown";
  EXPECT_EQ(count(html, "id=\"no-paper-case\""), 1) << "expected the one-line note instead of the table";
  const std::string pc = rowOf(table(html, "summary"), "paper case");
  EXPECT_NE(pc.find("no: controller.kp = 500 (paper: 2000)"), std::string::npos) << "found: " << pc;
  EXPECT_NE(pc.find("no: robot.mass = 2 (paper: 1 kg)"), std::string::npos) << "found: " << pc;
}

TEST(ComparisonPage, OtherRobotsAndControllersAreNotPaperCases) {
  // A 5-cable robot, the paper's robot on another circle, a 4-cable robot of
  // the triangle's side, computed torque: none is a paper case.
  t::SyntheticRun five = t::paperCase(3, true, "five"), circle = t::paperCase(3, true, "small_circle"),
                  square = t::paperCase(4, true, "big_square"), ct = t::paperCase(3, true, "computed_torque");
  five.cables = 5;
  circle.overrides = {"trajectory.radius=0.1"};
  square.overrides = {"robot.side=1.0"};
  ct.overrides = {"controller.law=computed_torque"};
  const std::string html = comparisonPage("cmpx_others", {five, circle, square, ct});
  EXPECT_EQ(table(html, "paper-statements"), "");
  const std::string pc = rowOf(table(html, "summary"), "paper case");
  for (const char* why : {"robot.cables = 5 (paper: 3 or 4)", "trajectory.radius = 0.1 (paper: 0.2165 m)",
                          "robot.side = 1 m (paper, 4 cables: 0.658 m)", "controller.law = computed_torque"})
    EXPECT_NE(pc.find(why), std::string::npos) << "expected '" << why << "' in: " << pc;
  EXPECT_EQ(pc.find("yes:"), std::string::npos) << pc;
}

TEST(ComparisonPage, PaperCaseRunsKeepTheStatementsWhateverTheAllowedKeys) {
  // The paper's 3-cable case with and without feedforward; keys that do not
  // change the paper's setup (allocator method, integrator accuracy, output
  // sample rate, video) differ, and kp is off by 1e-12 relative (2000.000000002),
  // inside the page's documented 1e-9 tolerance.
  t::SyntheticRun ff = t::paperCase(3, true, "three_ff"), noff = t::paperCase(3, false, "three_noff");
  noff.error_scale_m = 0.02;
  noff.sample_hz = 500;
  ff.overrides = {"allocator.method=exact", "simulation.accuracy=1e-6", "output.video.enabled=false",
                  "controller.kp=2000.000000002"};
  const std::string html = comparisonPage("cmpx_paper", {ff, noff});
  const std::string st = table(html, "paper-statements");
  ASSERT_NE(st, "") << "no paper-statements table for two paper-case runs";
  EXPECT_EQ(html.find("id=\"no-paper-case\""), std::string::npos);
  EXPECT_NE(st.find("nearly in half"), std::string::npos);
  // Synthetic peaks 2 cm without, 1 cm with feedforward: ratio 2.
  EXPECT_NE(st.find("peak without / with = 2.00"), std::string::npos) << st;
  const std::string pc = rowOf(table(html, "summary"), "paper case");
  EXPECT_NE(pc.find("yes: 3-cable, feedforward (Fig. 9)"), std::string::npos) << "found: " << pc;
  EXPECT_NE(pc.find("yes: 3-cable, no feedforward (Fig. 8)"), std::string::npos) << "found: " << pc;
}

TEST(ComparisonPage, ForceAndTorqueReadingsAreBothPaperCasesButNotPaired) {
  // controller.virtual_input may differ; a force run and a torque run are
  // not compared with each other in the paired statements.
  t::SyntheticRun ff = t::paperCase(3, true, "ff_force"), noff = t::paperCase(3, false, "noff_torque");
  noff.error_scale_m = 0.02;
  noff.overrides = {"controller.virtual_input=torque"};
  const std::string html = comparisonPage("cmpx_reading", {ff, noff});
  const std::string pc = rowOf(table(html, "summary"), "paper case");
  EXPECT_NE(pc.find("yes: 3-cable, no feedforward (Fig. 8), torque reading"), std::string::npos) << "found: " << pc;
  const auto from = html.find("<tr><td>The feedforward term cuts");
  ASSERT_NE(from, std::string::npos);
  const std::string row = html.substr(from, html.find("</tr>", from) - from);
  EXPECT_EQ(row.find("peak without / with"), std::string::npos) << "force run paired with a torque run: " << row;
  EXPECT_NE(row.find("no matching run"), std::string::npos) << row;
}

TEST(ComparisonPage, KpJustOutsideTheToleranceIsNotThePaper) {
  // 1e-6 relative is a thousand times the 1e-9 tolerance.
  t::SyntheticRun a = t::paperCase(3, true, "kp_off");
  a.overrides = {"controller.kp=2000.002"};
  const std::string html = comparisonPage("cmpx_kptol", {a});
  EXPECT_EQ(table(html, "paper-statements"), "");
  const std::string pc = rowOf(table(html, "summary"), "paper case");
  EXPECT_NE(pc.find("controller.kp = 2000.002 (paper: 2000)"), std::string::npos) << "found: " << pc;
}

TEST(ComparisonPage, DifferingParametersTableListsExactlyTheKeysThatDiffer) {
  // Same name and setup; B has kp 500, C has gravity (with gravity
  // compensation off, as in the others, which gravity would otherwise turn
  // on) and a kd that differs from 10 by 1e-11 relative (the same value
  // within the page's 1e-9).
  t::SyntheticRun a = t::paperCase(3, true, "same"), b = a, c = a;
  b.overrides = {"controller.kp=500"};
  c.overrides = {"robot.gravity=[0, -9.81]", "controller.gravity_compensation=false", "controller.kd=10.0000000001"};
  const std::string html = comparisonPage("cmpx_diff", {a, b, c});
  const std::set<std::string> expected = {"controller.kp", "robot.gravity"};
  EXPECT_EQ(listedKeys(html), expected) << "expected " << join(expected) << ", found " << join(listedKeys(html));
  const std::string tab = table(html, "differing-parameters");
  const std::string kp = rowOf(tab, "<code>controller.kp");
  EXPECT_NE(kp.find("<code>2000.0</code>"), std::string::npos) << kp;
  EXPECT_NE(kp.find("<code>500.0</code>"), std::string::npos) << kp;
  EXPECT_EQ(count(kp, "<td"), 3) << "one column per run: " << kp;
  const std::string g = rowOf(tab, "<code>robot.gravity");
  EXPECT_NE(g.find("[0.0, -9.81]"), std::string::npos) << g;
  // The identical keys are counted, from the test's own walk of scenario.yaml.
  const std::size_t total = leafKeys(YAML::LoadFile((t::scratchDir("cmpx_diff_0") / "scenario.yaml").string()));
  const std::string note = std::to_string(expected.size()) + " of " + std::to_string(total) + " keys of the resolved scenario.yaml differ; the " +
                           std::to_string(total - expected.size()) + " keys that are the same";
  EXPECT_NE(html.find(note), std::string::npos) << "expected: " << note;
}

TEST(ComparisonPage, IdenticalRunsHaveNoDifferingParameters) {
  const t::SyntheticRun a = t::paperCase(4, false, "twin");
  const std::string html = comparisonPage("cmpx_twins", {a, a});
  EXPECT_EQ(table(html, "differing-parameters"), "") << "found keys " << join(listedKeys(html));
  EXPECT_NE(html.find("id=\"no-differing-parameters\""), std::string::npos);
}

TEST(ComparisonPage, FailedRunIsMarkedAndLeftOutOfTheVerdicts) {
  t::SyntheticRun ok = t::paperCase(3, true, "three_ff"), bad = t::paperCase(3, false, "three_noff");
  bad.completed = false;
  bad.failure_kind = "interrupted";
  bad.failure = "interrupted by SIGINT at t = 0.42 s";
  bad.failure_time_s = 0.42;
  const std::string html = comparisonPage("cmpx_failed", {ok, bad});
  const std::string sum = table(html, "summary");
  const std::string header = sum.substr(0, sum.find("</tr>"));
  EXPECT_NE(header.find("<th class=\"fail\">three_noff (reduced) [incomplete]"), std::string::npos) << header;
  EXPECT_NE(header.find("did not complete</span> &mdash; interrupted: interrupted by SIGINT at t = 0.42 s"),
            std::string::npos)
      << "column header: " << header;
  EXPECT_EQ(count(header, "did not complete"), 1) << "only the failed run's header is marked: " << header;
  const std::string completed = rowOf(sum, "completed");
  EXPECT_NE(completed.find("<td class=\"ok\">yes</td>"), std::string::npos) << completed;
  EXPECT_NE(completed.find("no &mdash; interrupted: interrupted by SIGINT"), std::string::npos) << completed;
  // The failed run's figures are shown, in shaded cells.
  const std::string peak = rowOf(sum, "peak |e|");
  EXPECT_NE(peak.find("<td class=\"fail n\">13.00</td>"), std::string::npos) << "found: " << peak;
  // Its plots are flagged too; the verdicts use the completed run alone.
  EXPECT_NE(html.find("three_noff (reduced) [incomplete] &mdash; <span class=\"bad\">did not complete"), std::string::npos);
  const std::string st = table(html, "paper-statements");
  ASSERT_NE(st, "");
  EXPECT_EQ(st.find("three_noff"), std::string::npos) << "the failed run is in the verdicts: " << st;
  EXPECT_NE(html.find("1 paper-case run(s) did not complete and are left out"), std::string::npos);
}

TEST(ComparisonPage, RunThatFailedAtOnceStillGetsItsColumn) {
  // Failed before a second sample: timeseries.csv has one row, too few to plot.
  t::SyntheticRun ok = t::paperCase(3, true, "fine"), bad = t::paperCase(3, true, "early");
  bad.completed = false;
  const auto dir = t::scratchDir("cmpx_early_1");
  std::string page;
  {
    std::vector<std::string> dirs = {t::makeRun(t::scratchDir("cmpx_early_0"), ok), t::makeRun(dir, bad)};
    std::ifstream in(dir / "timeseries.csv");
    std::string header, first;
    std::getline(in, header);
    std::getline(in, first);
    in.close();
    std::ofstream(dir / "timeseries.csv") << header << "\n" << first << "\n";
    const fs::path out = t::scratchDir("cmpx_early_out");
    fs::remove_all(out);
    page = readText(writeComparisonReport(out.string(), dirs).at(0));
    const std::regex ref("(?:src|href)=\"([^\"]+)\"");
    for (auto it = std::sregex_iterator(page.begin(), page.end(), ref); it != std::sregex_iterator(); ++it)
      EXPECT_TRUE(fs::exists(out / (*it)[1].str())) << "index.html references missing file " << (*it)[1];
  }
  EXPECT_NE(page.find("early (reduced) [incomplete]: no plots, its time series cannot be read"), std::string::npos);
  EXPECT_NE(rowOf(table(page, "summary"), "completed").find("no &mdash; non_finite: state is not finite"), std::string::npos);
}

TEST(ComparisonPage, CompletedRunWithABadTimeSeriesIsStillAnError) {
  t::SyntheticRun p = t::paperCase(3, true, "broken");
  const auto dir = t::makeRun(t::scratchDir("cmpx_broken"), p);
  std::ofstream(fs::path(dir) / "timeseries.csv") << "t_s,x_m\n0,0\n";
  EXPECT_THROW(writeComparisonReport(t::scratchDir("cmpx_broken_out").string(), {dir}), std::runtime_error);
}

TEST(ComparisonPage, SummaryFiguresStateEachRunsPreflight) {
  t::SyntheticRun a, b, c;
  a.name = "pf_failed";
  a.preflight = "failed";
  a.preflight_failed_fraction = 0.125;
  a.preflight_intervals = {{0.1, 0.2}};
  b.name = "pf_ok";
  b.preflight = "ok";
  c.name = "pf_old";
  c.pre_preflight_summary = true;
  const auto da = t::makeRun(t::scratchDir("cmp_pf_a"), a), db = t::makeRun(t::scratchDir("cmp_pf_b"), b),
             dc = t::makeRun(t::scratchDir("cmp_pf_c"), c);
  const auto out = t::scratchDir("cmp_pf_out");
  fs::remove_all(out);
  const auto files = writeComparisonReport(out.string(), {da, db, dc});
  std::ifstream in(files.at(0));
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string html = ss.str();
  const std::size_t row = html.find("<tr><th>pre-flight check</th>");
  ASSERT_NE(row, std::string::npos);
  const std::string cells = html.substr(row, html.find("</tr>", row) - row);
  // One cell per run, in the runs' order.
  const std::size_t f = cells.find("failed</span>, 12.5&nbsp;% of the samples"), o = cells.find(">ok<"),
                    n = cells.find(">not run<");
  ASSERT_NE(f, std::string::npos) << cells;
  ASSERT_NE(o, std::string::npos) << cells;
  ASSERT_NE(n, std::string::npos) << cells;
  EXPECT_LT(f, o);
  EXPECT_LT(o, n);
}
