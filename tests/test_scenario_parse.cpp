// Scenario loading: every documented default, every key, and the round trip
// through toYaml.

#include "scenario_test_support.hpp"

namespace {

using namespace scenario_test;


TEST(ScenarioDefaults, EmptyTextGivesEveryDocumentedDefault) {
  const Scenario s = parseOk("", {}, "runs/empty.yaml");
  EXPECT_EQ(s.name, "empty");  // the origin's stem
  EXPECT_EQ(s.description, "");
  EXPECT_EQ(s.source_file, "runs/empty.yaml");
  EXPECT_EQ(s.frame.cables, 3);
  EXPECT_EQ(s.frame.side_m, 1.0);
  EXPECT_TRUE(s.frame.anchors_m.empty());
  EXPECT_EQ(s.robot.mass_kg, 1.0);
  EXPECT_EQ(s.robot.gravity_mps2, (Point{0.0, 0.0}));
  EXPECT_EQ(s.pulley.radius_m, 0.05);
  EXPECT_EQ(s.pulley.inertia_kgm2, 0.0008);
  EXPECT_EQ(s.pulley.damping_Nms, 0.01);
  EXPECT_EQ(nameOf(s.plant.simbody.cable.model), "rigid");
  EXPECT_EQ(s.plant.simbody.cable.stiffness_EA_N, 1.0e5);
  EXPECT_EQ(s.plant.simbody.cable.damping_Nspm, 10.0);
  EXPECT_TRUE(std::isnan(s.simulation.initial_position_m[0]));
  EXPECT_TRUE(std::isnan(s.simulation.initial_position_m[1]));
  EXPECT_EQ(nameOf(s.trajectory.type), "circle");
  EXPECT_EQ(s.trajectory.circle.center_m, (Point{0.0, 0.0}));
  EXPECT_EQ(s.trajectory.circle.radius_m, 0.2165);
  EXPECT_EQ(s.trajectory.circle.period_s, 1.0);
  EXPECT_EQ(nameOf(s.trajectory.circle.profile), "bang_bang");
  EXPECT_EQ(s.trajectory.circle.start_angle_rad, 0.0);
  EXPECT_EQ(s.trajectory.circle.revolutions, 1.0);
  EXPECT_EQ(nameOf(s.controller.law), "pd_feedforward");
  EXPECT_EQ(s.controller.kp, 2000.0);
  EXPECT_EQ(s.controller.kd, 10.0);
  EXPECT_TRUE(s.controller.feedforward);
  EXPECT_EQ(nameOf(s.controller.virtual_input), "force");
  EXPECT_EQ(s.controller.rate_hz, 0.0);
  EXPECT_FALSE(s.controller.gravity_compensation);  // no gravity, no external force
  EXPECT_EQ(nameOf(s.allocator.method), "ipopt");
  EXPECT_EQ(s.allocator.limits.min_N, 1.0);
  EXPECT_EQ(s.allocator.limits.max_N, kInf);
  EXPECT_EQ(nameOf(s.plant.model), "simbody");
  EXPECT_EQ(s.simulation.duration_s, 1.0);
  EXPECT_EQ(s.simulation.accuracy, 1.0e-6);
  EXPECT_EQ(nameOf(s.plant.integrator), "auto");
  EXPECT_FALSE(s.simulation.stop_outside);
  EXPECT_EQ(s.simulation.sample_hz, 1000.0);
  EXPECT_TRUE(s.notes.empty());
}

TEST(ScenarioDefaults, EmptyEquivalentsAreAllDefaults) {
  Scenario reference = parseOk("", {}, "x.yaml");
  for (const char* text : {"# only a comment\n", "---\n", "~\n", "\n\n  \n",
                           "robot:\ntrajectory: {}\noutput:\n"}) {
    SCOPED_TRACE(std::string("text: ") + text);
    expectSame(parseOk(text, {}, "x.yaml"), reference);
  }
}

TEST(ScenarioDefaults, DefaultConstructedScenarioMatchesEmptyFile) {
  Scenario s = parseOk("", {}, "");
  Scenario d;
  d.name = "scenario";  // an empty origin has no stem
  expectSame(s, d, /*resolved=*/false);  // (a default-constructed scenario's robot is not resolved)
}

TEST(ScenarioDefaults, EmptyOriginStillGivesReadableMessages) {
  EXPECT_THAT(errorOf("robot: {mass: 0}\n", {}, ""),
              HasSubstr("<scenario text>:1: robot.mass: must be > 0 (found `0`)"));
}

TEST(ScenarioDefaults, NameIsTheFileStemUnlessGiven) {
  EXPECT_EQ(parseOk("", {}, "scenarios/paper/fig5_circle.yaml").name, "fig5_circle");
  EXPECT_EQ(parseOk("name: my run\n", {}, "scenarios/paper/fig5_circle.yaml").name, "my run");
}

// ============================================================= every key

TEST(ScenarioParse, HeaderExampleParses) {
  const Scenario s = parseOk(kHeaderExample, {}, "scenarios/paper/example.yaml");
  EXPECT_EQ(s.name, "example");
  EXPECT_EQ(s.frame.cables, 3);
  EXPECT_EQ(s.frame.side_m, 1.0);
  EXPECT_EQ(s.robot.mass_kg, 1.0);
  EXPECT_EQ(s.pulley.inertia_kgm2, 0.0008);
  EXPECT_EQ(nameOf(s.plant.simbody.cable.model), "rigid");
  EXPECT_EQ(s.trajectory.circle.radius_m, 0.2165);
  EXPECT_EQ(nameOf(s.trajectory.circle.profile), "bang_bang");
  EXPECT_EQ(s.controller.kp, 2000.0);
  EXPECT_EQ(s.controller.rate_hz, 0.0);
  EXPECT_EQ(s.allocator.limits.max_N, kInf);
  EXPECT_EQ(s.simulation.accuracy, 1.0e-6);
  EXPECT_EQ(nameOf(s.plant.integrator), "auto");
  EXPECT_EQ(s.simulation.sample_hz, 1000.0);
}

TEST(ScenarioParse, OneOfEverything) {
  const Scenario s = parseOk(kEverything, {}, "dir/everything.yaml");
  EXPECT_EQ(s.name, "everything");
  EXPECT_EQ(s.description, "A test scenario.\nTwo lines, \"quotes\" and a colon: here.\n");
  EXPECT_EQ(s.source_file, "dir/everything.yaml");
  EXPECT_EQ(s.frame.cables, 4);
  EXPECT_EQ(s.frame.side_m, 2.5);
  const std::vector<Point> anchors{{-0.6, -0.5}, {0.6, -0.5}, {0.6, 0.5}, {-0.6, 0.5}};
  EXPECT_EQ(s.frame.anchors_m, anchors);
  EXPECT_EQ(s.robot.mass_kg, 2.5);
  EXPECT_EQ(s.robot.gravity_mps2, (Point{0.0, -9.81}));
  EXPECT_EQ(s.pulley.radius_m, 0.04);
  EXPECT_EQ(s.pulley.inertia_kgm2, 0.0012);
  EXPECT_EQ(s.pulley.damping_Nms, 0.02);
  EXPECT_EQ(nameOf(s.plant.simbody.cable.model), "elastic");
  EXPECT_EQ(s.plant.simbody.cable.stiffness_EA_N, 20000.0);
  EXPECT_EQ(s.plant.simbody.cable.damping_Nspm, 5.5);
  EXPECT_EQ(s.simulation.initial_position_m, (Point{0.05, -0.02}));
  EXPECT_EQ(nameOf(s.trajectory.type), "hold");
  EXPECT_EQ(s.trajectory.circle.center_m, (Point{0.1, 0.05}));
  EXPECT_EQ(s.trajectory.circle.radius_m, 0.15);
  EXPECT_EQ(s.trajectory.circle.period_s, 2.0);
  EXPECT_EQ(nameOf(s.trajectory.circle.profile), "smooth");
  EXPECT_EQ(s.trajectory.circle.start_angle_rad, 90.0 * M_PI / 180.0) << "degrees in the file, radians inside";
  EXPECT_EQ(cddr::scenario::text::degreesFromRadians(s.trajectory.circle.start_angle_rad), 90.0) << "and back";
  EXPECT_EQ(s.trajectory.circle.revolutions, 2.5);
  EXPECT_EQ(nameOf(s.controller.law), "pd_feedforward");
  EXPECT_EQ(s.controller.kp, 1500.0);
  EXPECT_EQ(s.controller.kd, 20.5);
  EXPECT_FALSE(s.controller.feedforward);
  EXPECT_EQ(nameOf(s.controller.virtual_input), "torque");
  EXPECT_EQ(s.controller.rate_hz, 500.0);
  EXPECT_FALSE(s.controller.gravity_compensation);  // the default would be true (gravity is set)
  EXPECT_TRUE(s.notes.empty());
  EXPECT_EQ(nameOf(s.allocator.method), "exact");
  EXPECT_EQ(s.allocator.limits.min_N, 0.5);
  EXPECT_EQ(s.allocator.limits.max_N, 50.0);
  EXPECT_EQ(nameOf(s.plant.model), "reduced");
  EXPECT_EQ(s.simulation.duration_s, 3.0);
  EXPECT_EQ(s.simulation.accuracy, 1.0e-5);
  EXPECT_TRUE(s.simulation.stop_outside);
  EXPECT_EQ(s.simulation.sample_hz, 250.0);
}

TEST(ScenarioParse, OtherAllowedEnumValues) {
  const Scenario s = parseOk(
      "trajectory: {profile: constant}\nrobot: {cable: {model: rigid}}\n"
      "controller: {virtual_input: force}\nallocator: {method: ipopt}\n"
      "simulation: {model: simbody}\n");
  EXPECT_EQ(nameOf(s.trajectory.circle.profile), "constant");
}

TEST(ScenarioParse, MaxTensionInfinitySpellings) {
  for (const char* v : {".inf", ".Inf", ".INF", "+.inf"}) {
    SCOPED_TRACE(v);
    EXPECT_EQ(parseOk(std::string("allocator: {max_tension: ") + v + "}\n").allocator.limits.max_N,
              kInf);
  }
}

TEST(ScenarioParse, NumberSpellings) {
  EXPECT_EQ(parseOk("robot: {mass: 2}\n").robot.mass_kg, 2.0);
  EXPECT_EQ(parseOk("robot: {mass: +2.5}\n").robot.mass_kg, 2.5);
  EXPECT_EQ(parseOk("robot: {mass: .5}\n").robot.mass_kg, 0.5);
  EXPECT_EQ(parseOk("robot: {mass: 5e-1}\n").robot.mass_kg, 0.5);
  EXPECT_EQ(parseOk("robot: {mass: 1.5E+0}\n").robot.mass_kg, 1.5);
  EXPECT_EQ(parseOk("robot: {gravity: [-1, -9.81]}\n").robot.gravity_mps2, (Point{-1.0, -9.81}));
  EXPECT_EQ(parseOk("robot: {cables: +4}\n").frame.cables, 4);
  EXPECT_TRUE(parseOk("controller: {feedforward: True}\n").controller.feedforward);
  EXPECT_FALSE(parseOk("controller: {feedforward: FALSE}\n").controller.feedforward);
}

TEST(ScenarioParse, BlockStyleListsAndFlowStyleMapsMix) {
  const Scenario s = parseOk(
      "robot:\n"
      "  anchors:\n"
      "    - [-1, -1]\n"
      "    - [1, -1]\n"
      "    -\n"
      "      - 1\n"
      "      - 1\n"
      "    - [-1, 1]\n"
      "trajectory: {center: [0.1, 0.1], radius: 0.5}\n");
  EXPECT_EQ(s.frame.cables, 4);
  EXPECT_EQ(s.frame.anchors_m[2], (Point{1.0, 1.0}));
}

TEST(ScenarioParse, AnchorsOverrideCablesAndSide) {
  const Scenario s =
      parseOk("robot: {side: 7, anchors: [[-1, -1], [1, -1], [1, 1], [-1, 1]]}\n"
              "trajectory: {radius: 0.5}\n");
  EXPECT_EQ(s.frame.cables, 4);  // n = anchors.size()
  EXPECT_EQ(s.frame.side_m, 7.0);  // kept, but unused
  EXPECT_EQ(s.robot.anchors_m, s.frame.anchors_m);
  // agreeing cables are fine
  EXPECT_EQ(parseOk("robot: {cables: 4, anchors: [[-1, -1], [1, -1], [1, 1], [-1, 1]]}\n")
                .frame.cables,
            4);
}

TEST(ScenarioParse, AnchorsMayHaveCollinearVertices) {
  // a 2 x 1 frame with two pulleys in the middle of the long sides
  const Scenario s = parseOk(
      "robot: {anchors: [[-1, -0.5], [0, -0.5], [1, -0.5], [1, 0.5], [0, 0.5], [-1, 0.5]]}\n");
  EXPECT_EQ(s.frame.cables, 6);
}

TEST(ScenarioParse, NullMeansTheDocumentedDefault) {
  const Scenario s = parseOk("robot: {anchors: ~, initial_position: null}\n");
  EXPECT_TRUE(s.frame.anchors_m.empty());
  EXPECT_TRUE(std::isnan(s.simulation.initial_position_m[0]));
}

TEST(ScenarioParse, LoadScenarioFromFile) {
  const std::string path = ::testing::TempDir() + "/cddr_load_ok.yaml";
  {
    std::ofstream(path) << kHeaderExample;
  }
  const Scenario s = cddr::scenario::load(path).scenario;
  EXPECT_EQ(s.name, "cddr_load_ok");
  EXPECT_EQ(s.source_file, path);
  EXPECT_EQ(s.trajectory.circle.radius_m, 0.2165);
  std::filesystem::remove(path);
}

TEST(ScenarioParse, AccuracyDefaultsTighterForElasticCables) {
  // absent: 1e-6 for rigid cables, 1e-7 with a note for elastic ones (at
  // 1e-6 their stiff tensions were measured 0.53 N off a tight run)
  Scenario s = parseOk("");
  EXPECT_EQ(s.simulation.accuracy, 1e-6);
  EXPECT_TRUE(s.notes.empty());
  s = parseOk("robot: {cable: {model: elastic}}\n");
  EXPECT_EQ(s.simulation.accuracy, 1e-7);
  EXPECT_THAT(s.notes, ::testing::ElementsAre(HasSubstr("simulation.accuracy: 1e-7 by default for elastic cables")));
  s = parseOk("", {"robot.cable.model=elastic"});
  EXPECT_EQ(s.simulation.accuracy, 1e-7);
  // given: as given, and no note
  s = parseOk("robot: {cable: {model: elastic}}\nsimulation: {accuracy: 1e-6}\n");
  EXPECT_EQ(s.simulation.accuracy, 1e-6);
  EXPECT_TRUE(s.notes.empty());
}

TEST(ScenarioParse, GravityCompensationDefaultsToWhetherThereIsALoad) {
  // absent: on exactly when robot.gravity or robot.external_force is non-zero,
  // and then a note says so
  Scenario s = parseOk("");
  EXPECT_FALSE(s.controller.gravity_compensation);
  EXPECT_TRUE(s.notes.empty());

  const std::string means =
      " (the controller adds -m g - F_ext to the cable wrench the allocator must produce; set it "
      "to false to leave the load to the PD term)";
  s = parseOk("robot: {gravity: [0, -9.81]}\n");
  EXPECT_TRUE(s.controller.gravity_compensation);
  EXPECT_THAT(s.notes, ::testing::ElementsAre(
                           "case.yaml: controller.gravity_compensation: true by default because "
                           "robot.gravity is [0, -9.81]" + means));
  s = parseOk("robot: {external_force: [0, -5]}\n");
  EXPECT_TRUE(s.controller.gravity_compensation);
  EXPECT_THAT(s.notes, ::testing::ElementsAre(HasSubstr("because robot.external_force is [0, -5] (")));
  s = parseOk("robot: {gravity: [0, -9.81], external_force: [1, 0]}\n");
  EXPECT_THAT(s.notes, ::testing::ElementsAre(HasSubstr(
                           "because robot.gravity is [0, -9.81] and robot.external_force is [1, 0] (")));
  s = parseOk("", {"robot.gravity=[0, -1]"});
  EXPECT_TRUE(s.controller.gravity_compensation);
  EXPECT_EQ(s.notes.size(), 1u);
  // replacing the controller section by an override: the note names it
  s = parseOk("robot: {gravity: [0, -1]}\n", {"controller={kp: 100}"});
  EXPECT_THAT(s.notes, ::testing::ElementsAre(::testing::StartsWith(
                           "--set controller={kp: 100}: controller.gravity_compensation: true by default")));

  // given: as given, and no note
  s = parseOk("robot: {gravity: [0, -9.81]}\ncontroller: {gravity_compensation: false}\n");
  EXPECT_FALSE(s.controller.gravity_compensation);
  EXPECT_TRUE(s.notes.empty());
  s = parseOk("controller: {gravity_compensation: true}\n");
  EXPECT_TRUE(s.controller.gravity_compensation);
  EXPECT_TRUE(s.notes.empty());
  expectError("controller:\n  gravity_compensation: yes\n",
              {"case.yaml:2: controller.gravity_compensation: expected `true` or `false`", "(found `yes`)"});

  // the resolved scenario writes the resolved value: no note the second time
  s = parseOk("robot: {external_force: [0, -5]}\n");
  const std::string text = toYaml(s);
  EXPECT_THAT(text, HasSubstr("  gravity_compensation: true\n"));
  const Scenario back = parseOk(text);
  EXPECT_TRUE(back.controller.gravity_compensation);
  EXPECT_TRUE(back.notes.empty());
}

// =============================================================== round trip


TEST(ScenarioRoundTrip, Defaults) { expectRoundTrip(""); }
TEST(ScenarioRoundTrip, HeaderExample) { expectRoundTrip(kHeaderExample); }
TEST(ScenarioRoundTrip, OneOfEverything) { expectRoundTrip(kEverything); }

TEST(ScenarioRoundTrip, NumbersThatNeedAllTheirDigits) {
  expectRoundTrip(
      "robot: {mass: 0.30000000000000004, side: 1.2345678901234567, gravity: [1e-300, -3.3e7],\n"
      "        pulley: {inertia: 6.02214076e-23}, initial_position: [0.1, 0.07071067811865475]}\n"
      "trajectory: {radius: 0.33333333333333331, start_angle_deg: -123456789.125}\n"
      "allocator: {min_tension: 0, max_tension: 1e15}\n"
      "controller: {kp: 123456789012345678}\n");
}

TEST(ScenarioRoundTrip, AwkwardStrings) {
  expectRoundTrip(
      "name: \"a: b # c, [d] 'e' \\\"f\\\" g\"\n"  // a name cannot hold a `\\` (a folder)
      "description: \"tab\\there, newline\\nthere, unicode \\u00e9, \\\\, trailing space \"\n");
  expectRoundTrip("name: 'true'\ndescription: '123'\n");
  expectRoundTrip("description: ''\n");
}

TEST(ScenarioRoundTrip, ToYamlWritesEveryKey) {
  const std::string text = toYaml(parseOk(""));
  for (const char* key :
       {"name:", "description:", "robot:", "cables:", "side:", "anchors:", "mass:", "gravity:",
        "pulley:", "radius:", "inertia:", "damping:", "cable:", "model:", "stiffness_EA:",
        "initial_position:", "trajectory:", "type:", "center:", "period:", "profile:",
        "start_angle_deg:", "revolutions:", "controller:", "law:", "kp:", "kd:", "feedforward:",
        "virtual_input:", "rate_hz:", "gravity_compensation:", "allocator:", "method:", "min_tension:", "max_tension:",
        "simulation:", "duration:", "accuracy:", "stop_outside:", "output:", "sample_hz:"})
    EXPECT_THAT(text, HasSubstr(key));
  EXPECT_THAT(text, HasSubstr("max_tension: .inf"));
  EXPECT_THAT(text, HasSubstr("anchors: ~"));
  EXPECT_THAT(text, HasSubstr("initial_position: ~"));
}

TEST(ScenarioRoundTrip, ToYamlResolvesCablesFromExplicitAnchors) {
  Scenario s;
  s.frame.cables = 3;  // stale: the anchors say 4
  s.frame.anchors_m = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  const Scenario back = parseOk(toYaml(s), {}, "");
  EXPECT_EQ(back.frame.cables, 4);
  EXPECT_EQ(back.frame.anchors_m, s.frame.anchors_m);
}

}  // namespace

