// `cddr sweep`: many cases of a base scenario from a sweep file, run with
// the local pool or as a Slurm job array, then collected; and its own
// subcommands run-case (a worker), collect and status.
//
// Exit status: 0 every case completed; 1 a case failed or the sweep was
// interrupted; 2 the sweep file or a case was rejected (nothing ran; with
// --backend slurm also: sbatch refused the array, or Slurm became
// unreachable during --wait); 3 the cases ran but the plots or a case's
// rendering failed. `--backend slurm` without --wait: 0 once the array is
// submitted.
#include "commands.hpp"
#include "console.hpp"
#include "render_module.hpp"
#include "sweep.hpp"
#include "sweep_local.hpp"
#include "sweep_slurm.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <set>

namespace cddr::cli {
namespace {

struct SweepArgs {
  std::string file, out_dir, dir, backend = "local";
  std::string status_backend = "auto";  ///< `sweep status`: auto = slurm when DIR/slurm/job.json exists
  int jobs = 0, index = 0, count = 1;
  double case_timeout_s = 0;
  bool resume = false, no_render = false, quiet = false, dry_run = false, skip_completed = false, force = false;
  const CLI::Option* out_option = nullptr;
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
    r.force = true;  // the case's temporary folder is the sweep's, holding only its cddr.log
    return runScenarioCommand(r);
  };
  try {
    return cddr::sweep::runCases(a.dir, a.index, a.count, run, [] { return stopSignal() != 0; },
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
  std::vector<Plan::Input> inputs;
  try {
    sweep = loadSweepFile(a.file);
    cases = expand(sweep);
    inputs = hashInputs(validateCases(sweep, cases));
  } catch (const std::exception& e) {
    std::cerr << "cddr sweep: " << e.what() << "\n";
    return 2;
  }
  if (a.dry_run) {
    std::printf("%s: %zu cases, every one loads and validates (nothing run)\n", sweep.name.c_str(), cases.size());
    return 0;
  }
  if (a.out_dir.empty() && a.out_option->count() == 0) a.out_dir = "out/" + sweep.name;
  // The folder is the sweep's for its lifetime (runner::OutputFolder): one
  // sweep at a time, and nothing in it that no sweep wrote is touched.
  std::unique_ptr<cddr::runner::OutputFolder> folder;
  try {
    folder = std::make_unique<cddr::runner::OutputFolder>(a.out_dir, cddr::runner::FolderKind::Sweep, sweepOutputs(),
                                                          a.force);
  } catch (const std::exception& e) {
    std::cerr << "cddr sweep: " << e.what() << "\n";
    return 2;
  }
  Plan plan = makePlan(sweep, cases);
  plan.inputs = inputs;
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
      // The same overrides of changed files are other cases: the files the
      // cases were resolved from must be those the plan recorded, byte for byte.
      const std::string changed = before.inputs.empty()
                                      ? "the plan records no input files (an older cddr wrote it)"
                                      : changedInput(before.inputs, plan.inputs);
      if (!changed.empty()) {
        std::fprintf(stderr,
                     "cddr sweep: --resume: %s since %s/%s was written, so its completed cases are not those of "
                     "this sweep; run it into a new --out (or without --resume)\n",
                     changed.c_str(), a.out_dir.c_str(), kPlanFile.c_str());
        return 2;
      }
      todo = casesToRun(a.out_dir, before);
      if (!a.quiet)
        std::fprintf(stderr, "cddr sweep: --resume: %zu of %zu cases to run\n", todo.size(), before.cases.size());
    } else {
      startSweepFolder(*folder, plan);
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
  try {
    folder->seal();
  } catch (const std::exception& e) {
    std::cerr << "cddr sweep: " << e.what() << "\n";
  }
  if (r.failed > 0 || r.interrupted) return 1;
  return status;
}

int runSweepCollect(const SweepArgs& a) {
  try {
    // The sweep's folder, held while collecting (not while a sweep runs in it).
    cddr::runner::OutputFolder folder(a.dir, cddr::runner::FolderKind::Sweep, cddr::sweep::sweepOutputs(), false);
    const int status = collectSweep(a.dir, !a.no_render, a.quiet);
    folder.seal();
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

std::vector<Subcommand> addSweep(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  auto* sweep = app.add_subcommand("sweep", "Run many cases of a base scenario from a sweep file, and collect them");
  sweep->add_option("sweep_file", args->file, "Sweep YAML file");
  args->out_option = sweep->add_option("--out,-o", args->out_dir,
                                       "Sweep folder (default: out/<sweep name>); a non-empty folder must hold an "
                                       "earlier sweep's outputs (its " + cddr::sweep::kSweepManifest + ")");
  sweep->add_flag("--force", args->force,
                  "Write into a non-empty folder that holds no earlier sweep's outputs (none of its files is removed)");
  sweep->add_option("--jobs,-j", args->jobs, "Worker processes (default: the number of cores)")
      ->check(positiveNumber());
  sweep->add_option("--case-timeout", args->case_timeout_s,
                    "Kill a case running longer than this many seconds (failure_kind timeout)")
      ->check(positiveNumber());
  sweep->add_flag("--resume", args->resume, "Run only the cases of --out that did not complete");
  sweep->add_flag("--no-render", args->no_render, "No case rendered, no plots and no report.html");
  sweep->add_flag("--quiet,-q", args->quiet, "No progress output");
  sweep->add_flag("--dry-run", args->dry_run, "Load, expand and validate every case; run and write nothing");
  sweep->add_option("--backend", args->backend, "Where the cases run: local (default) or slurm")
      ->check(CLI::IsMember({"local", "slurm"}));
  args->local_only = {sweep->get_option("--jobs"), sweep->get_option("--case-timeout")};
  args->slurm_only = {
      sweep->add_option("--slurm-opt", args->slurm_opt,
                        "Slurm: sbatch options, e.g. \"--partition=short --time=00:10:00 --mem=2G\""),
      sweep->add_option("--max-parallel", args->max_parallel, "Slurm: at most K array tasks at once")
          ->check(positiveNumber()),
      sweep->add_option("--chunk", args->chunk, "Slurm: cases per array task (default 1)")
          ->check(positiveNumber()),
      sweep->add_option("--setup-line", args->setup_lines,
                        "Slurm: a shell line each task runs first, e.g. \"module load gcc/12\" (repeatable)")
          ->allow_extra_args(false),
      sweep->add_flag("--wait", args->wait, "Slurm: wait until the array has ended, then collect"),
      sweep->add_option("--poll", args->poll_s, "Slurm --wait: seconds between polls of Slurm (default 10)")
          ->check(positiveNumber())};
  auto* runCase = sweep->add_subcommand("run-case", "Run cases of a sweep folder's plan in this process (a worker)");
  runCase->add_option("dir", args->dir, "Sweep folder (with sweep_plan.json)")->required();
  runCase->add_option("--index", args->index, "First case")->required()->check(nonNegativeNumber());
  runCase->add_option("--count", args->count, "Number of cases (default 1)")->check(positiveNumber());
  runCase->add_flag("--skip-completed", args->skip_completed,
                    "Leave the cases that already have a completed folder (a resumed Slurm chunk)");
  auto* collect = sweep->add_subcommand("collect", "Write sweep.csv, sweep.json, the plots and report.html");
  collect->add_option("dir", args->dir, "Sweep folder")->required();
  collect->add_flag("--no-render", args->no_render, "Only sweep.csv and sweep.json");
  collect->add_flag("--quiet,-q", args->quiet, "No progress output");
  auto* status = sweep->add_subcommand("status", "Count the completed, failed, running and missing cases");
  status->add_option("dir", args->dir, "Sweep folder")->required();
  status->add_option("--backend", args->status_backend,
                     "auto (default: slurm when DIR/slurm/job.json exists), local (the case folders only) or slurm")
      ->check(CLI::IsMember({"auto", "local", "slurm"}));
  sweep->require_subcommand(0, 1);
  const std::shared_ptr<SweepArgs> a = args;
  return {{runCase, [a] { return runSweepCases(*a); }},
          {collect, [a] { return runSweepCollect(*a); }},
          {status, [a] { return runSweepStatus(*a); }},
          {sweep, [a] {
             if (a->file.empty()) {
               std::fprintf(stderr, "cddr sweep: give a sweep file (or one of run-case, collect, status); see --help\n");
               return 2;
             }
             return runSweep(*a);
           }}};
}

}  // namespace cddr::cli
