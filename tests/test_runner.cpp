// The runner (scenarios/runner/run.hpp) and the program build/cddr: the
// summary's figures from a known time series, the files a run writes,
// determinism, and exit codes with messages for rejected input.
#include "commands.hpp"
#include "describe.hpp"
#include "path_files.hpp"
#include "run.hpp"
#include "scenario_schema.hpp"

#include <cddr/render/timeseries.hpp>
#include <cddr/robot.hpp>
#include <cddr/trajectory.hpp>

#include <gtest/gtest.h>

#include "choice_overrides.hpp"
#include <gmock/gmock.h>
#include <nlohmann/json.hpp>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>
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

scenario::Model shortPaperScenario(double duration_s) {
  return scenario::load(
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
  r.betad_radps = VecN::Zero(T.size());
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
  const auto s = runner::summarize(scenario::parse("", "summary"), r, 0.1);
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

TEST(Summarize, DrivetrainFiguresOfAKnownSeries) {
  // Two motors, three samples 0.1 s apart, r = 0.02 m:
  //   tau_1 = 1, -3, 2 N m with betad_1 = 10, 5, -4 rad/s: power 10, -15, -8 W
  //   tau_2 = 0.5 N m throughout with betad_2 = 0, 0, 0
  //   t_1 = 10, 12, 7 N: rates 20 and 50 N/s; t_2 = 5, 5, 5 N
  SimulationResult r;
  auto add = [&](double t, Vec2 tau, Vec2 rate, Vec2 T) {
    PlantSample s = row(t, Vec2::Zero(), Vec2::Zero(), VecN(T), VecN(tau));
    s.betad_radps = rate;
    r.samples.push_back(s);
  };
  add(0.0, {1, 0.5}, {10, 0}, {10, 5});
  add(0.1, {-3, 0.5}, {5, 0}, {12, 5});
  add(0.2, {2, 0.5}, {-4, 0}, {7, 5});
  r.completed = true;
  // (The model has 3 cables; the summary counts the motors of the rows.)
  const auto s = runner::summarize(scenario::parse("", "drivetrain", {"robot.pulley.radius=0.02"}), r, 0.1);
  ASSERT_EQ(s.motors.size(), 2u);
  constexpr double kTol = 1e-12;  // a few operations on these values, round-off only
  const auto& m1 = s.motors[0];
  EXPECT_NEAR(m1.peak_torque_Nm, 3, kTol);
  EXPECT_NEAR(m1.rms_torque_Nm, std::sqrt((1 + 9 + 4) / 3.0), kTol);
  EXPECT_NEAR(m1.peak_power_W, 15, kTol);
  EXPECT_NEAR(m1.mean_power_W, (10 - 15 - 8) / 3.0, kTol);
  EXPECT_NEAR(m1.peak_speed_radps, 10, kTol);
  EXPECT_NEAR(m1.peak_cable_speed_mps, 0.2, kTol);
  EXPECT_NEAR(m1.peak_tension_rate_Nps, 50, 1e-9);  // 5 N / 0.1 s: 0.2 - 0.1 is not exact in binary
  const auto& m2 = s.motors[1];
  EXPECT_NEAR(m2.rms_torque_Nm, 0.5, kTol);
  EXPECT_EQ(m2.peak_power_W, 0);
  EXPECT_EQ(m2.peak_tension_rate_Nps, 0);
  // The maxima over the motors: mean power's is motor 2's 0 W, not motor 1's -4.33 W.
  EXPECT_NEAR(s.motor_peak_torque_Nm, 3, kTol);
  EXPECT_NEAR(s.motor_rms_torque_Nm, m1.rms_torque_Nm, kTol);
  EXPECT_EQ(s.motor_mean_power_W, 0);
  EXPECT_NEAR(s.peak_cable_speed_mps, 0.2, kTol);
  EXPECT_NEAR(s.peak_tension_rate_Nps, 50, 1e-9);
}

TEST(Summarize, SlackTimeFromEventsCountsOpenIntervalsToTheEnd) {
  SimulationResult r;
  const VecN T = VecN::Ones(3), tau = VecN::Ones(3);
  for (int k = 0; k <= 10; ++k) r.samples.push_back(row(0.1 * k, Vec2::Zero(), Vec2::Zero(), T, tau));
  // Cable 0 slack over [0.2, 0.35]; cable 2 slack from 0.9 s to the end.
  r.events = {{0.2, 0, CableEventKind::Slack, 0},
              {0.35, 0, CableEventKind::Taut, 0.1},
              {0.9, 2, CableEventKind::Slack, 0}};
  const auto s = runner::summarize(scenario::parse("", "slack"), r, 1.0);
  EXPECT_EQ(s.slack_events, 2);
  EXPECT_NEAR(s.slack_time_s, 0.15 + 0.1, 1e-12);
}

// ----------------------------------------------------------------- outputs

TEST(Outputs, WritesTheFourFilesWithUnitsAndOneRowPerSample) {
  const auto out = runner::runScenario(shortPaperScenario(0.05));
  const fs::path dir = freshDir("outputs");
  const auto written = runner::writeOutputs(dir.string(), out);
  EXPECT_EQ(written.size(), 4u);
  for (const char* f : {"timeseries.csv", "summary.json", "scenario.yaml", "scene.json"})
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
  const auto again = scenario::load((dir / "scenario.yaml").string()).scenario;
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

  // Exit 3: the run completed, its rendering failed; summary.json says so.
  EXPECT_EQ(runCommand(run + (dir / "rendered").string() + " --set output.video.enabled=false", out), 3) << out;
  EXPECT_THAT(out, HasSubstr("cannot load the rendering module"));
  const auto summary = nlohmann::json::parse(readFile(dir / "rendered" / "summary.json"));
  EXPECT_TRUE(summary["completed"].get<bool>());
  ASSERT_TRUE(summary.contains("rendering")) << summary.dump(2);
  EXPECT_THAT(summary["rendering"].get<std::string>(), HasSubstr("failed: cannot load the rendering module"));
  EXPECT_THAT(out, HasSubstr((dir / "bin" / CDDR_RENDER_MODULE_FILE).string() + ": no such file"));
  EXPECT_THAT(out, HasSubstr((dir / "lib" / "cddr" / CDDR_RENDER_MODULE_FILE).string() + ": no such file"));
  EXPECT_TRUE(fs::is_regular_file(dir / "rendered" / "summary.json")) << "the run's data comes before rendering";
  fs::remove_all(dir);
}

// ------------------------------------------------------------ integrators

TEST(Integrators, AutoPicksRk3OnlyWhereTicksBoundItsStepsAndTheSummarySaysWhich) {
  // simulation.integrator: auto (README, "Integrators"): RK3 at >= 1 kHz
  // control and accuracy >= 1e-6, else Merson; the summary names the one
  // used. Each run at 1 kHz on the paper's 3-cable case is within 1e-8 m of
  // the other integrator (both measured within 4 nm of a tight reference
  // run; 1e-8 m allows each its measured error twice over), RK3 with fewer
  // evaluations (3 a step against 5: measured 3237 vs 5044 per second).
  struct Case {
    std::vector<std::string> set;
    const char* expected;
  };
  const std::vector<Case> cases{{{"controller.rate_hz=1000"}, "rk3"},
                                {{"controller.rate_hz=2000"}, "rk3"},
                                {{"controller.rate_hz=500"}, "rk_merson"},
                                {{"controller.rate_hz=0"}, "rk_merson"},
                                {{"controller.rate_hz=1000", "simulation.accuracy=1e-7"}, "rk_merson"},
                                {{"controller.rate_hz=1000", "simulation.integrator=rk_merson"}, "rk_merson"},
                                {{"controller.rate_hz=0", "simulation.integrator=rk3"}, "rk3"},
                                {{"controller.rate_hz=0", "simulation.integrator=rk_feldberg"}, "rk_feldberg"},
                                {{"controller.rate_hz=1000", "simulation.model=reduced"}, "dormand_prince"}};
  for (const auto& c : cases) {
    std::vector<std::string> o{"allocator.method=exact", "simulation.duration=0.01"};
    o.insert(o.end(), c.set.begin(), c.set.end());
    const auto s = scenario::load(sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml", o);
    EXPECT_EQ(scenario::integratorName(s), c.expected) << ::testing::PrintToString(c.set);
    EXPECT_EQ(runner::runScenario(s).summary.integrator, c.expected) << ::testing::PrintToString(c.set);
  }
  auto oneKHz = [&](const char* integrator) {
    return runner::runScenario(scenario::load(
        sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml",
        {"allocator.method=exact", "controller.rate_hz=1000", std::string("simulation.integrator=") + integrator}));
  };
  const auto rk3 = oneKHz("rk3"), merson = oneKHz("rk_merson");
  ASSERT_TRUE(rk3.summary.completed && merson.summary.completed);
  ASSERT_EQ(rk3.result.samples.size(), merson.result.samples.size());
  double worst = 0;
  for (size_t k = 0; k < rk3.result.samples.size(); ++k)
    worst = std::max(worst, (rk3.result.samples[k].X - merson.result.samples[k].X).norm());
  EXPECT_LT(worst, 1e-8) << "RK3 vs Merson at 1 kHz: largest |X difference| " << worst << " m, tolerance 1e-8 m";
  EXPECT_LT(rk3.summary.integrator_evaluations, merson.summary.integrator_evaluations * 0.7)
      << "RK3 " << rk3.summary.integrator_evaluations << " vs Merson " << merson.summary.integrator_evaluations
      << " evaluations, expected fewer than 0.7 x";
}

// ------------------------------------------- allocations anchored per step

// allocator.anchor_per_step (SimbodyPlantOptions::anchor_allocations): one
// full Ipopt allocation per integrator step, whose active set the step's
// other evaluations continue where it certifies as optimal. Every continued
// tension is the optimum (allocator_continuation.hpp), so the run must be
// the run of a full solve at every evaluation, to round-off of the
// allocations: on the stiffest paper case (torque reading, K_P 2000 N m/m =
// 40000 N/m at the cable; 2 slack and 2 taut events) and a 4-cable force
// case, positions within 1e-9 m (issue 15's "unchanged" bound; measured
// 1e-12 and 1e-11 m) and commanded tensions within 4e-5 N (what 40000 N/m
// makes of 1e-9 m; measured 8e-8 N). These cases' Ipopt answers sit within
// 1e-9 N of the optimum; where Ipopt is looser (torque limits: 5e-5 N from
// the exact solver) the two runs differ by as much. And it must save
// what it is for: most evaluations continued (measured 86 and 85 %), full
// solves about one per step. The reduced plant (ReducedPlantOptions) the
// same: its Dormand-Prince step has one full allocation, at its last stage
// (the next step's first), so at most 5 of 6 continue (measured 82-83 %,
// 75 % asked); positions measured equal to the printed digit.
TEST(AnchoredAllocations, GiveTheRunOfAFullSolveAtEveryEvaluation) {
  for (const auto& [file, model] : {std::pair{"/scenarios/paper/torque/three_cable_feedforward_torque.yaml", "simbody"},
                                    std::pair{"/scenarios/paper/four_cable_feedforward.yaml", "simbody"},
                                    std::pair{"/scenarios/paper/torque/three_cable_feedforward_torque.yaml", "reduced"},
                                    std::pair{"/scenarios/paper/four_cable_feedforward.yaml", "reduced"}}) {
    const double kContinuedShare = std::string(model) == "simbody" ? 0.8 : 0.75;
    auto run = [&, file = file, model = model](bool anchored) {
      return runner::runScenario(scenario::load(
          sourceDir() + file, {std::string("simulation.model=") + model,
                               std::string("allocator.anchor_per_step=") + (anchored ? "true" : "false")}));
    };
    const auto full = run(false), anchored = run(true);
    ASSERT_TRUE(full.summary.completed && anchored.summary.completed) << file << ", " << model;
    ASSERT_EQ(full.result.samples.size(), anchored.result.samples.size()) << file << ", " << model;
    EXPECT_EQ(full.summary.continued_allocations, 0) << file << ", " << model;
    double worst_X = 0, worst_T = 0;
    for (size_t k = 0; k < full.result.samples.size(); ++k) {
      const PlantSample &a = full.result.samples[k], &b = anchored.result.samples[k];
      worst_X = std::max(worst_X, (a.X - b.X).norm());
      worst_T = std::max(worst_T, (a.control.tension_cmd_N - b.control.tension_cmd_N).cwiseAbs().maxCoeff());
    }
    EXPECT_LE(worst_X, 1e-9) << file << ", " << model << ": largest |X difference| " << worst_X << " m, tolerance 1e-9 m";
    EXPECT_LE(worst_T, 4e-5) << file << ", " << model << ": largest commanded tension difference " << worst_T
                             << " N, tolerance 4e-5 N";
    EXPECT_EQ(anchored.summary.slack_events, full.summary.slack_events) << file << ", " << model;
    const long solves = anchored.summary.control_evaluations - anchored.summary.continued_allocations;
    EXPECT_GE(anchored.summary.continued_allocations, kContinuedShare * anchored.summary.control_evaluations)
        << file << ", " << model << ": " << anchored.summary.continued_allocations << " of "
        << anchored.summary.control_evaluations << " evaluations continued, expected >= "
        << 100 * kContinuedShare << " %";
    // One a step, plus one at each evaluation of a step inside which the
    // active set changes (slack and taut events, the reference's jumps at
    // t = 0 and at the end): measured 1.11 and 1.87 a step (a count, not a
    // timing).
    EXPECT_LE(solves, 2.5 * anchored.summary.integrator_steps)
        << file << ", " << model << ": " << solves << " full solves for " << anchored.summary.integrator_steps
        << " steps, expected about one a step (<= 2.5 x)";
    std::cout << "[ info     ] " << file << ", " << model << ": |dX| " << worst_X << " m, |dT_cmd| " << worst_T << " N; "
              << solves << " solves for " << anchored.summary.integrator_steps << " steps, "
              << anchored.summary.continued_allocations << " continued\n";
  }
}

// Anchoring is for allocators whose `near` overloads save work, under static
// allocation: with the exact allocator, or Ipopt under dynamic allocation,
// it must do nothing at all (no extra evaluation at the step starts: the
// runs equal bit for bit, the same evaluation count, nothing continued).
TEST(AnchoredAllocations, AreOffWhereTheyCannotSaveWork) {
  for (const auto& [file, method, model] :
       {std::tuple{"/scenarios/paper/three_cable_feedforward.yaml", "exact", "simbody"},
        std::tuple{"/scenarios/beyond/dynamic_allocation.yaml", "ipopt", "simbody"},
        std::tuple{"/scenarios/paper/three_cable_feedforward.yaml", "exact", "reduced"},
        std::tuple{"/scenarios/beyond/dynamic_allocation.yaml", "ipopt", "reduced"}}) {
    auto run = [&, file = file, method = method, model = model](bool anchored) {
      return runner::runScenario(scenario::load(
          sourceDir() + file, {std::string("allocator.method=") + method, "simulation.duration=0.3",
                               std::string("simulation.model=") + model,
                               std::string("allocator.anchor_per_step=") + (anchored ? "true" : "false")}));
    };
    const auto off = run(false), on = run(true);
    ASSERT_TRUE(off.summary.completed && on.summary.completed) << file << ", " << model;
    EXPECT_EQ(on.summary.continued_allocations, 0) << file << ", " << model;
    EXPECT_EQ(on.summary.control_evaluations, off.summary.control_evaluations) << file << ", " << model;
    ASSERT_EQ(on.result.samples.size(), off.result.samples.size()) << file << ", " << model;
    for (size_t k = 0; k < on.result.samples.size(); ++k)
      ASSERT_EQ(on.result.samples[k].control.tension_cmd_N, off.result.samples[k].control.tension_cmd_N)
          << file << ", " << model << " at t = " << on.result.samples[k].t_s << " s";
  }
}

// The anchor is set only at step starts, so what an evaluation returns
// depends on its own state and its step, never on which samples were
// evaluated: the anchored Ipopt run sampled at 1000 and 200 Hz must give
// the same rows, bit for bit, at their 201 common instants. (When a solve
// inside a step became the anchor, a sample's own solve could: 2 rows
// differed in the last printed digit of a torque.)
TEST(AnchoredAllocations, OutputSamplingDoesNotChangeAnyLoggedValue) {
  auto run = [&](double sample_hz) {
    return runner::runScenario(scenario::load(sourceDir() + "/scenarios/paper/four_cable_feedforward.yaml",
                                                      {"output.sample_hz=" + std::to_string(sample_hz)}));
  };
  const auto fine = run(1000), coarse = run(200);
  ASSERT_EQ(fine.result.samples.size(), 1001u);
  ASSERT_EQ(coarse.result.samples.size(), 201u);
  int differing = 0;
  for (size_t k = 0; k < coarse.result.samples.size(); ++k) {
    const PlantSample &a = fine.result.samples[5 * k], &b = coarse.result.samples[k];
    ASSERT_EQ(a.t_s, b.t_s);
    const bool same = a.X == b.X && a.Xd == b.Xd && a.tension_N == b.tension_N &&
                      a.control.tension_cmd_N == b.control.tension_cmd_N && a.control.tau_Nm == b.control.tau_Nm;
    if (!same) {
      ++differing;
      ADD_FAILURE() << "t = " << a.t_s << " s: 1000 Hz T_cmd " << a.control.tension_cmd_N.transpose()
                    << ", 200 Hz T_cmd " << b.control.tension_cmd_N.transpose() << " (expected equal bit for bit)";
    }
  }
  EXPECT_EQ(differing, 0);
}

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

// ------------------------------------------ figures that must not mislead

TEST(Summary, SampledRunsReportTheTrueTrackingError) {
  // Under sampled control every row holds the controller output of the last
  // tick, with that tick's X_R; the summary's errors must be X_R(t) - X(t) at
  // the row's own time. Recomputed here from the CSV's positions and an
  // independent evaluation of the paper's circle (same as the scenario's).
  // 1e-9 m: the CSV keeps 10 significant digits of ~0.2 m positions.
  constexpr double kTol_m = 1e-9;
  const auto circle = makeCircle(CircleParams{});
  for (const char* rate : {"100", "250", "333"}) {
    for (const char* plant : {"simbody", "reduced"}) {
      const auto s = scenario::load(
          sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml",
          {"allocator.method=exact", std::string("controller.rate_hz=") + rate, std::string("simulation.model=") + plant});
      const fs::path dir = freshDir(std::string("true_error_") + rate + plant);
      const auto out = runner::runScenario(s);
      ASSERT_TRUE(out.summary.completed) << out.summary.failure;
      runner::writeOutputs(dir.string(), out);
      const auto ts = render::TimeSeries::load((dir / runfiles::kTimeSeries).string());
      double peak = 0, sumSq = 0, sumSqHeld = 0;
      for (size_t k = 0; k < ts.numRows(); ++k) {
        const double t = ts.time_s()[k];
        const Vec2 X(ts.column(runfiles::Column::X)[k], ts.column(runfiles::Column::Y)[k]);
        const Vec2 e = circle->at(t).X - X;
        peak = std::max(peak, e.norm());
        sumSq += e.squaredNorm();
        const Vec2 held(ts.column(runfiles::Column::CtrlXR)[k], ts.column(runfiles::Column::CtrlYR)[k]);
        sumSqHeld += (held - X).squaredNorm();
      }
      const double rms = std::sqrt(sumSq / ts.numRows());
      const std::string what = std::string(plant) + " at " + rate + " Hz";
      EXPECT_NEAR(out.summary.peak_error_m, peak, kTol_m) << what;
      EXPECT_NEAR(out.summary.rms_error_m, rms, kTol_m) << what;
      // The premise: pairing X with the held reference gives another figure
      // (the peak may fall on a tick, where the two agree; the RMS cannot).
      const double rmsHeld = std::sqrt(sumSqHeld / ts.numRows());
      EXPECT_GT(std::abs(rmsHeld - rms), 0.02 * rms) << what << ": the held reference should differ";
      fs::remove_all(dir);
    }
  }
}

TEST(Summary, DrivetrainFiguresAreWhatTheTimeSeriesShows) {
  // The sizing figures recomputed from timeseries.csv's torque, pulley-rate
  // and tension columns, on runs users write: a vertical 4-cable robot with
  // gravity, sampled control at 200 Hz logged at 500 Hz and at 333 Hz logged
  // at 1 kHz, on both plants.
  // 1e-8 relative: the CSV keeps 10 significant digits of each factor.
  constexpr double kRel = 1e-8;
  for (const auto& [rate, sample] : std::vector<std::pair<std::string, std::string>>{{"200", "500"}, {"333", "1000"}}) {
    for (const char* plant : {"simbody", "reduced"}) {
      const auto sc = scenario::load(
          sourceDir() + "/scenarios/paper/four_cable_feedforward.yaml",
          {"allocator.method=exact", "robot.gravity=[0, -9.81]", "simulation.duration=0.5",
           "controller.rate_hz=" + rate, "output.sample_hz=" + sample, std::string("simulation.model=") + plant});
      const fs::path dir = freshDir(std::string("drivetrain_") + rate + plant);
      const auto out = runner::runScenario(sc);
      ASSERT_TRUE(out.summary.completed) << out.summary.failure;
      runner::writeOutputs(dir.string(), out);
      const auto ts = render::TimeSeries::load((dir / runfiles::kTimeSeries).string());
      const double r_m = sc.scenario.pulley.radius_m;
      const std::string what = std::string(plant) + ", control " + rate + " Hz, samples " + sample + " Hz";
      ASSERT_EQ(out.summary.motors.size(), 4u) << what;
      for (int i = 1; i <= 4; ++i) {
        const auto& tau = ts.column(runfiles::CableColumn::Torque, i);
        const auto& rate_i = ts.column(runfiles::CableColumn::Rate, i);
        const auto& T = ts.column(runfiles::CableColumn::Tension, i);
        const auto& t = ts.time_s();
        runfiles::MotorFigures f;
        double sumSq = 0, sumP = 0;
        for (size_t k = 0; k < ts.numRows(); ++k) {
          f.peak_torque_Nm = std::max(f.peak_torque_Nm, std::abs(tau[k]));
          f.peak_power_W = std::max(f.peak_power_W, std::abs(tau[k] * rate_i[k]));
          f.peak_speed_radps = std::max(f.peak_speed_radps, std::abs(rate_i[k]));
          sumSq += tau[k] * tau[k];
          sumP += tau[k] * rate_i[k];
          if (k > 0) f.peak_tension_rate_Nps = std::max(f.peak_tension_rate_Nps, std::abs(T[k] - T[k - 1]) / (t[k] - t[k - 1]));
        }
        f.rms_torque_Nm = std::sqrt(sumSq / ts.numRows());
        f.mean_power_W = sumP / ts.numRows();
        f.peak_cable_speed_mps = r_m * f.peak_speed_radps;
        for (const auto& n : runfiles::motorNumbers()) {
          const double expected = f.*n.member, found = out.summary.motors[i - 1].*n.member;
          // The tension rate divides CSV differences of nearby tensions:
          // 10 digits of t_i ~ 10 N over a difference ~ 1e-2 N leave ~1e-7.
          const double tol = (n.key == "peak_tension_rate_Nps" ? 1e-6 : kRel) * std::max(1.0, std::abs(expected));
          EXPECT_NEAR(found, expected, tol) << what << ", motor " << i << ": " << n.key;
        }
      }
      // Under gravity the motors work: the cables lift the mass along the circle.
      EXPECT_GT(out.summary.motor_peak_power_W, 0) << what;
      fs::remove_all(dir);
    }
  }
}

TEST(Summary, ACableThatStartsSlackIsCountedAsTheTimeSeriesShowsIt) {
  // A vertical robot with no gravity compensation and min_tension 0: the
  // allocator asks nothing of the lower cables, the mass falls towards them,
  // and they start slack. The events must say so at t = 0 and the summary's
  // slack figures must be what the CSV's slack columns show: the same count,
  // and the time to two sample intervals per event (the events' exact times
  // against the sampled flags: one interval at its start, one at its end).
  const auto s = scenario::load(
      sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml",
      {"allocator.method=exact", "robot.gravity=[0, -9.81]", "controller.gravity_compensation=false",
       "allocator.min_tension=0", "trajectory.type=hold", "simulation.duration=0.3"});
  const auto out = runner::runScenario(s);
  ASSERT_TRUE(out.summary.completed) << out.summary.failure;
  ASSERT_FALSE(out.result.events.empty());
  int atStart = 0;
  for (const CableEvent& e : out.result.events)
    if (e.t_s == 0.0) {
      EXPECT_EQ(e.kind, CableEventKind::Slack) << "an event at t = 0 can only be a cable starting slack";
      ++atStart;
    }
  EXPECT_GT(atStart, 0) << "premise: some cable starts slack";
  // Never a taut event without a slack event before it.
  std::map<int, bool> slack;
  for (const CableEvent& e : out.result.events) {
    if (e.kind == CableEventKind::Taut) {
      EXPECT_TRUE(slack[e.cable]) << "taut at " << e.t_s << " without slack first";
    }
    slack[e.cable] = e.kind == CableEventKind::Slack;
  }
  const fs::path dir = freshDir("start_slack");
  runner::writeOutputs(dir.string(), out);
  const auto ts = render::TimeSeries::load((dir / runfiles::kTimeSeries).string());
  int transitions = 0;
  double slackTime = 0;
  for (int i = 1; i <= ts.numCables(); ++i) {
    const auto& flag = ts.column(runfiles::CableColumn::Slack, i);
    for (size_t k = 0; k < flag.size(); ++k) {
      if (flag[k] > 0.5 && (k == 0 || flag[k - 1] < 0.5)) ++transitions;
      if (flag[k] > 0.5 && k + 1 < flag.size()) slackTime += ts.time_s()[k + 1] - ts.time_s()[k];
    }
  }
  EXPECT_EQ(out.summary.slack_events, transitions);
  EXPECT_NEAR(out.summary.slack_time_s, slackTime, 2.0 * out.summary.slack_events / s.scenario.simulation.sample_hz);
  fs::remove_all(dir);
}

/// A fast circle that overshoots the triangle's lower edge: radius 0.27 m
/// (the edge is 0.289 m below the centre) in 0.4 s.
std::vector<std::string> overshootingCircle() {
  return {"allocator.method=exact", "trajectory.radius=0.27", "trajectory.period=0.4", "trajectory.start_angle_deg=-90",
          "simulation.duration=0.6", "simulation.model=reduced"};
}

TEST(Summary, TimeOutsideTheFrameIsMeasuredAndCanStopTheRun) {
  const auto s = scenario::load(sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml", overshootingCircle());
  const auto out = runner::runScenario(s);
  ASSERT_TRUE(out.summary.completed) << out.summary.failure;
  // Recomputed from the rows with the robot's own polygon test.
  const std::vector<Vec2>& A = s.scenario.robot.anchors_m;
  double beyond = 0, time = 0;
  for (size_t k = 0; k < out.result.samples.size(); ++k) {
    const double d = insideDistance(A, out.result.samples[k].X);
    beyond = std::max(beyond, -d);
    if (d < 0 && k + 1 < out.result.samples.size()) time += out.result.samples[k + 1].t_s - out.result.samples[k].t_s;
  }
  ASSERT_GT(beyond, 1e-3) << "premise: the mass must leave the triangle";
  EXPECT_DOUBLE_EQ(out.summary.max_outside_m, beyond);
  EXPECT_NEAR(out.summary.outside_time_s, time, 1e-12);
  EXPECT_GT(out.summary.outside_time_s, 0.0);

  auto stop = overshootingCircle();
  stop.push_back("simulation.stop_outside=true");
  const auto stopped =
      runner::runScenario(scenario::load(sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml", stop));
  EXPECT_FALSE(stopped.summary.completed);
  EXPECT_EQ(stopped.summary.failure_kind, "left_workspace");
  EXPECT_THAT(stopped.summary.failure, HasSubstr("left the anchors' polygon"));
  ASSERT_FALSE(stopped.result.samples.empty());
  EXPECT_LT(insideDistance(A, stopped.result.samples.back().X), 0.0) << "it stops at the first row outside";
  EXPECT_GE(insideDistance(A, stopped.result.samples[stopped.result.samples.size() - 2].X), 0.0);
}

TEST(Cli, LeavingTheFrameIsAWarning) {
  const fs::path dir = freshDir("outside");
  std::string args = "run " + sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml --quiet --no-render --out " + dir.string();
  for (const auto& o : overshootingCircle()) args += " --set " + o;
  std::string out;
  EXPECT_EQ(runCli(args, out), 0) << out;
  EXPECT_THAT(out, HasSubstr("warning: the end effector left the anchors' polygon"));
  const auto j = nlohmann::json::parse(readFile(dir / runfiles::kSummary));
  EXPECT_GT(j["outside_time_s"].get<double>(), 0.0);
  EXPECT_GT(j["max_outside_m"].get<double>(), 1e-3);
  fs::remove_all(dir);
}

TEST(Summary, OutputSamplingCannotShortenARun) {
  // 0.7 samples/s over 2 s: rows at 0 and 1/0.7 s, and always the end, 2 s
  // (the run used to stop at 1.43 s and report "completed").
  const auto s = scenario::load(sourceDir() + "/scenarios/paper/three_cable_feedforward.yaml",
                                        {"allocator.method=exact", "simulation.duration=2", "output.sample_hz=0.7"});
  const auto out = runner::runScenario(s);
  ASSERT_TRUE(out.summary.completed) << out.summary.failure;
  ASSERT_EQ(out.result.samples.size(), 3u);
  EXPECT_DOUBLE_EQ(out.result.samples[1].t_s, 1 / 0.7);
  EXPECT_EQ(out.result.samples.back().t_s, 2.0);
  EXPECT_EQ(out.summary.end_time_s, 2.0);
}


TEST(Outputs, TheSizeEstimateMatchesWhatIsWritten) {
  // The CLI warns above 1 GB from estimatedCsvBytes; it must be the size a
  // real run writes, within 30 % (values vary in length), and scale with the
  // duration: a 12 h run at 1 kHz is far over 1 GB.
  const auto s = shortPaperScenario(0.5);
  const fs::path dir = freshDir("size");
  runner::writeOutputs(dir.string(), runner::runScenario(s));
  const double written = static_cast<double>(fs::file_size(dir / runfiles::kTimeSeries));
  const double estimate = runner::estimatedCsvBytes(s.scenario);
  EXPECT_NEAR(estimate, written, 0.3 * written) << "estimate " << estimate << " B, written " << written << " B";
  auto longRun = s.scenario;
  longRun.simulation.duration_s = 12 * 3600;
  EXPECT_GT(runner::estimatedCsvBytes(longRun), 1e9);
  fs::remove_all(dir);
}


TEST(Runner, EveryChoiceOfEveryKeyBuildsTheRun) {
  // The runner maps each choice name to the library's value through the
  // table of choices.hpp; a name without a value would throw ChoiceError.
  // Every name of every choice key must build the controller and the plant.
  for (const scenario::schema::Field& f : scenario::schema::fields()) {
    if (f.kind != scenario::schema::Kind::Choice) continue;
    for (const std::string& name : f.choices) {
      const auto set = cddr::test_support::overridesForChoice(f.path, name, sourceDir());
      EXPECT_NO_THROW({ scenario::parse("", "choices.yaml", set).makePlant(); }) << f.path << " = " << name;
    }
  }
}


TEST(Outputs, EverySummaryFieldGoesFromTheWriterToTheReader) {
  // Every number of the contract with a distinct value, the strings and the
  // events: parseSummary(summaryJson(s)) gives s back, and writes the same text.
  runfiles::Summary s;
  s.scenario = "named";
  s.plant = "reduced";
  s.completed = false;
  s.failure = "why";
  s.failure_kind = "integrator";
  s.failure_time_s = 0.25;
  s.rendering = "failed: no module";
  double v = 0.5;
  for (const auto& n : runfiles::summaryNumbers()) {
    v += 1.0;
    if (n.real) s.*n.real = v + 0.125;
    else if (n.count) s.*n.count = static_cast<int>(v);
    else s.*n.large = static_cast<long>(v);
  }
  s.cable_events = {{0.1, 2, "slack", 0.0}, {0.2, 2, "taut", 0.3}};
  s.preflight = "failed";
  s.preflight_failure = "wrench at t = 0.1 s";
  s.preflight_intervals = {{0.1, 0.2}, {0.5, 0.75}};
  s.motors.resize(2);
  for (auto& m : s.motors)
    for (const auto& n : runfiles::motorNumbers()) m.*n.member = (v += 1.0) + 0.25;
  const std::string text = runfiles::summaryJson(s);
  const auto back = runfiles::parseSummary(text, "mem");
  for (const auto& n : runfiles::summaryNumbers())
    EXPECT_EQ(n.value(back), n.value(s)) << n.key;
  EXPECT_EQ(back.scenario, s.scenario);
  EXPECT_EQ(back.failure, s.failure);
  EXPECT_EQ(back.failure_kind, s.failure_kind);
  EXPECT_EQ(back.failure_time_s, s.failure_time_s);
  EXPECT_EQ(back.rendering, s.rendering);
  ASSERT_EQ(back.cable_events.size(), 2u);
  EXPECT_EQ(back.cable_events[1].impact_speed_mps, 0.3);
  EXPECT_EQ(back.preflight, s.preflight);
  EXPECT_EQ(back.preflight_failure, s.preflight_failure);
  EXPECT_EQ(back.preflight_intervals, s.preflight_intervals);
  ASSERT_EQ(back.motors.size(), 2u);
  for (size_t i = 0; i < 2; ++i)
    for (const auto& n : runfiles::motorNumbers()) EXPECT_EQ(back.motors[i].*n.member, s.motors[i].*n.member) << n.key;
  EXPECT_EQ(runfiles::summaryJson(back), text);
  EXPECT_THROW(runfiles::parseSummary("{\"scenario\": \"x\"}", "mem"), std::runtime_error);
}

TEST(Runner, ASequenceWhosePiecesDoNotMeetIsRefusedNamingTheJoin) {
  // The loader builds the trajectory, so a sequence with a gap is refused
  // when it loads, at the key that holds its pieces.
  try {
    scenario::parse(
        "robot: {cables: 4}\ntrajectory:\n  type: sequence\n  segments:\n"
        "    - {type: lines, points: [[0, 0], [0.2, 0]]}\n    - {type: hold, center: [0.25, 0], duration: 0.5}\n",
        "seq.yaml");
    FAIL() << "a sequence with a gap was built";
  } catch (const scenario::ScenarioError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("seq.yaml:4: trajectory.segments:")) << e.what();
    EXPECT_THAT(e.what(), ::testing::HasSubstr("join 1")) << e.what();
    EXPECT_THAT(e.what(), ::testing::HasSubstr("(0.25, 0)")) << e.what();
  }
}

TEST(Runner, ASequenceRunsItsPiecesOneAfterAnother) {
  // The line (0, 0) -> (0.2, 0), then a 0.5 s hold there: the reference at
  // the line's end and during the hold is (0.2, 0), at rest.
  const auto s = scenario::parse(
      "robot: {cables: 4}\ntrajectory:\n  type: sequence\n  segments:\n"
      "    - {type: lines, points: [[0, 0], [0.2, 0]], max_speed: 0.4, max_acceleration: 3, max_jerk: 60}\n"
      "    - {type: hold, center: [0.2, 0], duration: 0.5}\n",
      "seq.yaml");
  const auto& c = s.controller;
  const double line = c->trajectory().duration() - 0.5;
  ASSERT_GT(line, 0);
  for (double t : {line, line + 0.25, line + 0.5}) {
    const Reference r = c->trajectory().at(t);
    EXPECT_LT((r.X - Vec2(0.2, 0)).norm(), 1e-12) << "t = " << t;
    EXPECT_LT(r.Xd.norm(), 1e-12) << "t = " << t;
  }
  EXPECT_LT((c->trajectory().at(line / 2).X - Vec2(0.1, 0)).norm(), 1e-12) << "half way along the symmetric profile";
}

TEST(Runner, ThePreflightOfTheShippedInfeasiblePathFailsWhereTheAllocatorFirstDoes) {
  // scenarios/paths/infeasible_fast_path.yaml: a line at up to 40 m/s^2 under
  // a 25 N tension cap. Independent check: the exact allocator with the
  // scenario's limits on S(X_R) T = M(X_R) Xdd_R (eq. 14 at zero error,
  // eq. 11a'; no gravity) at the same 1 ms samples.
  const auto s = scenario::load(sourceDir() + "/scenarios/paths/infeasible_fast_path.yaml");
  const PreflightReport r = runner::preflightScenario(s);
  ASSERT_FALSE(r.ok());
  const auto& c = s.controller;
  const auto exact = makeExactAllocator(s.scenario.allocator.limits);
  double first = NAN;
  long failing = 0;
  for (long k = 0; k <= 1000; ++k) {
    const Reference ref = c->trajectory().at(k * 1e-3);
    const Vec2 W = c->robot().massMatrix(c->robot().pose(ref.X)) * ref.Xdd;
    const Mat2N S = c->robot().structureMatrix(c->robot().pose(ref.X));
    if (exact->allocate(S, W).status != AllocationStatus::Optimal) {
      ++failing;
      if (std::isnan(first)) first = k * 1e-3;
    }
  }
  EXPECT_DOUBLE_EQ(r.wrench.first_failure_s, first);
  EXPECT_EQ(r.wrench.failed_samples, failing);
  runfiles::Summary sum;
  runner::recordPreflight(r, sum);
  EXPECT_EQ(sum.preflight, "failed");
  EXPECT_DOUBLE_EQ(sum.preflight_first_failure_s, first);
  EXPECT_THAT(sum.preflight_failure, ::testing::HasSubstr("wrench"));
}

TEST(Cli, CheckRunsTheLoaderAndThePreflightAlone) {
  // Exit 0: both pass; 1: the pre-flight fails; 2: a bad scenario.
  std::string out;
  const std::string paths = sourceDir() + "/scenarios/paths/";
  EXPECT_EQ(runCli("check " + paths + "letter_d.yaml", out), 0) << out;
  EXPECT_THAT(out, ::testing::HasSubstr("pre-flight ok"));
  EXPECT_EQ(runCli("check " + paths + "infeasible_fast_path.yaml", out), 1) << out;
  EXPECT_THAT(out, ::testing::HasSubstr("wrench"));
  EXPECT_THAT(out, ::testing::HasSubstr("first at t = 0.007 s"));
  EXPECT_EQ(runCli("check " + paths + "letter_d.yaml --set trajectory.max_speed=-1", out), 2) << out;
  EXPECT_THAT(out, ::testing::HasSubstr("trajectory.max_speed"));
}

TEST(Cli, StrictPreflightRefusesAFailingPathBeforeSimulating) {
  const std::string dir = (fs::temp_directory_path() / "cddr_strict_preflight").string();
  fs::remove_all(dir);
  std::string out;
  EXPECT_EQ(runCli("run " + sourceDir() + "/scenarios/paths/infeasible_fast_path.yaml --strict-preflight --no-render "
                   "--quiet --out " + dir, out), 2) << out;
  EXPECT_THAT(out, ::testing::HasSubstr("--strict-preflight"));
  EXPECT_FALSE(fs::exists(fs::path(dir) / "timeseries.csv")) << "nothing simulated";
  // Without the flag the run goes on, with a warning, and records it.
  EXPECT_EQ(runCli("run " + sourceDir() + "/scenarios/paths/infeasible_fast_path.yaml --no-render --quiet --out " + dir,
                   out), 0) << out;
  EXPECT_THAT(out, ::testing::HasSubstr("warning: pre-flight"));
  const auto sum = runfiles::loadSummary(dir + "/summary.json");
  EXPECT_EQ(sum.preflight, "failed");
  EXPECT_FALSE(sum.preflight_intervals.empty());
  fs::remove_all(dir);
}

TEST(Runner, EveryPathScenarioRunsOnTheReducedPlantToo) {
  // The trajectory types of scenarios/paths/ in the paper's reduced model:
  // each run completes and tracks its reference (peak error below 20 mm;
  // the Simbody runs measured 1.6-17.8 mm, README).
  for (const auto& e : fs::directory_iterator(sourceDir() + "/scenarios/paths")) {
    if (e.path().extension() != ".yaml") continue;
    const auto s = scenario::load(e.path().string(), {"simulation.model=reduced"});
    const auto run = runner::runScenario(s);
    EXPECT_TRUE(run.summary.completed) << e.path() << ": " << run.summary.failure;
    EXPECT_LT(run.summary.peak_error_m, 0.020) << e.path();
  }
}

}  // namespace
}  // namespace cddr

namespace cddr {
namespace {

/// `cddr ARGS` in this process (cli::main, the program's own entry point).
int runInProcess(std::vector<std::string> args) {
  args.insert(args.begin(), "cddr");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  return cli::main(static_cast<int>(argv.size()), argv.data());
}

TEST(NothingTwice, ARunReadsItsPathFileOnceAndBuildsOneController) {
  // Loading builds the model, and the pre-flight, the run and the scene all
  // use it: one read of the path file and one controller per `cddr run`
  // (the pre-flight's ideal-sensing variants share its robot and
  // trajectory). Counted for a CSV path and a G-code program.
  for (const char* file : {"scenarios/paths/spiral_csv.yaml", "scenarios/paths/letter_d.yaml"}) {
    const fs::path out = freshDir("nothing_twice");
    const long reads = scenario::pathFileReads(), builds = scenario::controllersBuilt();
    const int rc = runInProcess({"run", sourceDir() + "/" + file, "--out", out.string(), "--no-render", "--quiet",
                                 "--set", "simulation.duration=0.05"});
    EXPECT_EQ(rc, 0) << file;
    EXPECT_EQ(scenario::pathFileReads() - reads, 1) << file << ": path file reads in one run";
    EXPECT_EQ(scenario::controllersBuilt() - builds, 1) << file << ": controllers built in one run";
    fs::remove_all(out);
  }
}

}  // namespace
}  // namespace cddr
