// build/cddr: run scenarios of the planar CDDR simulator.
//
//   cddr run FILE.yaml [--out DIR] [--set key.path=value ...] [--quiet] [--progress-every S]
//            [--frames] [--no-video] [--no-render]
//   cddr report DIR1 DIR2 ... [--out DIR]
//   cddr workspace FILE.yaml [--out DIR] [--force N] [--directions K] [--grid N]
//                  [--theta DEG] [--moment NM] [--theta-max DEG] [--theta-step DEG]   (a platform)
//   cddr sweep SWEEP.yaml [--out DIR] [--jobs N] [--case-timeout S] [--resume] [--no-render]
//              [--quiet] [--dry-run]
//   cddr sweep SWEEP.yaml --backend slurm [--out DIR] [--slurm-opt "--partition=P --time=T"]
//              [--max-parallel K] [--chunk M] [--setup-line LINE ...] [--wait [--poll S]] [--resume]
//   cddr sweep run-case DIR --index I [--count M] [--skip-completed]
//   cddr sweep collect DIR [--no-render]
//   cddr sweep status DIR [--backend auto|local|slurm]
//
// Exit status: 0 run completed; 1 the run failed part-way (outputs up to the
// failure are still written); 2 the input was rejected (a bad scenario, bad
// arguments, an unusable --out); 3 the run completed but rendering failed
// (summary.json says so under "rendering"). `cddr sweep`: 0 every case
// completed; 1 a case failed or the sweep was interrupted; 2 the sweep file
// or a case was rejected (nothing ran; with --backend slurm also: sbatch
// refused the array, or Slurm became unreachable during --wait); 3 the cases
// ran but the plots or a case's rendering failed. `--backend slurm` without
// --wait: 0 once the array is submitted.
#include "render_module.hpp"
#include "run.hpp"
#include "sweep.hpp"
#include "sweep_local.hpp"
#include "sweep_slurm.hpp"
#include "workspace_map.hpp"

#include <CLI/CLI.hpp>

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

