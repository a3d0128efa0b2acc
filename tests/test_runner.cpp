// The runner (scenarios/runner/run.hpp) and the program build/cddr: the
// summary's figures from a known time series, the files a run writes,
// determinism, and exit codes with messages for rejected input.
#include "run.hpp"

#include <gtest/gtest.h>
#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace cddr {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string sourceDir() {
  const char* dir = std::getenv("CDDR_SOURCE_DIR");
  return dir ? dir : ".";
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cddr_test_runner_" + name + "_" +
                                                    std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

/// Runs a shell command; returns its exit status, fills output with its
/// stdout and stderr together.
int runCommand(const std::string& command, std::string& output) {
  const std::string cmd = command + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return -1;
  char buf[4096];
  output.clear();
  while (size_t n = std::fread(buf, 1, sizeof buf, pipe)) output.append(buf, n);
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Runs build/cddr with arguments, as runCommand.
int runCli(const std::string& args, std::string& output) {
  return runCommand(std::string(CDDR_BINARY) + " " + args, output);
}

scenario::Scenario shortPaperScenario(double duration_s) {
  return scenario::loadScenario(
      sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml",
      {"allocator.method=exact", "simulation.duration=" + std::to_string(duration_s)});
}

// --------------------------------------------------------------- summarize

PlantSample row(double t, Vec2 X, Vec2 XR, VecN T, VecN tau) {
  PlantSample r;
  r.t_s = t;
  r.X = X;
  r.ref.X = XR;
  // The held controller output's own reference is older under sampled
  // control; the summary must not use it.
  r.control.ref.X = Vec2(9.0, 9.0);
  r.tension_N = T;
  r.control.tension_cmd_N = T;
  r.control.tau_Nm = tau;
  r.slack.assign(T.size(), 0);
  return r;
}

TEST(Summarize, PeaksRmsAndFinalErrorOfAKnownSeries) {
  // Errors e = X_R - X of (0, 0), (3, -4) mm, (-1, 0) mm: peak |e| = 5 mm at
  // t = 0.1 s, per-axis peaks 3 and 4 mm, rms sqrt((0 + 25 + 1) / 3) mm.
  SimulationResult r;
  const VecN T = (VecN(3) << 1, 2, 3).finished(), tau = 0.05 * T;
  r.samples.push_back(row(0.0, Vec2(0, 0), Vec2(0, 0), T, tau));
  r.samples.push_back(row(0.1, Vec2(0, 0), Vec2(0.003, -0.004), -T, tau));
  r.samples.push_back(row(0.2, Vec2(0.001, 0), Vec2(0, 0), T, tau));
  r.completed = true;
  const auto s = runner::summarize(scenario::Scenario{}, r, 0.1);
  constexpr double kTol = 1e-15;  // exact arithmetic on these values, round-off only
  EXPECT_NEAR(s.peak_error_m, 0.005, kTol);
  EXPECT_NEAR(s.peak_error_x_m, 0.003, kTol);
  EXPECT_NEAR(s.peak_error_y_m, 0.004, kTol);
  EXPECT_DOUBLE_EQ(s.t_peak_s, 0.1);
  EXPECT_NEAR(s.rms_error_m, std::sqrt(26e-6 / 3), kTol);
  EXPECT_NEAR(s.final_error_m, 0.001, kTol);
  EXPECT_DOUBLE_EQ(s.min_tension_N, -3);
  EXPECT_DOUBLE_EQ(s.max_tension_N, 3);
  EXPECT_DOUBLE_EQ(s.max_torque_Nm, 0.15);
  EXPECT_DOUBLE_EQ(s.realtime_factor, 2.0);  // 0.2 s simulated in 0.1 s
}

TEST(Summarize, SlackTimeFromEventsCountsOpenIntervalsToTheEnd) {
  SimulationResult r;
  const VecN T = VecN::Ones(3), tau = VecN::Ones(3);
  for (int k = 0; k <= 10; ++k) r.samples.push_back(row(0.1 * k, Vec2::Zero(), Vec2::Zero(), T, tau));
  // Cable 0 slack over [0.2, 0.35]; cable 2 slack from 0.9 s to the end.
  r.events = {{0.2, 0, CableEventKind::Slack, 0},
              {0.35, 0, CableEventKind::Taut, 0.1},
              {0.9, 2, CableEventKind::Slack, 0}};
  const auto s = runner::summarize(scenario::Scenario{}, r, 1.0);
  EXPECT_EQ(s.slack_events, 2);
  EXPECT_NEAR(s.slack_time_s, 0.15 + 0.1, 1e-12);
}

// ----------------------------------------------------------------- outputs

TEST(Outputs, WritesTheThreeFilesWithUnitsAndOneRowPerSample) {
  const auto out = runner::runScenario(shortPaperScenario(0.05));
  const fs::path dir = freshDir("outputs");
  const auto written = runner::writeOutputs(dir.string(), out);
  EXPECT_EQ(written.size(), 3u);
  for (const char* f : {"timeseries.csv", "summary.json", "scenario.yaml"})
    EXPECT_TRUE(fs::is_regular_file(dir / f)) << f;
  for (const auto& entry : fs::directory_iterator(dir))
    EXPECT_NE(entry.path().extension(), ".part") << "temporary file left behind: " << entry.path();

  std::ifstream csv(dir / "timeseries.csv");
  std::string header, line;
  std::getline(csv, header);
  for (const char* col : {"t_s", "x_m", "y_m", "xr_m", "ex_m", "fvx_N", "tcmd1_N", "t3_N", "tau2_Nm",
                          "beta1_rad", "betad3_radps", "slack1", "alloc_ok", "saturated",
                          "accel_shortfall_mps2"})
    EXPECT_THAT(header, HasSubstr(col));
  int rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 51) << "0.05 s at 1000 Hz: samples at t = 0, 1, ..., 50 ms";

  const auto j = nlohmann::json::parse(readFile(dir / "summary.json"));
  for (const char* key : {"peak_error_x_m", "peak_error_y_m", "peak_error_m", "t_peak_s", "rms_error_m",
                          "final_error_m", "min_tension_N", "max_tension_N", "min_torque_Nm",
                          "max_torque_Nm", "slack_events", "slack_time_s", "allocator_failures",
                          "wall_time_s", "realtime_factor"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_DOUBLE_EQ(j["peak_error_m"].get<double>(), out.summary.peak_error_m);

  // The resolved scenario loads back to the same run.
  const auto again = scenario::loadScenario((dir / "scenario.yaml").string());
  EXPECT_EQ(scenario::toYaml(again).substr(scenario::toYaml(again).find("name:")),
            scenario::toYaml(out.scenario).substr(scenario::toYaml(out.scenario).find("name:")));
  fs::remove_all(dir);
}

/// summary.json without the wall-clock fields, which differ run to run.
std::string summaryWithoutWallTime(const fs::path& file) {
  auto j = nlohmann::json::parse(readFile(file));
  j.erase("wall_time_s");
  j.erase("realtime_factor");
  return j.dump();
}

TEST(Outputs, SameScenarioGivesByteIdenticalResults) {
  const fs::path a = freshDir("det_a"), b = freshDir("det_b");
  // Simbody plant with a slack event inside the window (first at 0.66 s).
  const auto s = shortPaperScenario(0.7);
  runner::writeOutputs(a.string(), runner::runScenario(s));
  runner::writeOutputs(b.string(), runner::runScenario(s));
  EXPECT_EQ(readFile(a / "timeseries.csv"), readFile(b / "timeseries.csv"));
  EXPECT_EQ(summaryWithoutWallTime(a / "summary.json"), summaryWithoutWallTime(b / "summary.json"));
  EXPECT_GT(nlohmann::json::parse(readFile(a / "summary.json"))["slack_events"].get<int>(), 0)
      << "the window should include a slack event";
  fs::remove_all(a);
  fs::remove_all(b);
}

// --------------------------------------------------------------------- CLI

TEST(Cli, RunWritesResultsAndSaysWhere) {
  const fs::path dir = freshDir("cli");
  std::string out;
  const int rc = runCli("run " + sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml --out " +
                            dir.string() + " --set allocator.method=exact --set simulation.duration=0.02"
                            " --set output.video.enabled=false --quiet",
                        out);
  EXPECT_EQ(rc, 0) << out;
  EXPECT_THAT(out, HasSubstr("peak error"));
  EXPECT_THAT(out, HasSubstr(dir.string()));
  EXPECT_TRUE(fs::is_regular_file(dir / "summary.json"));
  fs::remove_all(dir);
}

TEST(Cli, MissingFileIsRejectedWithItsName) {
  std::string out;
  EXPECT_EQ(runCli("run /nonexistent/scenario.yaml --quiet", out), 2);
  EXPECT_THAT(out, HasSubstr("/nonexistent/scenario.yaml"));
}

TEST(Cli, BadOverrideIsRejectedWithKeyAndValue) {
  std::string out;
  EXPECT_EQ(runCli("run " + sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml"
                   " --set robot.mass=-1 --quiet", out), 2);
  EXPECT_THAT(out, HasSubstr("robot.mass"));
  EXPECT_THAT(out, HasSubstr("-1"));
  EXPECT_EQ(runCli("run " + sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml"
                   " --set controller.kpp=1 --quiet", out), 2);
  EXPECT_THAT(out, HasSubstr("controller.kpp"));
}

// ------------------------------------------- the rendering module (dlopen)

TEST(Cli, ProgramDoesNotLinkTheRenderingLibraries) {
  // build/cddr dlopens cddr_render_module only when it renders, so that a
  // --no-render run of a sweep does not load OSMesa (-> LLVM) and libav*.
  std::string dynamic;
  ASSERT_EQ(runCommand(std::string("readelf -d ") + CDDR_BINARY, dynamic), 0) << dynamic;
  std::vector<std::string> needed;
  std::istringstream lines(dynamic);
  for (std::string line; std::getline(lines, line);) {
    const auto open = line.find('['), close = line.rfind(']');
    if (line.find("(NEEDED)") != std::string::npos && open != std::string::npos && close > open)
      needed.push_back(line.substr(open + 1, close - open - 1));
  }
  ASSERT_FALSE(needed.empty()) << "no NEEDED entries in `readelf -d " << CDDR_BINARY << "`:\n" << dynamic;
  std::string list, rendering;
  for (const auto& lib : needed) {
    list += "\n  " + lib;
    for (const char* name : {"libOSMesa", "libavcodec", "libavformat", "libswscale"})
      if (lib.rfind(name, 0) == 0) rendering += " " + lib;
  }
  EXPECT_EQ(rendering, "") << CDDR_BINARY << " links rendering libraries; all its NEEDED entries:" << list;
}

TEST(Cli, WithoutTheRenderingModuleOnlyRenderingFailsAndSaysWhereItLooked) {
  // The program alone in DIR/bin/: it looks in DIR/bin/ and DIR/lib/cddr/.
  const fs::path dir = freshDir("no_module");
  fs::create_directories(dir / "bin");
  const fs::path exe = dir / "bin" / "cddr";
  fs::copy_file(CDDR_BINARY, exe);
  const std::string run = exe.string() + " run " + sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml" +
                          " --set allocator.method=exact --set simulation.duration=0.02 --quiet --out ";
  std::string out;
  EXPECT_EQ(runCommand(run + (dir / "data").string() + " --no-render", out), 0) << out;
  EXPECT_TRUE(fs::is_regular_file(dir / "data" / "summary.json"));

  EXPECT_EQ(runCommand(run + (dir / "rendered").string() + " --set output.video.enabled=false", out), 1) << out;
  EXPECT_THAT(out, HasSubstr("cannot load the rendering module"));
  EXPECT_THAT(out, HasSubstr((dir / "bin" / CDDR_RENDER_MODULE_FILE).string() + ": no such file"));
  EXPECT_THAT(out, HasSubstr((dir / "lib" / "cddr" / CDDR_RENDER_MODULE_FILE).string() + ": no such file"));
  EXPECT_TRUE(fs::is_regular_file(dir / "rendered" / "summary.json")) << "the run's data comes before rendering";
  fs::remove_all(dir);
}

// ------------------------------------------------ runs that fail part-way

scenario::Scenario reducedScenario(const std::vector<std::string>& more) {
  std::vector<std::string> o = {"allocator.method=exact", "simulation.model=reduced"};
  o.insert(o.end(), more.begin(), more.end());
  return scenario::loadScenario(sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml", o);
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
    s.robot.initial_position = scenario::anchorPositions(s.robot)[0];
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
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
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

}  // namespace
}  // namespace cddr
