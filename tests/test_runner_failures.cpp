// Runs that fail part-way or are stopped by a signal, the run-output contract
// from writer to reader, and the CLI's exits on unusable input.

#include "runner_test_support.hpp"

namespace cddr {
namespace {

using namespace cddr::runner_test;

// ------------------------------------------------ runs that fail part-way

scenario::Model reducedScenario(const std::vector<std::string>& more) {
  std::vector<std::string> o = {"allocator.method=exact", "simulation.model=reduced"};
  o.insert(o.end(), more.begin(), more.end());
  return scenario::load(sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml", o);
}

int csvRows(const fs::path& file) {
  std::ifstream csv(file);
  std::string line;
  int rows = -1;  // the header
  while (std::getline(csv, line)) ++rows;
  return rows;
}

TEST(RunnerFailures, AllocatorInfeasibleForTooLongStopsAndSaysWhen) {
  // A tension ceiling of 1.2 N cannot hold the circle: every allocation is
  // Infeasible, so the run stops after kMaxConsecutiveAllocatorFailures + 1.
  const auto out = runner::runScenario(reducedScenario({"allocator.max_tension=1.2"}));
  EXPECT_FALSE(out.summary.completed);
  EXPECT_EQ(out.summary.failure_kind, "allocator_infeasible");
  EXPECT_THAT(out.summary.failure, HasSubstr("consecutive samples"));
  ASSERT_EQ(out.result.samples.size(), static_cast<size_t>(runner::kMaxConsecutiveAllocatorFailures + 1));
  EXPECT_DOUBLE_EQ(out.summary.failure_time_s, out.result.samples.back().t_s);
  EXPECT_NEAR(out.summary.failure_time_s, 0.1, 1e-9);

  const fs::path dir = freshDir("infeasible");
  runner::writeOutputs(dir.string(), out);
  EXPECT_EQ(csvRows(dir / "timeseries.csv"), runner::kMaxConsecutiveAllocatorFailures + 1);
  const auto j = nlohmann::json::parse(readFile(dir / "summary.json"));
  EXPECT_FALSE(j["completed"].get<bool>());
  EXPECT_EQ(j["failure_kind"], "allocator_infeasible");
  EXPECT_NEAR(j["failure_time_s"].get<double>(), 0.1, 1e-9);
  EXPECT_THAT(j["failure"].get<std::string>(), HasSubstr("consecutive"));
  fs::remove_all(dir);
}

TEST(RunnerFailures, CallerStopIsRecordedWithItsTime) {
  const auto out = runner::runScenario(reducedScenario({"simulation.duration=1"}),
                                       [](const PlantSample& row) { return row.t_s < 0.02 - 1e-9; });
  EXPECT_FALSE(out.summary.completed);
  EXPECT_EQ(out.summary.failure_kind, "stopped");
  EXPECT_NEAR(out.summary.failure_time_s, 0.02, 1e-9);
  EXPECT_EQ(out.result.samples.size(), 21u);
}

TEST(RunnerFailures, CompletedRunHasNoFailureFields) {
  const auto out = runner::runScenario(reducedScenario({"simulation.duration=0.01"}));
  EXPECT_TRUE(out.summary.completed) << out.summary.failure;
  EXPECT_EQ(out.summary.failure_kind, "");
  const auto j = nlohmann::json::parse(runner::summaryJson(out));
  EXPECT_FALSE(j.contains("failure_time_s"));
}

TEST(RunnerFaults, ExtremeGainFinishesOrIsFlagged) {
  // kp = 1e9 N/m with the paper's kd: the loader accepts it; the run must
  // either finish with finite figures or stop flagged, keeping its samples.
  for (const char* model : {"reduced", "simbody"}) {
    const auto out = runner::runScenario(
        reducedScenario({std::string("simulation.model=") + model, "controller.kp=1e9", "simulation.duration=0.05"}));
    ASSERT_FALSE(out.result.samples.empty()) << model;
    if (out.summary.completed) {
      EXPECT_TRUE(std::isfinite(out.summary.peak_error_m)) << model;
    } else {
      EXPECT_THAT(out.summary.failure_kind, ::testing::AnyOf("integrator", "non_finite", "allocator_infeasible"))
          << model << ": " << out.summary.failure;
      EXPECT_FALSE(out.summary.failure.empty()) << model;
    }
    RecordProperty(std::string("kp1e9_") + model,
                   out.summary.completed ? "completed" : out.summary.failure_kind + ": " + out.summary.failure);
  }
}

TEST(RunnerFaults, SingularInitialPositionBypassingTheLoaderIsRejectedOrFlagged) {
  // The loader rejects an initial position on an anchor (test_scenario:
  // ScenarioFaults.InitialPositionOnAnAnchorIsRejected); a Scenario built in
  // code can still ask for it: the runner must not crash or hang.
  for (const char* model : {"reduced", "simbody"}) {
    auto s = reducedScenario({std::string("simulation.model=") + model, "simulation.duration=0.05"});
    s.scenario.simulation.initial_position_m = s.scenario.robot.anchors_m[0];
    try {
      const auto out = runner::runScenario(s);
      if (!out.summary.completed) {
        EXPECT_FALSE(out.summary.failure.empty()) << model;
      }
      RecordProperty(std::string("on_anchor_") + model,
                     out.summary.completed ? "completed" : out.summary.failure_kind + ": " + out.summary.failure);
    } catch (const std::invalid_argument& e) {
      RecordProperty(std::string("on_anchor_") + model, std::string("rejected: ") + e.what());
    }
  }
}

TEST(Cli, RunFailingPartWayExits1AndKeepsItsOutputs) {
  const fs::path dir = freshDir("cli_fail");
  std::string out;
  const int rc = runCli("run " + sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml --out " +
                            dir.string() + " --set allocator.method=exact --set simulation.model=reduced"
                            " --set allocator.max_tension=1.2 --no-render --quiet",
                        out);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_THAT(out, HasSubstr("run failed (allocator_infeasible)"));
  EXPECT_EQ(csvRows(dir / "timeseries.csv"), runner::kMaxConsecutiveAllocatorFailures + 1);
  const auto j = nlohmann::json::parse(readFile(dir / "summary.json"));
  EXPECT_FALSE(j["completed"].get<bool>());
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_NE(e.path().extension(), ".part");
  fs::remove_all(dir);
}

TEST(Cli, ZeroDurationIsRejectedWithExit2) {
  std::string out;
  EXPECT_EQ(runCli("run " + sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml"
                   " --set simulation.duration=0 --quiet --no-render", out), 2);
  EXPECT_THAT(out, HasSubstr("simulation.duration: must be > 0"));
}

/// Starts build/cddr with `args` (no shell), output to `log`; returns its pid.
pid_t spawnCli(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    FILE* f = std::freopen(log.c_str(), "w", stdout);
    if (f) ::dup2(::fileno(stdout), 2);
    std::vector<char*> argv{const_cast<char*>(CDDR_BINARY)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(CDDR_BINARY, argv.data());
    ::_exit(127);
  }
  return pid;
}

/// Waits up to `seconds` for pid; the exit status, or -1 (killed, timed out).
int waitCli(pid_t pid, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (std::chrono::steady_clock::now() < end) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return -1;
}

void expectInterruptedBy(int sig, const char* name) {
  const fs::path dir = freshDir(std::string("sig") + name);
  fs::create_directories(dir);
  const fs::path log = dir.string() + ".log";
  const pid_t pid = spawnCli({"run", sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml", "--out",
                              dir.string(), "--set", "simulation.duration=100", "--set", "allocator.method=exact",
                              "--no-render", "--quiet"},
                             log);
  ASSERT_GT(pid, 0);
  // Signal once the run is writing rows (a fixed delay would race with the
  // start-up and the pre-flight on a slow or instrumented build).
  const fs::path part = dir / (runfiles::kTimeSeries + ".part");
  for (int i = 0; i < 3000 && csvRows(part) < 3; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  ::kill(pid, sig);
  const int rc = waitCli(pid, 60);
  const std::string out = readFile(log);
  EXPECT_EQ(rc, 1) << out;
  EXPECT_THAT(out, HasSubstr(std::string("interrupted by ") + name));
  const int rows = csvRows(dir / "timeseries.csv");
  EXPECT_GT(rows, 1) << "the samples up to the signal are kept";
  EXPECT_LT(rows, 100001) << "it stopped before the end";
  const auto j = nlohmann::json::parse(readFile(dir / "summary.json"));
  EXPECT_FALSE(j["completed"].get<bool>());
  EXPECT_EQ(j["failure_kind"], "interrupted");
  EXPECT_THAT(j["failure"].get<std::string>(), HasSubstr(std::string("interrupted by ") + name));
  EXPECT_GT(j["failure_time_s"].get<double>(), 0.0);
  EXPECT_NEAR(j["failure_time_s"].get<double>(), j["duration_s"].get<double>(), 1e-9);
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_NE(e.path().extension(), ".part");
  fs::remove_all(dir);
  fs::remove(log);
}

TEST(Cli, SigintStopsTheRunAndKeepsItsOutputs) { expectInterruptedBy(SIGINT, "SIGINT"); }
TEST(Cli, SigtermStopsTheRunAndKeepsItsOutputs) { expectInterruptedBy(SIGTERM, "SIGTERM"); }


// ----------------------------------------- the run-output contract, end to end

/// A row whose every value is distinct, so a column read from the wrong
/// place cannot pass.
PlantSample distinctRow(int n, double t) {
  PlantSample r;
  r.t_s = t;
  double v = 1.0;
  auto next = [&] { return v += 0.125; };
  r.X = Vec2(next(), next());
  r.Xd = Vec2(next(), next());
  r.ref.X = Vec2(next(), next());
  r.ref.Xd = Vec2(next(), next());
  r.ref.Xdd = Vec2(next(), next());
  r.control.t_s = next();
  r.control.X_hat = Vec2(next(), next());
  r.control.ref.X = Vec2(next(), next());
  r.control.error = Vec2(next(), next());
  r.control.F_V = Vec2(next(), next());
  r.control.acceleration_shortfall_mps2 = next();
  r.control.saturated = true;
  r.control.status = AllocationStatus::Optimal;
  r.tension_N = r.control.tension_cmd_N = r.control.tau_Nm = r.beta_rad = r.betad_radps = VecN(n);
  for (int i = 0; i < n; ++i) {
    r.control.tension_cmd_N[i] = next();
    r.tension_N[i] = next();
    r.control.tau_Nm[i] = next();
    r.beta_rad[i] = next();
    r.betad_radps[i] = next();
  }
  r.slack.assign(n, 0);
  r.slack[1] = 1;
  return r;
}

/// What the writer must have put in column c of `row`, derived here from the
/// row's fields (not through the writer's own mapping).
double expectedValue(const runfiles::ColumnRef& c, const PlantSample& r) {
  using Col = runfiles::Column;
  using CableCol = runfiles::CableColumn;
  if (c.per_cable) {
    const int i = c.cable - 1;
    const std::map<CableCol, double> cable = {{CableCol::TensionCmd, r.control.tension_cmd_N[i]},
                                         {CableCol::Tension, r.tension_N[i]},
                                         {CableCol::Torque, r.control.tau_Nm[i]},
                                         {CableCol::Angle, r.beta_rad[i]},
                                         {CableCol::Rate, r.betad_radps[i]},
                                         {CableCol::Slack, double(r.slack[i])}};
    return cable.at(c.cable_column);
  }
  const std::map<Col, double> scalar = {
      {Col::Time, r.t_s}, {Col::X, r.X.x()}, {Col::Y, r.X.y()}, {Col::Vx, r.Xd.x()}, {Col::Vy, r.Xd.y()},
      {Col::XR, r.ref.X.x()}, {Col::YR, r.ref.X.y()}, {Col::VxR, r.ref.Xd.x()}, {Col::VyR, r.ref.Xd.y()},
      {Col::Ex, r.ref.X.x() - r.X.x()}, {Col::Ey, r.ref.X.y() - r.X.y()}, {Col::XRdd, r.ref.Xdd.x()},
      {Col::YRdd, r.ref.Xdd.y()}, {Col::FVx, r.control.F_V.x()}, {Col::FVy, r.control.F_V.y()},
      {Col::CtrlTime, r.control.t_s}, {Col::XHat, r.control.X_hat.x()}, {Col::YHat, r.control.X_hat.y()},
      {Col::CtrlXR, r.control.ref.X.x()}, {Col::CtrlYR, r.control.ref.X.y()},
      {Col::CtrlEx, r.control.error.x()}, {Col::CtrlEy, r.control.error.y()}, {Col::AllocOk, 1.0},
      {Col::Saturated, 1.0}, {Col::AccelShortfall, r.control.acceleration_shortfall_mps2}};
  return scalar.at(c.column);
}

TEST(Outputs, EveryColumnGoesFromTheWriterToTheReader) {
  // The runner's writer and the renderer's reader share the contract of
  // run_files.hpp; every column of it, under both readings of F_V, must come
  // back with its value. %.10g keeps 10 significant digits: 1e-9 relative.
  for (const char* reading : {"force", "torque"}) {
    for (int n : {3, 5}) {
      const auto s = scenario::parse("", "contract",
                                             {"robot.cables=" + std::to_string(n), std::string("controller.virtual_input=") + reading});
      const fs::path dir = freshDir(std::string("contract_") + reading);
      runner::RunOutput run;
      run.scenario = s.scenario;
      run.scene = scenario::describe(s);
      run.result.samples = {distinctRow(n, 0.0), distinctRow(n, 0.5)};
      run.summary.end_time_s = 0.5;
      runner::writeOutputs(dir.string(), run);
      const auto ts = render::TimeSeries::load((dir / runfiles::kTimeSeries).string());
      EXPECT_EQ(ts.numCables(), n);
      EXPECT_EQ(ts.torqueReading(), std::string(reading) == "torque");
      const auto columns = runfiles::layout(n);
      EXPECT_EQ(ts.columnNames().size(), columns.size()) << "no column outside the contract";
      for (const auto& c : columns) {
        const std::string name = runfiles::columnName(c, ts.torqueReading());
        ASSERT_TRUE(ts.hasColumn(name)) << name;
        for (size_t k = 0; k < 2; ++k) {
          const double expected = expectedValue(c, run.result.samples[k]);
          EXPECT_NEAR(ts.column(name)[k], expected, 1e-9 * std::abs(expected))
              << reading << ", " << n << " cables, column " << name << ", row " << k;
        }
      }
      fs::remove_all(dir);
    }
  }
}

TEST(Outputs, AStreamedRunWritesWhatAKeptRunWrites) {
  // RunOptions::writer streams the rows to disk and keeps none; the files
  // and the summary are those of the run that kept its rows.
  const auto s = shortPaperScenario(0.2);
  const fs::path kept = freshDir("kept"), streamed = freshDir("streamed");
  const auto a = runner::runScenario(s);
  runner::writeOutputs(kept.string(), a);
  runner::RunWriter writer(streamed.string(), s.scenario);
  runner::RunOptions options;
  options.writer = &writer;
  const auto b = runner::runScenario(s, options);
  writer.finish(b);
  EXPECT_TRUE(b.result.samples.empty()) << "a streamed run keeps no rows";
  EXPECT_EQ(readFile(kept / runfiles::kTimeSeries), readFile(streamed / runfiles::kTimeSeries));
  EXPECT_EQ(summaryWithoutWallTime(kept / runfiles::kSummary), summaryWithoutWallTime(streamed / runfiles::kSummary));
  fs::remove_all(kept);
  fs::remove_all(streamed);
}

TEST(Outputs, ANewRunRemovesWhatAnEarlierRunLeft) {
  // An earlier run's report, video, plots and frames would describe another
  // run beside the new CSV; the user's own files stay.
  const fs::path dir = freshDir("stale");
  fs::create_directories(dir / runfiles::kPlots);
  fs::create_directories(dir / runfiles::kFrames);
  for (const fs::path& f : {dir / runfiles::kReport, dir / runfiles::kVideo, dir / runfiles::kPlots / "old.png",
                           dir / runfiles::kFrames / "frame_000.png", dir / "notes.txt"})
    std::ofstream(f) << "old";
  // The earlier run's manifest lists what it wrote (runner::OutputFolder).
  std::ofstream(dir / runfiles::kRunManifest) << nlohmann::json{{"kind", "run"}, {"files", runfiles::runOutputs()}};
  runner::writeOutputs(dir.string(), runner::runScenario(shortPaperScenario(0.01)));
  for (const std::string& gone : {runfiles::kReport, runfiles::kVideo, runfiles::kPlots, runfiles::kFrames})
    EXPECT_FALSE(fs::exists(dir / gone)) << gone << " of the earlier run is still there";
  EXPECT_TRUE(fs::is_regular_file(dir / "notes.txt")) << "a file that is not a run output must stay";
  EXPECT_TRUE(fs::is_regular_file(dir / runfiles::kTimeSeries));
  fs::remove_all(dir);
}

TEST(Cli, ANoRenderRunIntoARenderedFolderLeavesNoOldReport) {
  const fs::path dir = freshDir("cli_stale");
  const std::string run = "run " + sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml --out " + dir.string() +
                          " --set allocator.method=exact --set simulation.duration=0.05 --quiet";
  std::string out;
  ASSERT_EQ(runCli(run + " --no-video --set controller.kp=2000", out), 0) << out;
  ASSERT_TRUE(fs::is_regular_file(dir / runfiles::kReport)) << out;
  ASSERT_EQ(runCli(run + " --no-render --set controller.kp=500", out), 0) << out;
  EXPECT_FALSE(fs::exists(dir / runfiles::kReport)) << "the old report (K_P = 2000) survived the new run";
  EXPECT_FALSE(fs::exists(dir / runfiles::kPlots));
  fs::remove_all(dir);
}

TEST(Cli, AnUnusableOutIsRejectedBeforeSimulating) {
  // --out naming a file, or a folder under a file: exit 2 and no simulation
  // (no summary line); before, the run simulated first and lost its results.
  const fs::path file = freshDir("out_is_a_file");
  std::ofstream(file) << "not a folder";
  for (const fs::path& out : {file, file / "sub"}) {
    std::string text;
    const int rc = runCli("run " + sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml --out " + out.string() +
                              " --set allocator.method=exact --quiet",
                          text);
    EXPECT_EQ(rc, 2) << text;
    EXPECT_THAT(text, HasSubstr("--out " + out.string()));
    EXPECT_THAT(text, ::testing::Not(HasSubstr("peak error"))) << "it simulated before checking --out";
  }
  fs::remove(file);
}

TEST(Cli, WrongArgumentsExit2) {
  std::string out;
  EXPECT_EQ(runCli("run", out), 2) << out;  // no scenario
  EXPECT_EQ(runCli("run x.yaml --no-such-flag", out), 2) << out;
  EXPECT_EQ(runCli("frobnicate", out), 2) << out;
  EXPECT_EQ(runCli("", out), 2) << out;
  EXPECT_EQ(runCli("--help", out), 0) << out;
}

TEST(Cli, ProgressLinesWithAnEtaWhenNotATerminal) {
  const fs::path dir = freshDir("progress");
  std::string out;
  ASSERT_EQ(runCli("run " + sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml --out " + dir.string() +
                       " --set allocator.method=exact --set simulation.duration=0.5 --no-render --progress-every 0.01",
                   out),
            0)
      << out;
  EXPECT_THAT(out, HasSubstr("s left"));
  EXPECT_THAT(out, ::testing::ContainsRegex("t = 0\\.[0-9]+ / 0\\.500 s \\([0-9]+ %\\)"));
  fs::remove_all(dir);
}


}  // namespace
}  // namespace cddr