namespace {

/// The signal that asked the run to stop (SIGINT, SIGTERM), or 0. The run's
/// on_sample callback checks it, so the run ends at the next sample and the
/// outputs up to there are written. The handler is one-shot: a second Ctrl-C
/// kills the program at once.
std::atomic<int> g_stop_signal{0};
static_assert(std::atomic<int>::is_always_lock_free);

extern "C" void onStopSignal(int sig) { g_stop_signal.store(sig); }

void installStopHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onStopSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

struct RunArgs {
  std::string file, out_dir;
  std::vector<std::string> overrides;
  bool quiet = false;
  double progress_every = -1;  ///< s; < 0: 0.1 on a terminal, else 5
  bool keep_frames = false, no_video = false, no_render = false;
  bool strict_preflight = false;
};

struct CheckArgs {
  std::string file;
  std::vector<std::string> overrides;
};

/// Prints the pre-flight result; "cddr: warning: " or "cddr: " before a failure.
void printPreflight(const cddr::PreflightReport& r, const char* lead, const char* hint) {
  if (r.ok()) return;
  std::fprintf(stderr, "%spre-flight: %s; %.1f %% of the %ld reference samples (every %g ms) fail%s\n", lead,
               cddr::runner::preflightText(r).c_str(), 100 * r.failedFraction(), r.samples, 1e3 * r.step_s, hint);
}

/// `cddr check`: the loader and the pre-flight alone. Exit 0 when both pass,
/// 1 when the pre-flight fails, 2 on a bad scenario.
int runCheck(const CheckArgs& a) {
  using namespace cddr;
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
  if (r.ok()) {
    std::printf("%s: scenario ok; pre-flight ok (%ld reference samples, every %g ms)\n", s.name.c_str(), r.samples,
                1e3 * r.step_s);
    return 0;
  }
  std::printf("%s: scenario ok; pre-flight failed\n", s.name.c_str());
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

struct WorkspaceArgs {
  std::string file, out_dir;
  std::vector<std::string> overrides;
  cddr::runner::WorkspaceRequest request;
  // A platform's options, moved into `request` when given (CLI11 2.1 fills
  // plain doubles; an unset option leaves the request's optional empty).
  double theta_deg = 0, moment_Nm = 0, theta_max_deg = 0, theta_step_deg = 0;
  CLI::Option *theta = nullptr, *moment = nullptr, *theta_max = nullptr, *theta_step = nullptr;
};

/// `cddr workspace` for a platform: the two tension cases' figures and files.
void printPlatformWorkspace(const cddr::scenario::Scenario& s, const cddr::runner::WorkspaceMapResult& r,
                            const std::vector<std::string>& pngs) {
  std::printf("%s: platform, %d test wrenches (%g N in %d directions, each with M = +-%g N m)\n", s.name.c_str(),
              r.wrenches, r.force_N, r.directions, r.moment_Nm);
  for (const auto& f : r.maps) {
    char tensions[96];
    if (std::isfinite(f.max_tension_N)) std::snprintf(tensions, sizeof tensions, "T in [%g, %g] N", f.min_tension_N, f.max_tension_N);
    else std::snprintf(tensions, sizeof tensions, "T >= %g N, no upper limit", f.min_tension_N);
    std::printf("  %s (%s):\n", f.tensions.c_str(), tensions);
    std::printf("    at theta = %g deg: %d of %d grid points inside the base polygon are feasible (%.1f %%; "
                "the platform is inside the frame at %d)\n",
                r.theta_deg, f.feasible, f.inside, 100 * f.fraction, f.pose_inside);
    std::printf("    orientation range (largest |theta| with [-|theta|, |theta|] feasible, searched to %g deg in %g "
                "deg steps): mean %.2f deg, median %.2f deg over the %d points feasible at theta = 0 "
                "(%d reach %g deg)\n",
                r.theta_max_deg, r.theta_step_deg, f.range_mean_deg, f.range_median_deg, f.range_defined,
                f.range_at_max, r.theta_max_deg);
    std::printf("    %s\n", f.csv_path.c_str());
  }
  for (const std::string& png : pngs) std::printf("  %s\n", png.c_str());
  std::printf("  %s\n", r.summary_path.c_str());
}

/// `cddr workspace`: the wrench-feasible map of a scenario's robot.
int runWorkspace(WorkspaceArgs a) {
  try {
    if (a.theta->count() > 0) a.request.theta_deg = a.theta_deg;
    if (a.moment->count() > 0) a.request.moment_Nm = a.moment_Nm;
    if (a.theta_max->count() > 0) a.request.theta_max_deg = a.theta_max_deg;
    if (a.theta_step->count() > 0) a.request.theta_step_deg = a.theta_step_deg;
    const auto m = cddr::scenario::load(a.file, a.overrides);
    const auto& s = m.scenario;
    if (a.out_dir.empty()) a.out_dir = "out/" + s.name + "_workspace";
    const auto r = cddr::runner::writeWorkspaceMap(m, a.request, a.out_dir);
    if (r.platform) {
      printPlatformWorkspace(s, r, cddr::runner::writePlatformWorkspacePlots(s, r, a.out_dir));
      return 0;
    }
    std::ostringstream title;
    title << s.name << ": " << a.request.force_N << " N in " << a.request.directions << " directions, T in ["
          << s.allocator.limits.min_N << ", " << s.allocator.limits.max_N << "] N";
    std::vector<std::array<double, 2>> anchors;
    for (const auto& A : s.robot.anchors_m) anchors.push_back({A.x(), A.y()});
    const auto png = cddr::runner::renderModule().write_workspace_plot(a.out_dir, anchors, title.str(),
                                                                       cddr::render::PlotOptions{});
    std::printf("%s: %d of %d grid points inside the base polygon are feasible (%.1f %%)\n  %s\n  %s\n",
                s.name.c_str(), r.feasible, r.inside, 100 * r.fraction, r.csv_path.c_str(), png.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "cddr workspace: " << e.what() << "\n";
    return 2;
  }
}

/// `cddr report`: one comparison page across run folders.
int runReport(const ReportArgs& a) {
  try {
    const auto files = cddr::runner::renderModule().write_comparison_report(a.out, a.dirs);
    std::printf("comparison of %zu runs: %s\n", a.dirs.size(), files.front().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "cddr report: " << e.what() << "\n";
    return 2;
  }
}

/// `cddr run`: load, simulate (streaming the outputs), summarise, render.
int runScenarioCommand(RunArgs a) {
  using namespace cddr;
  scenario::Model model;
  try {
    model = scenario::load(a.file, a.overrides);
  } catch (const std::exception& e) {
    std::cerr << "cddr: " << e.what() << "\n";
    return 2;
  }
  const scenario::Scenario& s = model.scenario;
  for (const std::string& note : s.notes) std::cerr << "cddr: note: " << note << "\n";
  std::string& outDir = a.out_dir;
  if (outDir.empty()) outDir = "out/" + s.name;
  const double csvBytes = runner::estimatedCsvBytes(s);
  if (csvBytes > 1e9)
    std::fprintf(stderr,
                 "cddr: warning: timeseries.csv will take about %.1f GB (%.0f s at %g samples/s); "
                 "lower output.sample_hz to shrink it\n",
                 csvBytes / 1e9, s.simulation.duration_s, s.simulation.sample_hz);

  // The output folder is checked (and an earlier run's outputs removed)
  // before anything is simulated, so an unwritable --out loses no work.
  std::unique_ptr<runner::RunWriter> writer;
  try {
    writer = std::make_unique<runner::RunWriter>(outDir, s);
  } catch (const std::exception& e) {
    std::cerr << "cddr: --out " << outDir << ": " << e.what() << "\n";
    return 2;
  }

  // Progress: on a terminal a line rewritten in place; otherwise (a log, a
  // batch job) a plain line every 5 s of wall time. Both with an ETA from
  // the simulated-time rate so far.
  const bool tty = !a.quiet && isatty(STDERR_FILENO);
  const double duration = s.simulation.duration_s;
  const auto started = std::chrono::steady_clock::now();
  auto lastReport = started;
  auto progress = [&](const PlantSample& row) {
    if (!a.quiet) {
      const auto now = std::chrono::steady_clock::now();
      const double since = std::chrono::duration<double>(now - lastReport).count();
      if (since >= (a.progress_every >= 0 ? a.progress_every : tty ? 0.1 : 5.0)) {
        lastReport = now;
        const double wall = std::chrono::duration<double>(now - started).count();
        const double eta = row.t_s > 0 ? wall * (duration - row.t_s) / row.t_s : 0.0;
        if (tty)
          std::fprintf(stderr, "\r  %s: t = %.3f / %.3f s, %.0f s left   ", s.name.c_str(), row.t_s, duration, eta);
        else
          std::fprintf(stderr, "cddr: %s: t = %.3f / %.3f s (%.0f %%), %.0f s elapsed, about %.0f s left\n",
                       s.name.c_str(), row.t_s, duration, 100 * row.t_s / duration, wall, eta);
      }
    }
    return g_stop_signal.load() == 0;
  };

  // A signal from here on stops the run and keeps what it has (one that
  // comes during the pre-flight stops it at its first row).
  installStopHandlers();
  // The pre-flight check of the reference, before anything is simulated.
  PreflightReport pre;
  try {
    pre = runner::preflightScenario(model);
  } catch (const std::exception& e) {
    std::cerr << "cddr: " << a.file << ": cannot set up the run: " << e.what() << "\n";
    return 2;
  }
  if (a.strict_preflight && !pre.ok()) {
    printPreflight(pre, "cddr: ", " (--strict-preflight)");
    return 2;
  }
  printPreflight(pre, "cddr: warning: ", "; the run goes on (--strict-preflight stops it)");

  runner::RunOutput out;
  runner::RunOptions options;
  options.preflight = &pre;
  options.on_sample = progress;
  options.writer = writer.get();
  try {
    out = runner::runScenario(model, options);
  } catch (const std::invalid_argument& e) {
    std::cerr << "cddr: " << a.file << ": " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cddr: " << a.file << ": cannot set up the run: " << e.what() << "\n";
    return 2;
  }
  const bool interrupted = g_stop_signal.load() != 0;
  if (interrupted && !out.summary.completed) {
    const int sig = g_stop_signal.load();
    char buf[96];
    std::snprintf(buf, sizeof buf, "interrupted by %s at t = %.6g s", sig == SIGINT ? "SIGINT" : sig == SIGTERM ? "SIGTERM" : "a signal",
                  out.summary.failure_time_s);
    out.summary.failure = buf;
    out.summary.failure_kind = "interrupted";
  }
  if (tty) std::fprintf(stderr, "\r%70s\r", "");
  try {
    writer->finish(out);
  } catch (const std::exception& e) {
    std::cerr << "cddr: cannot write outputs to " << outDir << ": " << e.what() << "\n";
    return 1;
  }
  const auto& m = out.summary;
  std::printf("%s (%s plant): peak error %.2f mm at t = %.3f s, rms %.2f mm, final %.2f mm\n", s.name.c_str(),
              m.plant.c_str(), 1e3 * m.peak_error_m, m.t_peak_s, 1e3 * m.rms_error_m,
              1e3 * m.final_error_m);
  if (s.robot.platform)
    std::printf("  orientation: peak error %.3f deg, rms %.3f deg, final %.3f deg\n", m.peak_error_theta_rad * 180 / M_PI,
                m.rms_error_theta_rad * 180 / M_PI, m.final_error_theta_rad * 180 / M_PI);
  std::printf("  tensions %.2f .. %.2f N, torques %.3f .. %.3f N m, slack events %d (%.1f ms), allocator failures %d\n",
              m.min_tension_N, m.max_tension_N, m.min_torque_Nm, m.max_torque_Nm, m.slack_events,
              1e3 * m.slack_time_s, m.allocator_failures);
  if (m.preflight == "ok") std::printf("  pre-flight ok\n");
  else if (!m.preflight.empty()) std::printf("  pre-flight failed: %s\n", m.preflight_failure.c_str());
  if (m.saturated_samples > 0 || m.limited_samples > 0)
    std::printf("  motor torque at a limit in %d samples; acceleration cut back by the limits in %d samples "
                "(up to %.3g m/s^2)\n",
                m.saturated_samples, m.limited_samples, m.max_acceleration_shortfall_mps2);
  if (m.max_outside_m > 0)
    std::fprintf(stderr,
                 "cddr: warning: the end effector left the anchors' polygon: %.3f s outside, up to %.2f mm beyond "
                 "an edge (outside_time_s, max_outside_m in summary.json)\n",
                 m.outside_time_s, 1e3 * m.max_outside_m);
  std::printf("  wall time %.3f s (%.1fx real time)\n", m.wall_time_s, m.realtime_factor);
  std::printf("  results in %s/ (timeseries.csv, summary.json, scenario.yaml)\n", outDir.c_str());
  // An interrupted run writes its data but does not start rendering.
  if (!a.no_render && !interrupted && out.summary.end_time_s > 0) {
    cddr::render::RenderOptions ro;
    ro.video = !a.no_video;
    ro.keep_frames = a.keep_frames;
    if (tty)
      ro.progress = [](const std::string& stage, double f) {
        std::fprintf(stderr, "\r  rendering %s: %3.0f %%", stage.c_str(), 100 * f);
      };
    try {
      const auto r = runner::renderModule().render_run(outDir, ro);
      if (tty) std::fprintf(stderr, "\r%60s\r", "");
      if (!r.video_path.empty())
        std::printf("  video %s (%d frames, %.2f s to render)\n", r.video_path.c_str(), r.frames_written,
                    r.video_seconds_wall);
      if (!r.report_path.empty()) std::printf("  report %s (plots in %s/plots/)\n", r.report_path.c_str(), outDir.c_str());
    } catch (const std::exception& e) {
      std::cerr << "\ncddr: rendering failed: " << e.what() << "\n";
      out.summary.rendering = std::string("failed: ") + e.what();
      try {
        runner::writeSummary(outDir, out);
      } catch (const std::exception& w) {
        std::cerr << "cddr: cannot record the rendering failure in " << outDir << "/summary.json: " << w.what() << "\n";
      }
      if (m.completed) return 3;
    }
  }
  if (!m.completed) {
    std::fprintf(stderr, "cddr: run failed (%s): %s; outputs up to t = %.6g s are in %s/\n",
                 m.failure_kind.c_str(), m.failure.c_str(), m.failure_time_s, outDir.c_str());
    return 1;
  }
  return 0;
}

// ------------------------------------------------------------------- sweeps

struct SweepArgs {
  std::string file, out_dir, dir, backend = "local";
  std::string status_backend = "auto";  ///< `sweep status`: auto = slurm when DIR/slurm/job.json exists
  int jobs = 0, index = 0, count = 1;
  double case_timeout_s = 0;
  bool resume = false, no_render = false, quiet = false, dry_run = false, skip_completed = false;
  // --backend slurm
  std::string slurm_opt;
  int max_parallel = 0, chunk = 1;
  std::vector<std::string> setup_lines;
  bool wait = false;
  double poll_s = 10;
  std::vector<const CLI::Option*> local_only, slurm_only;  ///< options that belong to one backend
};

/// An option of the other backend is an error, not silently ignored.
bool optionsFitBackend(const SweepArgs& a) {
  const auto& wrong = a.backend == "slurm" ? a.local_only : a.slurm_only;
  for (const CLI::Option* o : wrong)
    if (o->count() > 0) {
      std::fprintf(stderr, "cddr sweep: %s does not apply to --backend %s%s\n", o->get_name().c_str(),
                   a.backend.c_str(),
                   o->get_name() == "--case-timeout" ? " (give Slurm a time limit: --slurm-opt \"--time=...\")" : "");
      return false;
    }
  return true;
}

/// `cddr sweep run-case`: cases of the plan in this process, each exactly
/// as `cddr run` runs it.
int runSweepCases(const SweepArgs& a) {
  installStopHandlers();
  const cddr::sweep::RunCaseFn run = [](const std::string& base, const std::vector<std::string>& overrides,
                                        const std::string& out, bool render) {
    RunArgs r;
    r.file = base;
    r.out_dir = out;
    r.overrides = overrides;
    r.quiet = true;
    r.no_render = !render;
    return runScenarioCommand(r);
  };
  try {
    return cddr::sweep::runCases(a.dir, a.index, a.count, run, [] { return g_stop_signal.load() != 0; },
                                 a.skip_completed);
  } catch (const std::exception& e) {
    std::cerr << "cddr sweep run-case: " << e.what() << "\n";
    return 2;
  }
}

/// For a Slurm sweep (DIR/slurm/job.json), what collect adds to the table:
/// the cases of tasks that Slurm reports failed and that left no folder
/// (runner::markFailedTasks), from Slurm's task states read once now. When
/// Slurm cannot be asked, a warning: those cases stay "missing".
std::function<void(cddr::sweep::SweepTable&)> slurmAmendment(const std::string& dir) {
  using namespace cddr::runner;
  if (!isSlurmSweep(dir)) return {};
  try {
    const SlurmJob job = loadSlurmJob(dir);
    const std::vector<TaskStatus> states = slurmTaskStates(std::filesystem::path(dir));
    return [states, chunk = job.chunk](cddr::sweep::SweepTable& t) { markFailedTasks(t, states, chunk); };
  } catch (const SlurmError& e) {
    std::fprintf(stderr,
                 "cddr sweep: warning: cannot read the Slurm job's task states, so the cases of failed tasks are "
                 "reported missing: %s\n",
                 e.what());
    return {};
  }
}

/// sweep.csv and sweep.json, the best/worst cases rendered, the plots and
/// report.html. Returns 0, or 3 when rendering failed (the tables stand).
int collectSweep(const std::string& dir, bool render, bool quiet) {
  using namespace cddr::sweep;
  const auto amend = slurmAmendment(dir);
  SweepTable table = collectTable(dir, amend);
  if (!render) return 0;
  int status = 0;
  const Plan plan = loadPlan(dir);
  const std::vector<int> chosen = selectForRendering(plan, table);
  try {
    for (int i : chosen) {
      if (table.rows[i].rendered) continue;  // by an earlier collect
      const std::string cdir = caseDir(dir, plan.cases[i].id);
      if (!quiet) std::fprintf(stderr, "cddr sweep: rendering case %s (%s %d by %s)\n", plan.cases[i].id.c_str(),
                               plan.render_mode.c_str(), plan.render_count, plan.render_by.c_str());
      cddr::render::RenderOptions ro;
      cddr::runner::renderModule().render_run(cdir, ro);
    }
    if (!chosen.empty()) table = collectTable(dir, amend);  // the rendered flags
    cddr::runner::renderModule().write_sweep_report(dir, cddr::render::PlotOptions{});
  } catch (const std::exception& e) {
    std::cerr << "cddr sweep: rendering failed: " << e.what() << "\n";
    status = 3;
  }
  return status;
}

void printSweepCounts(const cddr::sweep::SweepTable& t, const std::string& dir) {
  std::map<std::string, int> kinds;
  for (const auto& r : t.rows)
    if (r.status == "failed") ++kinds[r.failure_kind];
  std::string why;
  for (const auto& [k, n] : kinds) why += (why.empty() ? " (" : ", ") + k + " " + std::to_string(n);
  if (!why.empty()) why += ")";
  std::printf("%s: %zu cases: %d completed, %d failed%s, %d missing\n  %s/%s, %s/%s", t.name.c_str(), t.rows.size(),
              t.completed, t.failed, why.c_str(), t.missing, dir.c_str(), cddr::sweep::kSweepCsv.c_str(), dir.c_str(),
              cddr::sweep::kSweepJson.c_str());
  std::error_code ec;
  if (std::filesystem::exists(std::filesystem::path(dir) / cddr::sweep::kSweepReport, ec))
    std::printf(", %s/%s", dir.c_str(), cddr::sweep::kSweepReport.c_str());
  std::printf("\n");
}

/// collectSweep and the counts printed; `failed_or_missing` gets the number
/// of cases that did not complete. Returns collectSweep's status (0, or 3
/// when rendering failed).
int collectAndCount(const std::string& dir, bool render, bool quiet, int& failed_or_missing) {
  const int status = collectSweep(dir, render, quiet);
  const auto t = cddr::sweep::loadSweepJson((std::filesystem::path(dir) / cddr::sweep::kSweepJson).string());
  printSweepCounts(t, dir);
  failed_or_missing = t.failed + t.missing;
  return status;
}

/// Counts of Slurm tasks by state, "completed 5, running 1, pending 2".
std::string stateCounts(const std::map<std::string, int>& counts) {
  std::string s;
  for (const auto& [state, n] : counts) s += (s.empty() ? "" : ", ") + state + " " + std::to_string(n);
  return s.empty() ? "none" : s;
}

/// `--backend slurm`: submits the cases `todo` of the plan in DIR as a job
/// array (a resumed sweep: only the tasks whose chunk holds a case to run,
/// as an explicit --array list, each skipping its chunk's completed cases);
/// with --wait, waits for it and collects.
int submitSweep(const SweepArgs& a, const cddr::sweep::Plan& plan, const std::vector<int>& todo) {
  using namespace cddr::runner;
  const int cases = static_cast<int>(plan.cases.size());
  SlurmOptions so;
  so.sbatch_options = a.slurm_opt;
  so.max_parallel = a.max_parallel;
  so.chunk = a.chunk;
  so.setup_lines = a.setup_lines;
  std::vector<std::string> command = runCaseCommand(a.out_dir);
  const int allTasks = (cases + a.chunk - 1) / a.chunk;
  if (a.resume) {
    std::set<int> tasks;
    for (int i : todo) tasks.insert(i / a.chunk);
    if (static_cast<int>(tasks.size()) < allTasks) so.tasks.assign(tasks.begin(), tasks.end());
    command.push_back("--skip-completed");
  }
  std::string job;
  try {
    job = submitSlurmArray(a.out_dir, cases, so, command);
  } catch (const std::exception& e) {
    std::cerr << "cddr sweep: --backend slurm: " << e.what() << "\n";
    return 2;
  }
  const int tasks = so.tasks.empty() ? allTasks : static_cast<int>(so.tasks.size());
  std::printf("%s: submitted Slurm job array %s: %d task%s for %zu case%s (chunk %d)\n"
              "  follow it: cddr sweep status %s; when it has ended: cddr sweep collect %s\n"
              "  the tasks' output: %s/slurm/task_%s_<task>.out\n",
              plan.name.c_str(), job.c_str(), tasks, tasks == 1 ? "" : "s", todo.size(), todo.size() == 1 ? "" : "s",
              a.chunk, a.out_dir.c_str(), a.out_dir.c_str(), a.out_dir.c_str(), job.c_str());
  std::fflush(stdout);
  if (!a.wait) return 0;
  std::string last;
  const auto progress = [&](const std::vector<TaskStatus>& states) {
    std::map<std::string, int> counts;
    for (const TaskStatus& t : states) ++counts[taskStateName(t.state)];
    const std::string line = stateCounts(counts);
    if (!a.quiet && line != last)
      std::fprintf(stderr, "cddr sweep: Slurm job %s, %zu tasks: %s\n", job.c_str(), states.size(), line.c_str());
    last = line;
  };
  const auto start = std::chrono::steady_clock::now();
  try {
    waitForSlurmArray(a.out_dir, std::chrono::milliseconds(static_cast<long>(a.poll_s * 1000)), progress);
  } catch (const SlurmError& e) {
    std::cerr << "cddr sweep: --wait: " << e.what() << "\n  the job may still run: cddr sweep status "
              << a.out_dir << "\n";
    return 2;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  int bad = 0, status = 0;
  try {
    status = collectAndCount(a.out_dir, !a.no_render, a.quiet, bad);
  } catch (const std::exception& e) {
    std::cerr << "cddr sweep: collect: " << e.what() << "\n";
    return 2;
  }
  std::printf("  Slurm job %s ended %.2f s after its submission\n", job.c_str(), wall);
  return bad > 0 ? 1 : status;
}

/// `cddr sweep SWEEP.yaml`: load, expand and validate every case, write the
/// plan, run the cases with the local pool or submit them to Slurm, collect.
int runSweep(SweepArgs a) {
  using namespace cddr::sweep;
  if (!optionsFitBackend(a)) return 2;
  SweepFile sweep;
  std::vector<Case> cases;
  try {
    sweep = loadSweepFile(a.file);
    cases = expand(sweep);
    validateCases(sweep, cases);
  } catch (const std::exception& e) {
    std::cerr << "cddr sweep: " << e.what() << "\n";
    return 2;
  }
  if (a.dry_run) {
    std::printf("%s: %zu cases, every one loads and validates (nothing run)\n", sweep.name.c_str(), cases.size());
    return 0;
  }
  if (a.out_dir.empty()) a.out_dir = "out/" + sweep.name;
  Plan plan = makePlan(sweep, cases);
  if (a.no_render)
    for (auto& c : plan.cases) c.render = false;
  std::vector<int> todo;
  try {
    if (a.resume) {
      const Plan before = loadPlan(a.out_dir);
      bool same = before.base == plan.base && before.cases.size() == plan.cases.size();
      for (std::size_t i = 0; same && i < plan.cases.size(); ++i)
        same = before.cases[i].overrides == plan.cases[i].overrides;
      if (!same) {
        std::fprintf(stderr,
                     "cddr sweep: --resume: the cases of %s differ from those of %s/%s (the sweep file or its base "
                     "changed); run it into a new --out\n",
                     a.file.c_str(), a.out_dir.c_str(), kPlanFile.c_str());
        return 2;
      }
      todo = casesToRun(a.out_dir, before);
      if (!a.quiet)
        std::fprintf(stderr, "cddr sweep: --resume: %zu of %zu cases to run\n", todo.size(), before.cases.size());
    } else {
      startSweepFolder(a.out_dir, plan);
      for (const auto& c : plan.cases) todo.push_back(c.index);
    }
  } catch (const std::exception& e) {
    std::cerr << "cddr sweep: --out " << a.out_dir << ": " << e.what() << "\n";
    return 2;
  }
  if (a.backend == "slurm") {
    if (todo.empty()) {
      int bad = 0;
      std::printf("cddr sweep: --resume: every case completed; nothing submitted\n");
      try {
        return collectAndCount(a.out_dir, !a.no_render, a.quiet, bad);
      } catch (const std::exception& e) {
        std::cerr << "cddr sweep: collect: " << e.what() << "\n";
        return 2;
      }
    }
    return submitSweep(a, plan, todo);
  }
  LocalOptions lo;
  lo.jobs = a.jobs;
  lo.case_timeout_s = a.case_timeout_s;
  lo.quiet = a.quiet;
  LocalResult r;
  try {
    r = runLocal(a.out_dir, todo, lo);
  } catch (const std::exception& e) {
    std::cerr << "cddr sweep: " << e.what() << "\n";
    return 2;
  }
  int status = 0;
  try {
    status = collectSweep(a.out_dir, !a.no_render && !r.interrupted, a.quiet);
    printSweepCounts(loadSweepJson((std::filesystem::path(a.out_dir) / kSweepJson).string()), a.out_dir);
  } catch (const std::exception& e) {
    std::cerr << "cddr sweep: collect: " << e.what() << "\n";
    return 2;
  }
  std::printf("  %d cases run in %.2f s with %d workers%s\n", r.ran, r.wall_time_s, a.jobs > 0 ? a.jobs : coreCount(),
              r.interrupted ? " (interrupted: rerun with --resume)" : "");
  if (r.failed > 0 || r.interrupted) return 1;
  return status;
}

int runSweepCollect(const SweepArgs& a) {
  try {
    const int status = collectSweep(a.dir, !a.no_render, a.quiet);
    printSweepCounts(cddr::sweep::loadSweepJson((std::filesystem::path(a.dir) / cddr::sweep::kSweepJson).string()),
                     a.dir);
    return status;
  } catch (const std::exception& e) {
    std::cerr << "cddr sweep collect: " << e.what() << "\n";
    return 2;
  }
}

/// `cddr sweep status DIR`: the case folders' counts and, for a Slurm sweep,
/// the array's tasks and their cases by the state Slurm reports.
int runSweepStatus(const SweepArgs& a) {
  using namespace cddr::runner;
  cddr::sweep::SweepStatus st;
  try {
    st = cddr::sweep::localStatus(a.dir);
  } catch (const std::exception& e) {
    std::cerr << "cddr sweep status: " << e.what() << "\n";
    return 2;
  }
  std::printf("%s: %d cases: %d completed, %d failed, %d running, %d not run\n", a.dir.c_str(), st.cases,
              st.completed, st.failed, st.running, st.missing - st.running);
  const bool slurm = a.status_backend == "slurm" || (a.status_backend == "auto" && isSlurmSweep(a.dir));
  if (!slurm) return 0;
  try {
    const SlurmJob job = loadSlurmJob(a.dir);
    const std::vector<TaskStatus> states = slurmTaskStates(std::filesystem::path(a.dir));
    std::map<std::string, int> tasks, cases;
    for (const TaskStatus& t : states) {
      ++tasks[taskStateName(t.state)];
      const int first = t.task * job.chunk;
      cases[taskStateName(t.state)] += std::max(0, std::min(job.cases, first + job.chunk) - first);
    }
    std::printf("  Slurm job %s: %zu tasks (chunk %d): %s\n  their cases by task state: %s\n", job.job_id.c_str(),
                states.size(), job.chunk, stateCounts(tasks).c_str(), stateCounts(cases).c_str());
    return 0;
  } catch (const SlurmError& e) {
    std::cerr << "cddr sweep status: Slurm: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"cddr: planar cable-direct-driven robot simulator (Simbody plugin)"};
  app.require_subcommand(1);

  RunArgs runArgs;
  auto* run = app.add_subcommand("run", "Run a scenario file and write its results");
  run->add_option("scenario", runArgs.file, "Scenario YAML file")->required();
  run->add_option("--out,-o", runArgs.out_dir, "Output folder (default: out/<scenario name>)");
  run->add_option("--set", runArgs.overrides, "Override a scenario value, e.g. --set controller.kp=1000")
      ->allow_extra_args(false);
  run->add_flag("--quiet,-q", runArgs.quiet, "No progress line");
  run->add_option("--progress-every", runArgs.progress_every,
                  "Seconds of wall time between progress lines (default 0.1 on a terminal, else 5)")
      ->check(CLI::NonNegativeNumber);
  run->add_flag("--frames", runArgs.keep_frames, "Also keep the video frames as PNG files in DIR/frames/");
  run->add_flag("--no-video", runArgs.no_video, "Do not write DIR/video.mp4 (plots and report still made)");
  run->add_flag("--no-render", runArgs.no_render, "Only the time series and summary: no video, plots or report");
  run->add_flag("--strict-preflight", runArgs.strict_preflight,
                "A failing pre-flight check of the reference is an input error (exit 2) instead of a warning");
  CheckArgs checkArgs;
  auto* check = app.add_subcommand("check", "Load a scenario and run the pre-flight check of its reference alone");
  check->add_option("scenario", checkArgs.file, "Scenario YAML file")->required();
  check->add_option("--set", checkArgs.overrides, "Override a scenario value")->allow_extra_args(false);

  ReportArgs reportArgs;
  auto* report = app.add_subcommand("report", "Build one comparison page across run folders");
  report->add_option("runs", reportArgs.dirs, "Run folders written by `cddr run`")->required();
  report->add_option("--out,-o", reportArgs.out, "Folder of the comparison page (default: report)");

  WorkspaceArgs wsArgs;
  auto* workspace = app.add_subcommand(
      "workspace",
      "Map where a set of forces can be produced with the allocator's tension limits (a platform: wrenches "
      "{F; +-M} at --theta, and the orientation range at each point, with the limits and with T >= T_min only)");
  workspace->add_option("scenario", wsArgs.file, "Scenario YAML file (robot and allocator limits)")->required();
  workspace->add_option("--out,-o", wsArgs.out_dir, "Output folder (default: out/<scenario name>_workspace)");
  workspace->add_option("--set", wsArgs.overrides, "Override a scenario value")->allow_extra_args(false);
  workspace->add_option("--force", wsArgs.request.force_N, "Magnitude of each force, N (default 10)");
  workspace->add_option("--directions", wsArgs.request.directions, "Number of force directions (default 8)");
  workspace->add_option("--grid", wsArgs.request.grid, "Grid points per axis (default 101)");
  wsArgs.theta = workspace->add_option("--theta", wsArgs.theta_deg,
                                       "A platform: orientation of the feasible map, deg (default 0)");
  wsArgs.moment = workspace->add_option(
      "--moment", wsArgs.moment_Nm, "A platform: moment M of the test wrenches {F; +M} and {F; -M}, N m (default 0.2)");
  wsArgs.theta_max = workspace->add_option(
      "--theta-max", wsArgs.theta_max_deg, "A platform: bound of the orientation-range search, deg (default 90)");
  wsArgs.theta_step = workspace->add_option(
      "--theta-step", wsArgs.theta_step_deg, "A platform: step of the orientation-range search, deg (default 1)");

  SweepArgs sweepArgs;
  auto* sweep = app.add_subcommand("sweep", "Run many cases of a base scenario from a sweep file, and collect them");
  sweep->add_option("sweep_file", sweepArgs.file, "Sweep YAML file");
  sweep->add_option("--out,-o", sweepArgs.out_dir, "Sweep folder (default: out/<sweep name>)");
  sweep->add_option("--jobs,-j", sweepArgs.jobs, "Worker processes (default: the number of cores)")
      ->check(CLI::PositiveNumber);
  sweep->add_option("--case-timeout", sweepArgs.case_timeout_s,
                    "Kill a case running longer than this many seconds (failure_kind timeout)")
      ->check(CLI::PositiveNumber);
  sweep->add_flag("--resume", sweepArgs.resume, "Run only the cases of --out that did not complete");
  sweep->add_flag("--no-render", sweepArgs.no_render, "No case rendered, no plots and no report.html");
  sweep->add_flag("--quiet,-q", sweepArgs.quiet, "No progress output");
  sweep->add_flag("--dry-run", sweepArgs.dry_run, "Load, expand and validate every case; run and write nothing");
  sweep->add_option("--backend", sweepArgs.backend, "Where the cases run: local (default) or slurm")
      ->check(CLI::IsMember({"local", "slurm"}));
  sweepArgs.local_only = {sweep->get_option("--jobs"), sweep->get_option("--case-timeout")};
  sweepArgs.slurm_only = {
      sweep->add_option("--slurm-opt", sweepArgs.slurm_opt,
                        "Slurm: sbatch options, e.g. \"--partition=short --time=00:10:00 --mem=2G\""),
      sweep->add_option("--max-parallel", sweepArgs.max_parallel, "Slurm: at most K array tasks at once")
          ->check(CLI::PositiveNumber),
      sweep->add_option("--chunk", sweepArgs.chunk, "Slurm: cases per array task (default 1)")
          ->check(CLI::PositiveNumber),
      sweep->add_option("--setup-line", sweepArgs.setup_lines,
                        "Slurm: a shell line each task runs first, e.g. \"module load gcc/12\" (repeatable)")
          ->allow_extra_args(false),
      sweep->add_flag("--wait", sweepArgs.wait, "Slurm: wait until the array has ended, then collect"),
      sweep->add_option("--poll", sweepArgs.poll_s, "Slurm --wait: seconds between polls of Slurm (default 10)")
          ->check(CLI::PositiveNumber)};
  auto* runCase = sweep->add_subcommand("run-case", "Run cases of a sweep folder's plan in this process (a worker)");
  runCase->add_option("dir", sweepArgs.dir, "Sweep folder (with sweep_plan.json)")->required();
  runCase->add_option("--index", sweepArgs.index, "First case")->required()->check(CLI::NonNegativeNumber);
  runCase->add_option("--count", sweepArgs.count, "Number of cases (default 1)")->check(CLI::PositiveNumber);
  runCase->add_flag("--skip-completed", sweepArgs.skip_completed,
                    "Leave the cases that already have a completed folder (a resumed Slurm chunk)");
  auto* collect = sweep->add_subcommand("collect", "Write sweep.csv, sweep.json, the plots and report.html");
  collect->add_option("dir", sweepArgs.dir, "Sweep folder")->required();
  collect->add_flag("--no-render", sweepArgs.no_render, "Only sweep.csv and sweep.json");
  collect->add_flag("--quiet,-q", sweepArgs.quiet, "No progress output");
  auto* status = sweep->add_subcommand("status", "Count the completed, failed, running and missing cases");
  status->add_option("dir", sweepArgs.dir, "Sweep folder")->required();
  status->add_option("--backend", sweepArgs.status_backend,
                     "auto (default: slurm when DIR/slurm/job.json exists), local (the case folders only) or slurm")
      ->check(CLI::IsMember({"auto", "local", "slurm"}));
  sweep->require_subcommand(0, 1);

  // Bad arguments exit 2, as a rejected scenario does (CLI11's own codes
  // are 100 and up); --help exits 0.
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return e.get_exit_code() == 0 ? 0 : 2;
  }
  if (runCase->parsed()) return runSweepCases(sweepArgs);
  if (collect->parsed()) return runSweepCollect(sweepArgs);
  if (status->parsed()) return runSweepStatus(sweepArgs);
  if (sweep->parsed()) {
    if (sweepArgs.file.empty()) {
      std::fprintf(stderr, "cddr sweep: give a sweep file (or one of run-case, collect, status); see --help\n");
      return 2;
    }
    return runSweep(sweepArgs);
  }
  if (workspace->parsed()) return runWorkspace(wsArgs);
  if (check->parsed()) return runCheck(checkArgs);
  if (report->parsed()) return runReport(reportArgs);
  return runScenarioCommand(runArgs);
}
