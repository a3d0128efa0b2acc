// `cddr check` (the loader and the pre-flight alone) and `cddr report` (one
// comparison page across run folders).
#include "commands.hpp"
#include "console.hpp"
#include "render_module.hpp"
#include "run.hpp"

#include <cstdio>
#include <iostream>
#include <memory>

namespace cddr::cli {
namespace {

struct CheckArgs {
  std::string file;
  std::vector<std::string> overrides;
};

/// `cddr check`: the loader and the pre-flight alone. Exit 0 when both pass,
/// 1 when the pre-flight fails, 2 on a bad scenario.
int runCheck(const CheckArgs& a) {
  scenario::Model m;
  PreflightReport r;
  try {
    m = scenario::load(a.file, a.overrides);
    for (const std::string& note : m.scenario.notes) std::cerr << "cddr: note: " << note << "\n";
    r = runner::preflightScenario(m);
  } catch (const std::exception& e) {
    std::cerr << "cddr: " << e.what() << "\n";
    return 2;
  }
  const scenario::Scenario& s = m.scenario;
  std::string coverage;
  runner::preflightStep(s, &coverage);
  if (!coverage.empty()) std::cerr << "cddr: note: pre-flight " << coverage << "\n";
  // How long the path takes beside the run (a held point lasts the run).
  char times[160] = "";
  if (s.trajectory.type != TrajectoryType::Hold)
    std::snprintf(times, sizeof times, "  the path ends at t = %.6g s; the run lasts %.6g s\n", m.trajectory->duration(),
                  s.simulation.duration_s);
  if (r.ok()) {
    std::printf("%s: scenario ok; pre-flight ok (%ld reference samples, every %g ms)\n%s", s.name.c_str(), r.samples,
                1e3 * r.step_s, times);
    return 0;
  }
  std::printf("%s: scenario ok; pre-flight failed\n%s", s.name.c_str(), times);
  for (const PreflightCondition* c : {&r.inside, &r.wrench, &r.torque}) {
    if (!c->checked) continue;
    std::printf("  %-6s %ld of %ld samples fail", c->name.c_str(), c->failed_samples, r.samples);
    if (c->failed_samples > 0)
      std::printf(", first at t = %.4g s, X_R = (%.4g, %.4g) m, %zu stretch%s", c->first_failure_s,
                  c->first_failure_point.x(), c->first_failure_point.y(), c->intervals.size(),
                  c->intervals.size() == 1 ? "" : "es");
    std::printf("\n");
  }
  printPreflight(r, "cddr: ", "");
  return 1;
}

struct ReportArgs {
  std::vector<std::string> dirs;
  std::string out = "report";
};

/// `cddr report`: one comparison page across run folders.
int runReport(const ReportArgs& a) {
  try {
    const auto files = runner::renderModule().write_comparison_report(a.out, a.dirs);
    // The plots it drew into a run's folder are that folder's outputs now.
    for (const std::string& dir : a.dirs)
      runner::recordOutputs(dir, runner::FolderKind::Run, runfiles::runOutputs());
    std::printf("comparison of %zu runs: %s\n", a.dirs.size(), files.front().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "cddr report: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

Subcommand addCheck(CLI::App& app) {
  auto args = std::make_shared<CheckArgs>();
  auto* check = app.add_subcommand("check", "Load a scenario and run the pre-flight check of its reference alone");
  check->add_option("scenario", args->file, "Scenario YAML file")->required();
  check->add_option("--set", args->overrides, "Override a scenario value")->allow_extra_args(false);
  return {check, [args] { return runCheck(*args); }};
}

Subcommand addReport(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  auto* report = app.add_subcommand("report", "Build one comparison page across run folders");
  report->add_option("runs", args->dirs, "Run folders written by `cddr run`")->required();
  report->add_option("--out,-o", args->out, "Folder of the comparison page (default: report)");
  return {report, [args] { return runReport(*args); }};
}

}  // namespace cddr::cli
