// The runner (scenarios/runner/run.hpp) and the program build/cddr: the
// summary's figures from a known time series, the files a run writes,
// determinism, and exit codes with messages for rejected input.
#include "run.hpp"

#include <gtest/gtest.h>
#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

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

/// Runs build/cddr with arguments; returns the exit status, fills output
/// with stdout and stderr together.
int runCli(const std::string& args, std::string& output) {
  const std::string cmd = std::string(CDDR_BINARY) + " " + args + " 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return -1;
  char buf[4096];
  output.clear();
  while (size_t n = std::fread(buf, 1, sizeof buf, pipe)) output.append(buf, n);
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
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
  r.control.ref.X = XR;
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
                          "beta1_rad", "betad3_radps", "slack1"})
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

}  // namespace
}  // namespace cddr