namespace {

using namespace scenario_test;

TEST(ScenarioNotes, APathLongerThanTheRunIsNamedWithTheDurationThatRunsItAll) {
  // A 2 s circle in a 1 s run: the note names the key, both times and the
  // duration that runs the whole path plus the 0.5 s settling time.
  const Scenario s = parseOk("trajectory: {period: 2.0}\nsimulation: {duration: 1.0}\n");
  const auto note = std::find_if(s.notes.begin(), s.notes.end(),
                                 [](const std::string& n) { return n.find("the path takes") != std::string::npos; });
  ASSERT_NE(note, s.notes.end()) << "no note about the path's length";
  EXPECT_THAT(*note, HasSubstr("simulation.duration"));
  EXPECT_THAT(*note, HasSubstr("the path takes 2 s but the run lasts 1 s"));
  EXPECT_THAT(*note, HasSubstr("`simulation.duration: 2.5`"));
  for (const char* fits : {"trajectory: {period: 2.0}\nsimulation: {duration: 2.0}\n",
                           "trajectory: {type: hold}\nsimulation: {duration: 0.5}\n"}) {
    const Scenario t = parseOk(fits);
    for (const std::string& n : t.notes) EXPECT_THAT(n, Not(HasSubstr("the path takes"))) << fits;
  }
}

}  // namespace
