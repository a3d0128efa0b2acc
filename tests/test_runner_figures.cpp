// Figures that must not mislead (tracking error, drivetrain, slack and outside
// times), every choice building a run, sequences and the pre-flight, and
// nothing done twice per run.

#include "runner_test_support.hpp"

namespace cddr {
namespace {

using namespace cddr::runner_test;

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
  // (the run must not stop at the last sample, 1.43 s, and report "completed").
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
