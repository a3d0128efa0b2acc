// The runner's summaries from known series, the files a run writes, the CLI's
// first answers, the rendering module, the integrator choice and anchored
// allocations.

#include "runner_test_support.hpp"

namespace cddr {
namespace {

using namespace cddr::runner_test;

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
// case, positions within 1e-9 m (the integrator's accuracy on these cases; measured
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


}  // namespace
}  // namespace cddr
