// Scenario loading: defaults, every key, round trip, strict rejections (each
// message must name origin, line, key and value), anchor polygons, overrides.
#include "describe.hpp"
#include "paper.hpp"
#include "scenario.hpp"
#include "scenario_schema.hpp"
#include "scenario_text.hpp"
#include "run_files.hpp"

#include "fuzz/overrides_input.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "choice_overrides.hpp"
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <typeinfo>
#include <type_traits>
#include <optional>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <initializer_list>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

namespace {

using Point = cddr::Vec2;
using cddr::scenario::Scenario;
using cddr::scenario::ScenarioError;
using cddr::scenario::toYaml;
using ::testing::HasSubstr;
using ::testing::Not;

const double kInf = std::numeric_limits<double>::infinity();

/// A choice's name as the file writes it (choices.hpp), for comparisons
/// with the text of a scenario.
template <class E>
std::string nameOf(E value) {
  namespace sc = cddr::scenario;
  if constexpr (std::is_same_v<E, cddr::CableModel>) return sc::choiceName(sc::cableModels(), "", value);
  if constexpr (std::is_same_v<E, cddr::TrajectoryType>) return sc::choiceName(sc::trajectoryTypes(), "", value);
  if constexpr (std::is_same_v<E, cddr::CircleProfile>) return sc::choiceName(sc::circleProfiles(), "", value);
  if constexpr (std::is_same_v<E, cddr::ControlLaw>) return sc::choiceName(sc::controlLaws(), "", value);
  if constexpr (std::is_same_v<E, cddr::VirtualInput>) return sc::choiceName(sc::virtualInputs(), "", value);
  if constexpr (std::is_same_v<E, cddr::AllocatorMethod>) return sc::choiceName(sc::allocatorMethods(), "", value);
  if constexpr (std::is_same_v<E, cddr::PlantModel>) return sc::choiceName(sc::plantModels(), "", value);
  if constexpr (std::is_same_v<E, std::optional<cddr::SimbodyIntegrator>>)
    return sc::choiceName(sc::integrators(), "", value);
  if constexpr (std::is_same_v<E, cddr::WaypointInterpolation>)
    return sc::choiceName(sc::waypointInterpolations(), "", value);
  if constexpr (std::is_same_v<E, cddr::Exit>) return sc::choiceName(sc::pulleyExits(), "", value);
  if constexpr (std::is_same_v<E, cddr::Wrap>) return sc::choiceName(sc::pulleyWraps(), "", value);
  if constexpr (std::is_same_v<E, cddr::SpeedProfile>) return sc::choiceName(sc::speedProfiles(), "", value);
  if constexpr (std::is_same_v<E, cddr::Allocation>) return sc::choiceName(sc::allocations(), "", value);
  if constexpr (std::is_same_v<E, cddr::RateMeasurement>) return sc::choiceName(sc::rateMeasurements(), "", value);
  if constexpr (std::is_same_v<E, cddr::OrientationProfile>)
    return sc::choiceName(sc::orientationProfiles(), "", value);
}
std::vector<std::string> namesOf(const std::vector<cddr::Wrap>& wraps) {
  std::vector<std::string> out;
  for (cddr::Wrap w : wraps) out.push_back(nameOf(w));
  return out;
}

/// The what() of the ScenarioError that parsing throws; a test failure (and
/// "<no error>") if it does not throw.
std::string errorOf(const std::string& yaml, const std::vector<std::string>& overrides = {},
                    const std::string& origin = "case.yaml") {
  try {
    cddr::scenario::parse(yaml, origin, overrides);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ScenarioError, but this parsed fine:\n" << yaml;
  return "<no error>";
}

/// Every one of `parts` must occur in the error message of `yaml`.
void expectError(const std::string& yaml, std::initializer_list<std::string> parts,
                 const std::vector<std::string>& overrides = {}) {
  const std::string msg = errorOf(yaml, overrides);
  for (const std::string& p : parts)
    EXPECT_THAT(msg, HasSubstr(p)) << "scenario text:\n" << yaml;
}

/// Parses or fails the test with the message.
Scenario parseOk(const std::string& yaml, const std::vector<std::string>& overrides = {},
                 const std::string& origin = "case.yaml") {
  try {
    return cddr::scenario::parse(yaml, origin, overrides).scenario;
  } catch (const ScenarioError& e) {
    ADD_FAILURE() << "unexpected ScenarioError:\n" << e.what() << "\nfor scenario text:\n" << yaml;
    return Scenario{};
  }
}

/// Key-by-key equality through the schema's own binding: every key's value
/// as the resolved file writes it (the shortest text that reads back to the
/// same double, so equal text is bitwise equality), and the robot the loader
/// resolved (anchors and pulleys) bit for bit.
void expectSame(const Scenario& a, const Scenario& b, bool resolved = true) {
  EXPECT_EQ(a.source_file, b.source_file);
  for (const auto& f : cddr::scenario::schema::fields())
    EXPECT_EQ(cddr::scenario::schema::yamlValue(f, a), cddr::scenario::schema::yamlValue(f, b)) << "key " << f.path;
  if (!resolved) return;
  EXPECT_EQ(a.robot.anchors_m, b.robot.anchors_m);
  ASSERT_EQ(a.robot.pulleys.size(), b.robot.pulleys.size());
  for (std::size_t i = 0; i < a.robot.pulleys.size(); ++i) {
    EXPECT_EQ(a.robot.pulleys[i].radius_m, b.robot.pulleys[i].radius_m) << "pulley " << i + 1;
    EXPECT_EQ(a.robot.pulleys[i].wrap, b.robot.pulleys[i].wrap) << "pulley " << i + 1;
  }
}

/// The example in scenario.hpp's comment, verbatim (the shape of the files
/// under scenarios/paper/).
const char* const kHeaderExample = R"(robot: {cables: 3, side: 1.0, mass: 1.0, gravity: [0, 0],
        pulley: {radius: 0.05, inertia: 0.0008, damping: 0.01},
        cable: {model: rigid}}
trajectory: {type: circle, center: [0, 0], radius: 0.2165, period: 1.0,
             profile: bang_bang}
controller: {kp: 2000, kd: 10, feedforward: true, virtual_input: force,
             rate_hz: 0}
allocator: {method: ipopt, min_tension: 1.0, max_tension: .inf}
simulation: {model: simbody, duration: 1.0, accuracy: 1.0e-6}
output: {sample_hz: 1000}
)";

/// Every key, each with a value different from its default (controller.law
/// has a single allowed value, so it can only be written explicitly).
const char* const kEverything = R"(# every key set
name: everything
description: |
  A test scenario.
  Two lines, "quotes" and a colon: here.
robot:
  cables: 4
  side: 2.5
  anchors: [[-0.6, -0.5], [0.6, -0.5], [0.6, 0.5], [-0.6, 0.5]]
  mass: 2.5
  gravity: [0.0, -9.81]
  pulley:
    radius: 0.04
    inertia: 0.0012
    damping: 0.02
  cable:
    model: elastic
    stiffness_EA: 20000
    damping: 5.5
  initial_position: [0.05, -0.02]
trajectory:
  type: hold
  center: [0.1, 0.05]
  radius: 0.15
  period: 2.0
  profile: smooth
  start_angle_deg: 90
  revolutions: 2.5
controller:
  law: pd_feedforward
  kp: 1500
  kd: 20.5
  feedforward: false
  virtual_input: torque
  rate_hz: 500
  gravity_compensation: false
allocator:
  method: exact
  min_tension: 0.5
  max_tension: 50
simulation:
  model: reduced
  duration: 3.0
  accuracy: 1.0e-5
  stop_outside: true
output:
  sample_hz: 250
)";

// ================================================================ defaults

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

void expectRoundTrip(const std::string& yaml) {
  const Scenario s = parseOk(yaml, {}, "rt/source.yaml");
  const std::string text = toYaml(s);
  SCOPED_TRACE("toYaml gave:\n" + text);
  expectSame(parseOk(text, {}, "rt/source.yaml"), s);
  EXPECT_EQ(toYaml(parseOk(text, {}, "rt/source.yaml")), text);  // a fixed point
}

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

// ========================================================== anchor polygons

// Tolerance: the vertices are R cos(theta), R sin(theta) with R = L/(2 sin(pi/n));
// each is a handful of correctly rounded operations on O(1) numbers, so the
// error is a few ulp (~1e-16). 1e-12 is far above round-off and far below any
// mistake in the geometry.
constexpr double kTol = 1e-12;

/// The loaded anchors of the regular polygon of `cables` and `side`.
std::vector<Point> anchorsOf(int cables, double side) {
  return parseOk("robot: {cables: " + std::to_string(cables) + ", side: " + cddr::scenario::text::formatNumber(side) +
                 "}\ntrajectory: {radius: 0.01}\n")
      .robot.anchors_m;
}

void expectPoints(const std::vector<Point>& got, const std::vector<Point>& want) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    EXPECT_NEAR(got[i][0], want[i][0], kTol) << "x of anchor " << i;
    EXPECT_NEAR(got[i][1], want[i][1], kTol) << "y of anchor " << i;
  }
}

TEST(ScenarioAnchors, TriangleExactCoordinates) {
  for (double L : {1.0, 0.5, 3.0}) {
    SCOPED_TRACE("L = " + std::to_string(L));
    const double s3 = std::sqrt(3.0);
    expectPoints(anchorsOf(3, L),
                 {{-L / 2, -L / (2 * s3)}, {L / 2, -L / (2 * s3)}, {0.0, L / s3}});
  }
}

TEST(ScenarioAnchors, SquareExactCoordinates) {
  expectPoints(anchorsOf(4, 2.0), {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}});
}

TEST(ScenarioAnchors, RegularPolygonsAreCcwWithBottomEdgeFirst) {
  for (int n = 3; n <= 12; ++n) {
    SCOPED_TRACE("n = " + std::to_string(n));
    const std::vector<Point> A = anchorsOf(n, 1.5);
    ASSERT_EQ(A.size(), static_cast<std::size_t>(n));
    double cx = 0, cy = 0;
    for (const Point& p : A) cx += p[0] / n, cy += p[1] / n;
    EXPECT_NEAR(cx, 0.0, kTol);
    EXPECT_NEAR(cy, 0.0, kTol);
    EXPECT_NEAR(A[0][1], A[1][1], kTol) << "first edge horizontal";
    EXPECT_LT(A[0][0], A[1][0]) << "first edge left to right (lower left first)";
    for (int k = 0; k < n; ++k) {
      const Point& a = A[k];
      const Point& b = A[(k + 1) % n];
      const Point& c = A[(k + 2) % n];
      EXPECT_NEAR(std::hypot(b[0] - a[0], b[1] - a[1]), 1.5, kTol) << "side " << k;
      EXPECT_GE(a[1], A[0][1] - kTol) << "the first edge is the bottom";
      EXPECT_GT((b[0] - a[0]) * (c[1] - b[1]) - (b[1] - a[1]) * (c[0] - b[0]), 0.0)
          << "counter-clockwise turn at " << (k + 1) % n;
    }
  }
}

TEST(ScenarioAnchors, ExplicitListIsTheRobotsAnchors) {
  const Scenario s = parseOk("robot: {anchors: [[-1, -1], [2, -1], [0.5, 3]]}\ntrajectory: {radius: 0.2}\n");
  EXPECT_EQ(s.robot.anchors_m, (std::vector<Point>{{-1, -1}, {2, -1}, {0.5, 3}}));
  EXPECT_EQ(s.robot.pulleys.size(), 3u) << "one pulley per anchor";
}

TEST(ScenarioAnchors, InvalidRegularPolygonThrows) {
  EXPECT_THROW(cddr::regularPolygonAnchors(2, 1.0), std::invalid_argument);
  EXPECT_THROW(cddr::regularPolygonAnchors(3, 0.0), std::invalid_argument);
}

// ============================================================== rejections

TEST(ScenarioReject, UnknownTopLevelKey) {
  expectError("robot: {mass: 1}\ntrajectroy: {radius: 0.1}\n",
              {"case.yaml:2:", "unknown key `trajectroy`", "did you mean `trajectory`?"});
}

TEST(ScenarioReject, UnknownNestedKeyWithSuggestion) {
  expectError("robot:\n  pulley:\n    radis: 0.05\n",
              {"case.yaml:3:", "unknown key `robot.pulley.radis`",
               "did you mean `robot.pulley.radius`?", "radius, inertia, damping"});
}

TEST(ScenarioReject, UnknownKeyInFlowMap) {
  expectError("\n\nrobot: {mass: 1, cabels: 3}\n",
              {"case.yaml:3:", "unknown key `robot.cabels`", "did you mean `robot.cables`?"});
}

TEST(ScenarioReject, MisplacedKeySuggestsItsSection) {
  expectError("simulation:\n  sample_hz: 100\n",
              {"case.yaml:2:", "unknown key `simulation.sample_hz`",
               "did you mean `output.sample_hz`?"});
}

TEST(ScenarioReject, UnknownKeyWithTheSameFirstWord) {
  expectError("output:\n  sample_rate: 100\n",
              {"case.yaml:2:", "unknown key `output.sample_rate`",
               "did you mean `output.sample_hz`?"});
}

TEST(ScenarioReject, UnknownKeyWithoutCloseMatchListsTheKeys) {
  const std::string msg = errorOf("output: {colour: blue}\n");
  EXPECT_THAT(msg, HasSubstr("case.yaml:1: unknown key `output.colour`"));
  EXPECT_THAT(msg, Not(HasSubstr("did you mean")));
  EXPECT_THAT(msg, HasSubstr("sample_hz"));
}

TEST(ScenarioReject, DuplicateKey) {
  expectError("robot:\n  mass: 1\n  mass: 2\n",
              {"case.yaml:3:", "robot.mass", "duplicate key", "line 2"});
}

TEST(ScenarioReject, StringWhereNumberExpected) {
  expectError("robot:\n  mass: heavy\n",
              {"case.yaml:2:", "robot.mass", "expected a number", "found `heavy`"});
}

TEST(ScenarioReject, QuotedNumberIsAString) {
  expectError("simulation:\n  duration: \"1.0\"\n",
              {"case.yaml:2:", "simulation.duration", "expected a number, found a quoted string",
               "`\"1.0\"`"});
}

TEST(ScenarioReject, NumberWithTrailingGarbage) {
  expectError("robot: {mass: 1.0kg}\n", {"case.yaml:1:", "robot.mass", "`1.0kg`"});
  expectError("robot: {mass: 1,5}\n", {"case.yaml:1:", "robot"});  // YAML: a flow map entry `5`
}

TEST(ScenarioReject, NullWhereNumberExpected) {
  expectError("robot:\n  mass:\n  side: 1\n",
              {"case.yaml:2:", "robot.mass", "expected a number, found nothing (null)"});
}

TEST(ScenarioReject, MapWhereListExpected) {
  expectError("robot:\n  gravity: {x: 0, y: -9.81}\n",
              {"case.yaml:2:", "robot.gravity", "expected a point [x, y]", "found a map",
               "`{x: 0, y: -9.81}`"});
}

TEST(ScenarioReject, PointWithWrongLength) {
  expectError("trajectory:\n  center: [0, 0, 0]\n",
              {"case.yaml:2:", "trajectory.center", "a list of 2 numbers", "found a list of 3",
               "`[0, 0, 0]`"});
  expectError("trajectory:\n  center: [0]\n",
              {"case.yaml:2:", "trajectory.center", "found a list of 1", "`[0]`"});
  expectError("trajectory:\n  center: 0\n",
              {"case.yaml:2:", "trajectory.center", "found a number", "`0`"});
}

TEST(ScenarioReject, PointWithNonNumber) {
  expectError("trajectory:\n  center: [0, north]\n",
              {"case.yaml:2:", "trajectory.center",
               "expected a number as y, found a string `north`", "`[0, north]`"});
}

TEST(ScenarioReject, ListWhereMapExpected) {
  expectError("robot: [1, 2]\n",
              {"case.yaml:1:", "robot", "expected a map", "found a list of 2", "`[1, 2]`"});
}

TEST(ScenarioReject, ScalarWhereMapExpected) {
  expectError("\nrobot: 3\n", {"case.yaml:2:", "robot", "expected a map", "`3`"});
}

TEST(ScenarioReject, TopLevelNotAMap) {
  expectError("- robot\n- trajectory\n", {"case.yaml:1:", "top level must be a map"});
  expectError("just text\n", {"case.yaml:1:", "top level must be a map", "`just text`"});
}

TEST(ScenarioReject, NonIntegerCables) {
  expectError("robot:\n  cables: 3.5\n",
              {"case.yaml:2:", "robot.cables", "expected an integer", "`3.5`"});
  expectError("robot:\n  cables: three\n",
              {"case.yaml:2:", "robot.cables", "expected an integer", "`three`"});
}

TEST(ScenarioReject, NonBooleanFeedforward) {
  expectError("controller:\n  feedforward: 1\n",
              {"case.yaml:2:", "controller.feedforward", "expected `true` or `false`", "`1`"});
  expectError("controller:\n  feedforward: yes\n",
              {"case.yaml:2:", "controller.feedforward", "`yes`"});
}

TEST(ScenarioReject, NonBooleanStopOutside) {
  expectError("simulation:\n  stop_outside: 1\n",
              {"case.yaml:2:", "simulation.stop_outside", "expected `true` or `false`", "`1`"});
  EXPECT_TRUE(parseOk("", {"simulation.stop_outside=true"}).simulation.stop_outside);
}

TEST(ScenarioReject, NonStringName) {
  expectError("name: [a, b]\n", {"case.yaml:1:", "name", "expected a string", "`[a, b]`"});
  expectError("description: {a: 1}\n", {"case.yaml:1:", "description", "expected a string"});
  expectError("name: ''\n", {"case.yaml:1:", "name", "must not be empty"});
}

TEST(ScenarioReject, NameMustBeAnOutputFolderName) {
  // the run writes to out/<name>
  struct BadName {
    std::string yaml;
    std::string found;
    std::string problem;
  };
  for (const BadName& b : std::vector<BadName>{
           {"name: runs/a\n", "`runs/a`", "must not contain a path separator (`/` or `\\`)"},
           {"name: ../../etc\n", "`../../etc`", "must not contain a path separator"},
           {"name: /tmp/x\n", "`/tmp/x`", "must not contain a path separator"},
           {"name: 'a\\b'\n", "`\"a\\\\b\"`", "must not contain a path separator"},
           {"name: .\n", "`.`", "must not be `.` or `..`"},
           {"name: '..'\n", "`\"..\"`", "must not be `.` or `..`"},
           {"name: ''\n", "`\"\"`", "must not be empty"},
           {"name: -rf\n", "`-rf`", "must not start with `-`"},
           {"name: \"a\\tb\"\n", "`\"a\\tb\"`", "must not contain control characters"},
           {"name: \"a\\x1bb\"\n", "`\"a\\x1bb\"`", "must not contain control characters"},
           {"name: \"a\\u009bb\"\n", "`\"a\\xc2\\x9bb\"`", "must not contain control characters"},
           {"name: " + std::string(246, 'n') + "\n", "`\"nnn", "must be at most 245 bytes long (it has 246)"},
       }) {
    SCOPED_TRACE(b.yaml);
    expectError(b.yaml, {"case.yaml:1: name: " + b.problem, "out/<name>", "(found " + b.found});
  }
  // an override is checked the same way
  EXPECT_THAT(errorOf("", {"name=a/b"}), HasSubstr("--set name=a/b: name: must not contain a path separator"));
  // and so is the default, the file's stem
  EXPECT_THAT(errorOf("", {}, "runs/-x.yaml"),
              HasSubstr("runs/-x.yaml: name: must not start with `-` (commands would read the folder's "
                        "name as an option); it names the run's output folder out/<name> (the default is "
                        "the file's stem: set `name:`) (found `-x`, the default)"));
  EXPECT_EQ(parseOk("name: good\n", {}, "runs/-x.yaml").name, "good");
  // what a folder may be called
  for (const char* ok : {"fig 5, take 2", "caf\xc3\xa9", "..a", ".hidden", "a.b", "x-", "name_with-dash"})
    EXPECT_EQ(parseOk(std::string("name: \"") + ok + "\"\n").name, ok);
  EXPECT_EQ(parseOk("name: " + std::string(245, 'n') + "\n").name.size(), 245u);
}

TEST(ScenarioReject, MultipleDocuments) {
  expectError("robot: {mass: 1}\n---\nrobot: {mass: 2}\n",
              {"case.yaml:", "2 YAML documents", "exactly one"});
}

TEST(ScenarioReject, YamlSyntaxError) {
  expectError("robot:\n  mass: 1\n  gravity: [0, 0\n", {"case.yaml:", "invalid YAML"});
  expectError("robot:\n  mass: 1\n mass: 2\n", {"case.yaml:3:", "invalid YAML"});
}

TEST(ScenarioReject, MissingFileNamesThePath) {
  const std::string path = ::testing::TempDir() + "/cddr_no_such_dir/missing.yaml";
  try {
    cddr::scenario::load(path);
    ADD_FAILURE() << "no error for a missing file";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path));
    EXPECT_THAT(e.what(), HasSubstr("does not exist"));
  }
  try {
    cddr::scenario::load(::testing::TempDir());
    ADD_FAILURE() << "no error for a directory";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr("is a directory"));
  }
}

TEST(ScenarioReject, LoadScenarioReportsFileAndLine) {
  const std::string path = ::testing::TempDir() + "/cddr_bad_line.yaml";
  {
    std::ofstream(path) << "# comment\n\nrobot:\n  # another\n  mass: -2\n";
  }
  try {
    cddr::scenario::load(path);
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ":5: robot.mass: must be > 0 (found `-2`)"));
  }
  std::filesystem::remove(path);
}

// ---- non-physical values: one row per rule, every message must carry
// origin:line, the key and the value as written

struct Bad {
  const char* yaml;
  const char* where;    // "case.yaml:<line>:"
  const char* key;
  const char* found;    // "`<value>`"
  const char* problem;  // a piece of the explanation
};

void PrintTo(const Bad& b, std::ostream* os) { *os << b.key << " = " << b.found; }

class ScenarioNonPhysical : public ::testing::TestWithParam<Bad> {};

TEST_P(ScenarioNonPhysical, IsRejectedWithFileLineKeyValue) {
  const Bad& b = GetParam();
  expectError(b.yaml, {b.where, b.key, b.found, b.problem});
}

INSTANTIATE_TEST_SUITE_P(
    Rules, ScenarioNonPhysical,
    ::testing::Values(
        Bad{"robot:\n  mass: 0\n", "case.yaml:2:", "robot.mass", "`0`", "must be > 0"},
        Bad{"robot:\n  mass: -1.5\n", "case.yaml:2:", "robot.mass", "`-1.5`", "must be > 0"},
        Bad{"robot:\n  side: 0\n", "case.yaml:2:", "robot.side", "`0`", "must be > 0"},
        Bad{"robot:\n  side: -1\n", "case.yaml:2:", "robot.side", "`-1`", "must be > 0"},
        Bad{"robot:\n  cables: 2\n", "case.yaml:2:", "robot.cables", "`2`", "must be >= 3"},
        Bad{"robot:\n  cables: -3\n", "case.yaml:2:", "robot.cables", "`-3`", "must be >= 3"},
        Bad{"robot:\n  cables: 1001\n", "case.yaml:2:", "robot.cables", "`1001`", "<= 1000"},
        Bad{"robot:\n  anchors: [[0, 0], [1, 0]]\n", "case.yaml:2:", "robot.anchors",
            "`[[0, 0], [1, 0]]`", "at least 3 anchors"},
        Bad{"robot:\n  anchors: []\n", "case.yaml:2:", "robot.anchors", "`[]`",
            "at least 3 anchors"},
        Bad{"robot:\n  pulley:\n    radius: 0\n", "case.yaml:3:", "robot.pulley.radius", "`0`",
            "must be > 0"},
        Bad{"robot:\n  pulley:\n    inertia: -1e-4\n", "case.yaml:3:", "robot.pulley.inertia",
            "`-1e-4`", "must be > 0"},
        Bad{"robot:\n  pulley:\n    damping: -0.01\n", "case.yaml:3:", "robot.pulley.damping",
            "`-0.01`", "must be >= 0"},
        Bad{"robot:\n  cable:\n    model: elastic\n    stiffness_EA: 0\n", "case.yaml:4:",
            "robot.cable.stiffness_EA", "`0`", "must be > 0"},
        Bad{"robot:\n  cable:\n    model: elastic\n    stiffness_EA: -5e4\n", "case.yaml:4:",
            "robot.cable.stiffness_EA", "`-5e4`", "must be > 0"},
        Bad{"robot:\n  cable:\n    damping: -1\n", "case.yaml:3:", "robot.cable.damping", "`-1`",
            "must be >= 0"},
        Bad{"allocator:\n  min_tension: -1\n", "case.yaml:2:", "allocator.min_tension", "`-1`",
            "must be >= 0"},
        Bad{"allocator:\n  min_tension: 10\n  max_tension: 5\n", "case.yaml:3:",
            "allocator.max_tension", "`5`", "greater than allocator.min_tension"},
        Bad{"allocator:\n  min_tension: 5\n  max_tension: 5\n", "case.yaml:3:",
            "allocator.max_tension", "`5`", "greater than allocator.min_tension"},
        Bad{"allocator:\n  max_tension: -.inf\n", "case.yaml:2:", "allocator.max_tension",
            "`-.inf`", "greater than allocator.min_tension"},
        Bad{"allocator:\n  min_tension: .inf\n", "case.yaml:2:", "allocator.min_tension",
            "`.inf`", "must be finite"},
        Bad{"simulation:\n  duration: 0\n", "case.yaml:2:", "simulation.duration", "`0`",
            "must be > 0"},
        Bad{"simulation:\n  accuracy: 0\n", "case.yaml:2:", "simulation.accuracy", "`0`",
            "(0, 1e-2]"},
        Bad{"simulation:\n  accuracy: 0.0100001\n", "case.yaml:2:", "simulation.accuracy",
            "`0.0100001`", "(0, 1e-2]"},
        Bad{"simulation:\n  accuracy: -1e-7\n", "case.yaml:2:", "simulation.accuracy", "`-1e-7`",
            "(0, 1e-2]"},
        Bad{"output:\n  sample_hz: 0\n", "case.yaml:2:", "output.sample_hz", "`0`", "must be > 0"},
        Bad{"controller:\n  rate_hz: -1\n", "case.yaml:2:", "controller.rate_hz", "`-1`",
            "must be >= 0"},
        Bad{"controller:\n  kp: -1\n", "case.yaml:2:", "controller.kp", "`-1`", "must be >= 0"},
        Bad{"controller:\n  kd: -0.5\n", "case.yaml:2:", "controller.kd", "`-0.5`",
            "must be >= 0"},
        Bad{"trajectory:\n  radius: 0\n", "case.yaml:2:", "trajectory.radius", "`0`",
            "must be > 0"},
        Bad{"trajectory:\n  radius: -0.1\n", "case.yaml:2:", "trajectory.radius", "`-0.1`",
            "must be > 0"},
        Bad{"trajectory:\n  period: 0\n", "case.yaml:2:", "trajectory.period", "`0`",
            "must be > 0"},
        Bad{"trajectory:\n  revolutions: -1\n", "case.yaml:2:", "trajectory.revolutions", "`-1`",
            "must be > 0"},
        Bad{"robot:\n  mass: .nan\n", "case.yaml:2:", "robot.mass", "`.nan`", "NaN"},
        Bad{"trajectory:\n  center: [.NaN, 0]\n", "case.yaml:2:", "trajectory.center",
            "`[.NaN, 0]`", "NaN"},
        Bad{"robot:\n  anchors: [[0, 0], [1, 0], [.nan, 1]]\n", "case.yaml:2:",
            "robot.anchors[3]", "`[.nan, 1]`", "NaN"},
        Bad{"controller:\n  kp: .nan\n", "case.yaml:2:", "controller.kp", "`.nan`", "NaN"},
        Bad{"allocator:\n  max_tension: .nan\n", "case.yaml:2:", "allocator.max_tension",
            "`.nan`", "NaN"},
        Bad{"robot:\n  mass: .inf\n", "case.yaml:2:", "robot.mass", "`.inf`", "must be finite"},
        Bad{"robot:\n  mass: 1e999\n", "case.yaml:2:", "robot.mass", "`1e999`", "out of the range"},
        Bad{"robot:\n  initial_position: [.nan, .nan]\n", "case.yaml:2:",
            "robot.initial_position", "`[.nan, .nan]`", "NaN"}));

// ---- enum strings: the message lists the allowed values

struct BadEnum {
  const char* yaml;
  const char* key;
  const char* found;
  const char* allowed;
};

void PrintTo(const BadEnum& b, std::ostream* os) { *os << b.key << " = " << b.found; }

class ScenarioUnknownEnum : public ::testing::TestWithParam<BadEnum> {};

TEST_P(ScenarioUnknownEnum, ListsTheAllowedValues) {
  const BadEnum& b = GetParam();
  expectError(b.yaml, {"case.yaml:2:", b.key, b.found, "unknown value", b.allowed});
}

INSTANTIATE_TEST_SUITE_P(
    Keys, ScenarioUnknownEnum,
    ::testing::Values(
        BadEnum{"robot:\n  cable: {model: stretchy}\n", "robot.cable.model", "`stretchy`",
                "allowed: rigid, elastic"},
        BadEnum{"trajectory:\n  type: square\n", "trajectory.type", "`square`",
                "allowed: circle, hold"},
        BadEnum{"trajectory:\n  profile: bangbang\n", "trajectory.profile", "`bangbang`",
                "allowed: bang_bang, smooth, constant"},
        BadEnum{"controller:\n  law: pid\n", "controller.law", "`pid`", "allowed: pd_feedforward"},
        BadEnum{"controller:\n  virtual_input: Force\n", "controller.virtual_input", "`Force`",
                "allowed: force, torque"},
        BadEnum{"allocator:\n  method: qp\n", "allocator.method", "`qp`", "allowed: ipopt, exact"},
        BadEnum{"controller:\n  rate_measurement: tacho\n", "controller.rate_measurement", "`tacho`",
                "allowed: exact, differenced"},
        BadEnum{"simulation:\n  model: 3\n", "simulation.model", "`3`",
                "allowed: simbody, reduced"}));

TEST(ScenarioReject, DifferencedRatesNeedASampledController) {
  expectError("controller:\n  rate_measurement: differenced\n",
              {"case.yaml:2:", "controller.rate_measurement", "`differenced`", "controller.rate_hz > 0"});
}

TEST(ScenarioReject, UnknownEnumSuggestsTheClosestValue) {
  expectError("robot:\n  cable: {model: rigd}\n", {"did you mean `rigid`?"});
  expectError("trajectory:\n  profile: bang-bang\n", {"did you mean `bang_bang`?"});
}

TEST(ScenarioReject, EnumGivenAList) {
  expectError("trajectory:\n  type: [circle]\n",
              {"case.yaml:2:", "trajectory.type", "found a list of 1", "circle, hold"});
}

// ---- anchors

TEST(ScenarioReject, AnchorsAndCablesDisagree) {
  expectError("robot:\n  cables: 4\n  anchors: [[0, 0], [1, 0], [0, 1]]\n",
              {"case.yaml:2:", "robot.cables", "`4`", "disagrees with robot.anchors", "3 anchors"});
}

TEST(ScenarioReject, AnchorsClockwise) {
  expectError("robot:\n  anchors: [[-1, -1], [-1, 1], [1, 1], [1, -1]]\n",
              {"case.yaml:2:", "robot.anchors", "clockwise", "counter-clockwise",
               "`[[-1, -1], [-1, 1], [1, 1], [1, -1]]`"});
}

TEST(ScenarioReject, AnchorsNotConvex) {
  expectError(
      "robot:\n  anchors:\n    - [-1, -1]\n    - [1, -1]\n    - [0, -0.5]\n    - [1, 1]\n"
      "    - [-1, 1]\n",
      {"case.yaml:5:", "robot.anchors[3]", "`[0, -0.5]`", "convex"});
}

TEST(ScenarioReject, AnchorsSelfIntersecting) {
  // a bow tie
  expectError("robot:\n  anchors: [[-1, -1], [1, -1], [-1, 1], [1, 1]]\n",
              {"case.yaml:2:", "robot.anchors[", "convex"});
  // a pentagram: every turn is counter-clockwise, but it winds twice
  std::string star = "robot:\n  anchors: [";
  for (int k = 0; k < 5; ++k) {
    const double th = 2 * 3.14159265358979323846 * (2 * k) / 5;
    star += (k ? ", [" : "[") + std::to_string(std::cos(th)) + ", " + std::to_string(std::sin(th)) + "]";
  }
  star += "]\ntrajectory: {radius: 0.1}\n";
  expectError(star, {"case.yaml:2:", "robot.anchors", "winds 2 times"});
}

TEST(ScenarioReject, AnchorsDuplicateOrCollinear) {
  expectError("robot:\n  anchors: [[-1, -1], [1, -1], [1, -1], [0, 1]]\n",
              {"case.yaml:2:", "robot.anchors[3]", "coincides with robot.anchors[2]"});
  expectError("robot:\n  anchors: [[0, 0], [1, 0], [2, 0]]\n",
              {"case.yaml:2:", "robot.anchors", "collinear"});
}

TEST(ScenarioReject, AnchorsNotAList) {
  expectError("robot:\n  anchors: {a: [0, 0]}\n",
              {"case.yaml:2:", "robot.anchors", "expected a list of points", "found a map"});
  expectError("robot:\n  anchors: [[0, 0], [1, 0], [0, 1, 2]]\n",
              {"case.yaml:2:", "robot.anchors[3]", "found a list of 3", "`[0, 1, 2]`"});
}

TEST(ScenarioReject, AnchorsAreNumberedFromOneAsInTheVideoCsvAndSummary) {
  // cable i (t<i>_N in timeseries.csv, "cable i" in the summary) is
  // robot.anchors[i]: the first anchor is robot.anchors[1]
  const std::string first = errorOf("robot:\n  anchors: [[.nan, 0], [1, 0], [0, 1]]\n");
  EXPECT_THAT(first, HasSubstr("robot.anchors[1]: NaN is not allowed"));
  EXPECT_THAT(first, Not(HasSubstr("robot.anchors[0]")));
  // the edges of the default triangle: the bottom one, and the closing one
  EXPECT_THAT(errorOf("trajectory: {type: hold, center: [0, -0.5]}\n"),
              HasSubstr("beyond the edge from anchor 1 [-0.5, -0.288675] to anchor 2 "
                        "[0.5, -0.288675]"));
  EXPECT_THAT(errorOf("trajectory: {type: hold, center: [-0.5, 0.3]}\n"),
              HasSubstr("beyond the edge from anchor 3 [0, 0.57735] to anchor 1 "
                        "[-0.5, -0.288675]"));
}

// ---- the trajectory must lie inside the anchors' polygon

// Inradius of the unit triangle: L / (2 sqrt 3) = 0.288675...; margin 1e-3 L.
TEST(ScenarioGeometry, CircleTooLarge) {
  expectError("trajectory:\n  radius: 0.29\n",
              {"case.yaml:2:", "trajectory.radius", "`0.29`", "margin 0.001 m",
               "radius must be <= 0.287675"});
}

TEST(ScenarioGeometry, CircleJustInsideIsAcceptedJustOutsideRejected) {
  const double inradius = 1.0 / (2 * std::sqrt(3.0));
  const double limit = inradius - 1e-3;
  parseOk("trajectory: {radius: " + std::to_string(limit - 1e-6) + "}\n");
  expectError("trajectory: {radius: " + std::to_string(limit + 1e-6) + "}\n",
              {"trajectory.radius"});
}

TEST(ScenarioGeometry, CircleOffCentreLeavesThePolygon) {
  // centred: 0.2 + margin < 0.288675 fits; 0.1 m to the right, the right edge
  // is 0.288675 - 0.1 cos 30deg = 0.202 m away
  parseOk("trajectory: {center: [0, 0], radius: 0.2}\n");
  expectError("trajectory:\n  center: [0.1, 0]\n  radius: 0.21\n",
              {"case.yaml:3:", "trajectory.radius", "`0.21`", "centre [0.1, 0]",
               "radius must be <= 0.201"});
}

TEST(ScenarioGeometry, CircleCentreOutside) {
  expectError("trajectory:\n  center: [0, 1]\n  radius: 0.1\n",
              {"case.yaml:2:", "trajectory.center", "`[0, 1]`", "outside"});
}

TEST(ScenarioGeometry, DefaultRadiusTooLargeForASmallFrame) {
  // the radius comes from the defaults: no line to point at, but the message says so
  expectError("robot:\n  side: 0.5\n",
              {"case.yaml: trajectory.radius", "`0.2165`, the default", "side 0.5 m"});
}

TEST(ScenarioGeometry, HoldPointOutside) {
  expectError("trajectory:\n  type: hold\n  center: [0.6, 0]\n",
              {"case.yaml:3:", "trajectory.center", "`[0.6, 0]`", "held point", "outside"});
  // hold ignores the radius: a point near the edge is fine
  parseOk("trajectory: {type: hold, center: [0, -0.28], radius: 5}\n");
}

TEST(ScenarioGeometry, InitialPositionOutside) {
  expectError("robot:\n  initial_position: [0, -0.3]\n",
              {"case.yaml:2:", "robot.initial_position", "`[0, -0.3]`", "initial position",
               "outside"});
  parseOk("robot: {initial_position: [0, -0.28]}\n");
}

TEST(ScenarioGeometry, ExplicitAnchorsEncloseTheCircle) {
  const std::string anchors = "robot: {anchors: [[-1, -1], [3, -1], [3, 1], [-1, 1]]}\n";
  parseOk(anchors + "trajectory: {center: [1, 0], radius: 0.99}\n");
  expectError(anchors + "trajectory: {center: [2.5, 0], radius: 0.6}\n",
              {"case.yaml:2:", "trajectory.radius", "`0.6`", "the polygon of robot.anchors"});
}

TEST(ScenarioReject, SeveralErrorsAreReportedTogether) {
  const std::string msg = errorOf("robot:\n  mass: -1\n  side: abc\noutput: {sample_hz: 0}\n");
  EXPECT_THAT(msg, HasSubstr("case.yaml:2: robot.mass"));
  EXPECT_THAT(msg, HasSubstr("case.yaml:3: robot.side"));
  EXPECT_THAT(msg, HasSubstr("case.yaml:4: output.sample_hz"));
}

TEST(ScenarioReject, StructureAndValueErrorsAreReportedInOnePass) {
  // an unknown key, a duplicate key, a bad enum value and a NaN: fixing the
  // first two must not reveal the other two
  const std::string msg = errorOf(
      "robot:\n"
      "  mass: 1\n"
      "  mass: 2\n"
      "  pully: {radius: 0.05}\n"
      "trajectory: {type: square}\n"
      "controller: {kp: .nan}\n");
  EXPECT_THAT(msg, HasSubstr("case.yaml:3: robot.mass: duplicate key (first given on line 2)"));
  EXPECT_THAT(msg, HasSubstr("case.yaml:4: unknown key `robot.pully` (did you mean `robot.pulley`?)"));
  EXPECT_THAT(msg, HasSubstr("case.yaml:5: trajectory.type: unknown value; allowed: circle, hold"));
  EXPECT_THAT(msg, HasSubstr("case.yaml:6: controller.kp: NaN is not allowed (found `.nan`)"));
  // structure first, then values
  EXPECT_LT(msg.find("unknown key"), msg.find("trajectory.type"));
  // an override's mistake and the file's, together
  const std::string both = errorOf("robot: {mass: -1, sid: 1}\n", {"robot.mas=2"});
  EXPECT_THAT(both, HasSubstr("--set robot.mas=2: unknown key `robot.mas`"));
  EXPECT_THAT(both, HasSubstr("unknown key `robot.sid`"));
  EXPECT_THAT(both, HasSubstr("case.yaml:1: robot.mass: must be > 0 (found `-1`)"));
  // a section that is not a map beside a value error
  const std::string section = errorOf("robot: 3\nsimulation: {duration: 0}\n");
  EXPECT_THAT(section, HasSubstr("case.yaml:1: robot: expected a map"));
  EXPECT_THAT(section, HasSubstr("case.yaml:2: simulation.duration: must be > 0"));
}

TEST(ScenarioReject, RelationChecksWaitForTheSingleValuesToBeValid) {
  // the circle is too large for the triangle, but that is said only once
  // the mass is fixed (the relations assume valid single values)
  const std::string msg = errorOf("robot: {mass: 0}\ntrajectory: {radius: 0.5}\n");
  EXPECT_THAT(msg, HasSubstr("robot.mass: must be > 0"));
  EXPECT_THAT(msg, Not(HasSubstr("trajectory.radius")));
  EXPECT_THAT(errorOf("trajectory: {radius: 0.5}\n"), HasSubstr("trajectory.radius: the circle"));
}

// =============================================================== overrides

TEST(ScenarioOverrides, ReplaceAndAddValues) {
  const Scenario s = parseOk(kHeaderExample,
                             {"robot.mass=2.5", "trajectory.center=[0.01, -0.02]",
                              "allocator.max_tension=100", "controller.feedforward=false",
                              "name=from the command line", "simulation.model=reduced",
                              "trajectory.start_angle_deg=45"});
  EXPECT_EQ(s.robot.mass_kg, 2.5);
  EXPECT_EQ(s.trajectory.circle.center_m, (Point{0.01, -0.02}));
  EXPECT_EQ(s.allocator.limits.max_N, 100.0);
  EXPECT_FALSE(s.controller.feedforward);
  EXPECT_EQ(s.name, "from the command line");
  EXPECT_EQ(nameOf(s.plant.model), "reduced");
  EXPECT_EQ(s.trajectory.circle.start_angle_rad, 45.0 * M_PI / 180.0);
  EXPECT_EQ(s.frame.side_m, 1.0);  // untouched keys keep the file's value
}

TEST(ScenarioOverrides, CreateSectionsInAnEmptyFile) {
  const Scenario s = parseOk("", {"robot.pulley.radius=0.02", "output.sample_hz=10"});
  EXPECT_EQ(s.pulley.radius_m, 0.02);
  EXPECT_EQ(s.simulation.sample_hz, 10.0);
  const Scenario t = parseOk("robot:\n", {"robot.mass=3"});  // an empty (null) section
  EXPECT_EQ(t.robot.mass_kg, 3.0);
}

TEST(ScenarioOverrides, YamlValues) {
  const Scenario s =
      parseOk("allocator: {max_tension: 10}\n",
              {"allocator.max_tension=.inf", "robot.pulley={radius: 0.03, inertia: 0.001}",
               "robot.anchors=[[-1, -1], [1, -1], [1, 1], [-1, 1]]", "description=a=b",
               " trajectory.radius = 0.5"});
  EXPECT_EQ(s.allocator.limits.max_N, kInf);
  EXPECT_EQ(s.pulley.radius_m, 0.03);
  EXPECT_EQ(s.pulley.inertia_kgm2, 0.001);
  EXPECT_EQ(s.pulley.damping_Nms, 0.01);  // the replaced section's other keys: defaults
  EXPECT_EQ(s.frame.cables, 4);
  EXPECT_EQ(s.description, "a=b");
  EXPECT_EQ(s.trajectory.circle.radius_m, 0.5);
}

TEST(ScenarioOverrides, LaterOverridesWin) {
  EXPECT_EQ(parseOk("", {"robot.mass=2", "robot.mass=3"}).robot.mass_kg, 3.0);
  EXPECT_EQ(parseOk("", {"robot.mass=2", "robot={side: 2}"}).robot.mass_kg, 1.0);
  // the later one also takes over the blame
  EXPECT_THAT(errorOf("", {"robot.mass=-1", "robot={mass: -2}"}),
              HasSubstr("--set robot={mass: -2}: robot.mass: must be > 0 (found `-2`)"));
}

TEST(ScenarioOverrides, NullRestoresADefault) {
  const Scenario s = parseOk("robot: {initial_position: [0.1, 0]}\n",
                             {"robot.initial_position=~"});
  EXPECT_TRUE(std::isnan(s.simulation.initial_position_m[0]));
}

TEST(ScenarioOverrides, UnknownKeyNamesTheOverride) {
  EXPECT_THAT(errorOf("", {"robot.mas=2"}),
              HasSubstr("--set robot.mas=2: unknown key `robot.mas` (did you mean `robot.mass`?)"));
  EXPECT_THAT(errorOf("", {"robto.mass=2"}),
              HasSubstr("--set robto.mass=2: unknown key `robto` (did you mean `robot`?)"));
  EXPECT_THAT(errorOf("", {"robot.pulley={radis: 1}"}),
              HasSubstr("--set robot.pulley={radis: 1}: unknown key `robot.pulley.radis` (did "
                        "you mean `robot.pulley.radius`?)"));
}

TEST(ScenarioOverrides, KeyBelowAValue) {
  EXPECT_THAT(errorOf("", {"robot.mass.value=2"}),
              HasSubstr("--set robot.mass.value=2: `robot.mass` is a value, not a section"));
}

TEST(ScenarioOverrides, Malformed) {
  EXPECT_THAT(errorOf("", {"robot.mass"}),
              HasSubstr("--set robot.mass: malformed override: expected `key.path=value`"));
  EXPECT_THAT(errorOf("", {"=2"}), HasSubstr("--set =2: malformed override: empty key path"));
  EXPECT_THAT(errorOf("", {"  =2"}), HasSubstr("malformed override: empty key path"));
  EXPECT_THAT(errorOf("", {"robot..mass=2"}),
              HasSubstr("--set robot..mass=2: malformed override: empty component"));
  EXPECT_THAT(errorOf("", {".robot=2"}), HasSubstr("empty component"));
  EXPECT_THAT(errorOf("", {"trajectory.center=[0, 0"}),
              HasSubstr("--set trajectory.center=[0, 0: the value `[0, 0` is not valid YAML"));
}

TEST(ScenarioOverrides, ValidationBlamesTheOverride) {
  EXPECT_THAT(errorOf("robot: {mass: 1}\n", {"robot.mass=-1"}),
              HasSubstr("--set robot.mass=-1: robot.mass: must be > 0 (found `-1`)"));
  EXPECT_THAT(errorOf("", {"trajectory.center=[0, 0, 0]"}),
              HasSubstr("--set trajectory.center=[0, 0, 0]: trajectory.center: expected a point"));
  EXPECT_THAT(errorOf("", {"robot.mass=heavy"}),
              HasSubstr("--set robot.mass=heavy: robot.mass: expected a number"));
  EXPECT_THAT(errorOf("", {"robot.mass="}),
              HasSubstr("--set robot.mass=: robot.mass: expected a number, found nothing"));
  EXPECT_THAT(errorOf("", {"trajectory.radius=0.5"}),
              HasSubstr("--set trajectory.radius=0.5: trajectory.radius: the circle"));
  EXPECT_THAT(errorOf("", {"robot.cable={model: elastic, stiffness_EA: 0}"}),
              HasSubstr("--set robot.cable={model: elastic, stiffness_EA: 0}: "
                        "robot.cable.stiffness_EA: must be > 0"));
  EXPECT_THAT(errorOf("", {"trajectory.type=spiral"}),
              HasSubstr("--set trajectory.type=spiral: trajectory.type: unknown value"));
}

TEST(ScenarioOverrides, FileErrorsStillPointAtTheFile) {
  const std::string msg = errorOf("robot:\n  mass: 1\n  side: -1\n", {"robot.mass=2"});
  EXPECT_THAT(msg, HasSubstr("case.yaml:3: robot.side: must be > 0 (found `-1`)"));
  EXPECT_THAT(msg, Not(HasSubstr("--set")));
}

TEST(ScenarioOverrides, LoadScenarioAppliesThem) {
  const std::string path = ::testing::TempDir() + "/cddr_load_override.yaml";
  {
    std::ofstream(path) << kHeaderExample;
  }
  EXPECT_EQ(cddr::scenario::load(path, {"robot.mass=4"}).scenario.robot.mass_kg, 4.0);
  try {
    cddr::scenario::load(path, {"robot.mass=0"});
    ADD_FAILURE() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_THAT(e.what(), HasSubstr("--set robot.mass=0: robot.mass: must be > 0"));
  }
  std::filesystem::remove(path);
}


// ------------------------------------------- robustness (tests/fuzz corpus)

/// Whether s is well-formed UTF-8 with no control characters but the
/// newlines between messages; *why says what is wrong and where. Decodes each
/// code point (independently of the loader's check) and rejects overlong
/// forms, surrogates and code points above U+10FFFF.
bool isCleanUtf8(const std::string& s, std::string* why = nullptr) {
  for (std::size_t i = 0; i < s.size();) {
    const auto fail = [&](const std::string& what) {
      if (why) *why = what + " at byte " + std::to_string(i);
      return false;
    };
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const int n = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    if (n == 0) return fail("a byte that starts no character");
    if (i + n > s.size()) return fail("a truncated sequence");
    unsigned cp = n == 1 ? c : c & (0x7fu >> n);
    for (int k = 1; k < n; ++k) {
      const unsigned char b = static_cast<unsigned char>(s[i + k]);
      if ((b & 0xc0) != 0x80) return fail("a missing continuation byte");
      cp = (cp << 6) | (b & 0x3fu);
    }
    static const unsigned kLeast[] = {0, 0, 0x80, 0x800, 0x10000};
    if (cp < kLeast[n]) return fail("an overlong encoding");
    if (cp >= 0xd800 && cp <= 0xdfff) return fail("a surrogate");
    if (cp > 0x10ffff) return fail("a code point above U+10FFFF");
    if ((cp < 0x20 && cp != '\n') || (cp >= 0x7f && cp < 0xa0)) return fail("a control character");
    i += static_cast<std::size_t>(n);
  }
  return true;
}


std::string sourceDir() {
  const char* dir = std::getenv("CDDR_SOURCE_DIR");
  return dir ? dir : ".";
}

std::vector<std::filesystem::path> corpusFiles(const std::string& target) {
  std::vector<std::filesystem::path> files;
  const auto dir = std::filesystem::path(sourceDir()) / "tests/fuzz/corpus" / target;
  if (std::filesystem::is_directory(dir))
    for (const auto& e : std::filesystem::directory_iterator(dir))
      if (e.is_regular_file()) files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

std::string fileText(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Parses or throws ScenarioError with a non-empty message; anything else
/// escaping (another exception type) is a failure. A crash or hang fails the
/// test binary.
void expectParsesOrScenarioError(const std::string& text, const std::vector<std::string>& overrides,
                                 const std::string& what) {
  try {
    const Scenario s = cddr::scenario::parse(text, "corpus.yaml", overrides).scenario;
    // and what parses must load back from its own toYaml
    EXPECT_NO_THROW(cddr::scenario::parse(toYaml(s), "again.yaml")) << what;
  } catch (const ScenarioError& e) {
    EXPECT_STRNE(e.what(), "") << what;
    EXPECT_THAT(e.what(), Not(::testing::StartsWith("corpus.yaml: internal error"))) << what;
    std::string why;
    EXPECT_TRUE(isCleanUtf8(e.what(), &why)) << what << ": " << why << " in the message\n" << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << ": a " << typeid(e).name() << " escaped: " << e.what();
  } catch (...) {
    ADD_FAILURE() << what << ": a non-std exception escaped";
  }
}

TEST(ScenarioCorpus, EveryFuzzScenarioInputParsesOrThrowsScenarioError) {
  const auto files = corpusFiles("fuzz_scenario");
  ASSERT_GT(files.size(), 10u) << "tests/fuzz/corpus/fuzz_scenario is missing (CDDR_SOURCE_DIR = "
                               << sourceDir() << ")";
  for (const auto& f : files) expectParsesOrScenarioError(fileText(f), {}, f.string());
}

TEST(ScenarioCorpus, EveryFuzzOverridesInputParsesOrThrowsScenarioError) {
  const auto files = corpusFiles("fuzz_overrides");
  ASSERT_GT(files.size(), 10u) << "tests/fuzz/corpus/fuzz_overrides is missing";
  for (const auto& f : files) {
    const auto in = cddr::fuzz::splitOverridesInput(fileText(f));
    expectParsesOrScenarioError(in.base, in.overrides, f.string());
  }
}

// The findings of the fuzzing, each with the message it now gives.

TEST(ScenarioRobustness, StrayCommaAtTheTopLevelIsRejectedNotAnEndlessLoop) {
  // yaml-cpp 0.7's LoadAll loops forever (allocating) on these.
  for (const char* text : {",", " ,", "\n,", "# c\n,", ",a"}) {
    const std::string m = errorOf(text);
    EXPECT_THAT(m, HasSubstr("invalid YAML")) << text;
    EXPECT_THAT(m, HasSubstr("unexpected `,`")) << text;
  }
  EXPECT_THAT(errorOf("", {"robot.mass=,"}),
              HasSubstr("--set robot.mass=,: the value `,` is not valid YAML: unexpected `,`"));
}

TEST(ScenarioRobustness, DeepNestingIsRejectedWithAClearMessage) {
  for (const std::string& text : {std::string(100000, '['), std::string("robot: ") + std::string(5000, '{'),
                                  std::string("description: ") + std::string(3000, '[') + std::string(3000, ']')}) {
    const std::string m = errorOf(text);
    EXPECT_THAT(m, HasSubstr("nests too deeply")) << m.substr(0, 200);
    EXPECT_THAT(m, Not(HasSubstr("bad file")));
  }
  EXPECT_THAT(errorOf("", {"robot.gravity=" + std::string(2000, '[')}), HasSubstr("nests too deeply"));
}

TEST(ScenarioRobustness, AliasBombIsShownShortAndQuickly) {
  // 10^30 nodes through aliases: the messages must not expand them.
  std::string items = "&a0 [1, 1, 1, 1, 1, 1, 1, 1, 1, 1]";
  for (int i = 1; i < 30; ++i) {
    items += ", &a" + std::to_string(i) + " [";
    for (int k = 0; k < 10; ++k) items += (k ? ", *a" : "*a") + std::to_string(i - 1);
    items += "]";
  }
  const std::string m = errorOf("description: [" + items + "]\ntrajectory: *a29\n");
  EXPECT_THAT(m, HasSubstr("trajectory: expected a map"));
  // Two lines: the section's keys (20 for trajectory) and the value cut
  // short, not 10^30 expanded nodes.
  EXPECT_LT(m.size(), 700u);
  EXPECT_THAT(errorOf("description: [" + items + "]\nrobot: {gravity: *a29}\n"),
              HasSubstr("robot.gravity: expected a point"));
}

TEST(ScenarioRobustness, SeveralDocumentsInAnOverrideValueAreRejected) {
  EXPECT_THAT(errorOf("", {"robot.mass=1\n---\n2"}), HasSubstr("several YAML documents"));
  EXPECT_THAT(errorOf("a: 1\n---\nb: 2\n---\nc: 3\n"), HasSubstr("more than 2 YAML documents"));
  EXPECT_THAT(errorOf("name: x\n---\nname: y\n"), HasSubstr("case.yaml:3: the file holds 2 YAML documents"));
}

TEST(ScenarioRobustness, HugeAndNonFiniteNumbersAreRejectedByName) {
  EXPECT_THAT(errorOf("robot: {mass: 1e400}"), HasSubstr("robot.mass: number out of the range of a double"));
  EXPECT_THAT(errorOf("robot: {mass: .nan}"), HasSubstr("robot.mass: NaN is not allowed"));
  EXPECT_THAT(errorOf("robot: {mass: .inf}"), HasSubstr("robot.mass: must be finite"));
  EXPECT_THAT(errorOf("robot: {cables: 99999999999999999999}"), HasSubstr("robot.cables: integer out of range"));
  EXPECT_THAT(errorOf("", {"controller.kp=1e999"}), HasSubstr("--set controller.kp=1e999"));
  EXPECT_THAT(errorOf("output: {video: {width: -4}}"), HasSubstr("output.video.width"));
}

TEST(ScenarioRobustness, MessagesEscapeControlCharactersAndSayStringNotNumber) {
  // found by fuzzing: "expected a number, found a number (found `e0`)"
  EXPECT_THAT(errorOf("robot: {side: e0}"), HasSubstr("robot.side: expected a number, found a string (found `e0`)"));
  const std::string m = errorOf(std::string("robot: {si\x01" "de: 1}"));
  EXPECT_THAT(m, HasSubstr("unknown key `robot.si\\x01de`"));
  EXPECT_THAT(errorOf("", {"robot.mass=\"a\tb\""}), HasSubstr("--set robot.mass=\"a\\tb\""));
}

std::string hexDump(const std::string& s) {
  std::string out;
  char buf[4];
  for (char c : s) {
    std::snprintf(buf, sizeof buf, "%02x", static_cast<unsigned char>(c));
    out += buf;
  }
  return out;
}

void expectCleanMessage(const std::string& msg, const std::string& input) {
  std::string why;
  EXPECT_TRUE(isCleanUtf8(msg, &why)) << why << " in the message\n" << msg << "\nfor the input (hex) "
                                      << hexDump(input);
}

TEST(ScenarioRobustness, TestPremiseTheUtf8CheckerRejectsWhatItShould) {
  EXPECT_TRUE(isCleanUtf8("plain, caf\xc3\xa9, \xe6\x97\xa5, \xf0\x9f\x98\x80\nnext line"));
  for (const char* bad : {"\x80", "\xc3", "\xc0\xaf", "\xe0\x80\xaf", "\xed\xa0\x80", "\xf4\x90\x80\x80",
                          "\xff", "\x1b[31m", "\xc2\x9b"})
    EXPECT_FALSE(isCleanUtf8(bad)) << hexDump(bad);
}

TEST(ScenarioRobustness, InvalidUtf8IsEscapedInEveryMessage) {
  struct Case {
    std::string bytes;  // inside a key, a value, an override, a file name
    std::string shown;  // as every message must show them
  };
  const std::vector<Case> cases = {
      {"\x80", "\\x80"},                                      // a lone continuation byte
      {"\xbf\xbf", "\\xbf\\xbf"},                             // two of them
      {"\xc3", "\\xc3"},                                      // truncated: half of an e-acute
      {"\xe6\x97", "\\xe6\\x97"},                             // truncated 3-byte character
      {"\xf0\x9f\x98", "\\xf0\\x9f\\x98"},                    // truncated 4-byte character
      {"\xc0\xaf", "\\xc0\\xaf"},                             // overlong `/` in 2 bytes
      {"\xe0\x80\xaf", "\\xe0\\x80\\xaf"},                    // overlong `/` in 3 bytes
      {"\xf0\x80\x80\xaf", "\\xf0\\x80\\x80\\xaf"},           // overlong `/` in 4 bytes
      {"\xed\xa0\x80", "\\xed\\xa0\\x80"},                    // a UTF-16 surrogate
      {"\xf4\x90\x80\x80", "\\xf4\\x90\\x80\\x80"},           // above U+10FFFF
      {"\xfe", "\\xfe"},
      {"\xe9", "\\xe9"},                                      // Latin-1 e-acute
      {"\xc2\x9b", "\\xc2\\x9b"},                             // U+009B, a C1 control (CSI)
  };
  for (const Case& c : cases) {
    SCOPED_TRACE("bytes (hex) " + hexDump(c.bytes));
    const std::string key = "robot: {ma" + c.bytes + "ss: 1}\n";
    std::string m = errorOf(key);
    EXPECT_THAT(m, HasSubstr("case.yaml:1: unknown key `robot.ma" + c.shown + "ss`"));
    expectCleanMessage(m, key);

    const std::string value = "robot: {mass: h" + c.bytes + "eavy}\n";
    m = errorOf(value);
    EXPECT_THAT(m, HasSubstr("robot.mass: expected a number, found a string (found `h" + c.shown + "eavy`)"));
    expectCleanMessage(m, value);

    const std::string point = "trajectory: {center: [0, n" + c.bytes + "]}\n";
    m = errorOf(point);
    EXPECT_THAT(m, HasSubstr("trajectory.center: expected a number as y"));
    EXPECT_THAT(m, HasSubstr(c.shown));
    expectCleanMessage(m, point);

    m = errorOf("", {"robot.ma" + c.bytes + "ss=1"});
    EXPECT_THAT(m, HasSubstr("--set robot.ma" + c.shown + "ss=1: unknown key `robot.ma" + c.shown + "ss`"));
    expectCleanMessage(m, c.bytes);
    m = errorOf("", {"robot..ma" + c.bytes + "ss=1"});
    EXPECT_THAT(m, HasSubstr("empty component in key path `robot..ma" + c.shown + "ss`"));
    expectCleanMessage(m, c.bytes);
    m = errorOf("", {"robot.mass=" + c.bytes});
    expectCleanMessage(m, c.bytes);

    m = errorOf("robot: {mass: 0}\n", {}, "dir/" + c.bytes + ".yaml");
    EXPECT_THAT(m, HasSubstr("dir/" + c.shown + ".yaml:1: robot.mass: must be > 0"));
    expectCleanMessage(m, c.bytes);
  }
}

TEST(ScenarioRobustness, TextThatIsNotUtf8IsRejected) {
  // toYaml could not write it back (yaml-cpp writes U+FFFD instead)
  expectError("description: \"caf\xe9\"\n",
              {"case.yaml:1: description: must be UTF-8 text", "(found `\"caf\\xe9\"`)"});
  expectError("name: run\xc0\xaf\n", {"case.yaml:1: name: must be UTF-8 text", "(found `run\\xc0\\xaf`)"});
  EXPECT_EQ(parseOk("description: caf\xc3\xa9\n").description, "caf\xc3\xa9");
}

TEST(ScenarioRobustness, ValidUtf8IsShownAsItIsAndCutBetweenCharacters) {
  EXPECT_THAT(errorOf("robot: {m\xc3\xa4sse: 1}\n"), HasSubstr("unknown key `robot.m\xc3\xa4sse`"));
  EXPECT_THAT(errorOf("robot: {mass: \xe6\x97\xa5\xe6\x9c\xac \xf0\x9f\x98\x80}\n"),
              HasSubstr("(found `\xe6\x97\xa5\xe6\x9c\xac \xf0\x9f\x98\x80`)"));
  // a long value is cut to one line: never in the middle of a character
  for (const std::string& ch : {std::string("\xc3\xa9"), std::string("\xe6\x97\xa5"),
                                std::string("\xf0\x9f\x98\x80")}) {
    for (std::size_t pad = 0; pad < 4; ++pad) {
      std::string v = std::string(pad, 'x');
      for (int i = 0; i < 60; ++i) v += ch;
      const std::string text = "robot: {mass: " + v + "}\n";
      const std::string m = errorOf(text);
      EXPECT_THAT(m, HasSubstr("...`)"));
      expectCleanMessage(m, text);
    }
  }
}

TEST(ScenarioRobustness, RandomBytesGiveCleanMessages) {
  // a file of random bytes, and random bytes inside keys, values and
  // overrides: every message must be clean UTF-8 (or the text parses)
  std::mt19937 rng(20240609);
  std::uniform_int_distribution<int> byte(0, 255), length(1, 200);
  auto randomBytes = [&] {
    std::string s(static_cast<std::size_t>(length(rng)), '\0');
    for (char& c : s) c = static_cast<char>(byte(rng));
    return s;
  };
  auto check = [&](const std::string& text, const std::vector<std::string>& overrides) {
    try {
      cddr::scenario::parse(text, "random.yaml", overrides);
    } catch (const ScenarioError& e) {
      expectCleanMessage(e.what(), text + (overrides.empty() ? "" : " --set " + overrides[0]));
    }
  };
  for (int i = 0; i < 500; ++i) {
    const std::string r = randomBytes();
    check(r, {});
    check("robot:\n  " + r + ": 1\n", {});
    check("robot: {mass: " + r + "}\n", {});
    check("description: \"" + r + "\"\nname: '" + r + "'\n", {});
    check("", {"robot.mass=" + r});
    check("", {r + "=1"});
  }
  const std::string path = ::testing::TempDir() + "/cddr_random_bytes.yaml";
  {
    std::ofstream(path, std::ios::binary) << randomBytes() << randomBytes();
  }
  try {
    cddr::scenario::load(path);
  } catch (const ScenarioError& e) {
    expectCleanMessage(e.what(), "the file " + path);
  }
  std::filesystem::remove(path);
}

// ------------------------------------------------------- numerical faults

TEST(ScenarioFaults, TrajectoryLeavingTheWorkspaceIsRejected) {
  // The default triangle of side 1 m has an inradius of 0.2887 m.
  EXPECT_THAT(errorOf("trajectory: {radius: 0.5}"),
              HasSubstr("trajectory.radius: the circle (centre [0, 0], radius 0.5 m) must lie strictly inside"));
  EXPECT_THAT(errorOf("trajectory: {type: hold, center: [2, 0]}"),
              HasSubstr("trajectory.center: the held point [2, 0] must lie strictly inside"));
}

TEST(ScenarioFaults, InitialPositionOnAnAnchorIsRejected) {
  const auto A = cddr::regularPolygonAnchors(3, 1.0);
  const std::string at = "[" + std::to_string(A[0][0]) + ", " + std::to_string(A[0][1]) + "]";
  const std::string m = errorOf("robot: {initial_position: " + at + "}");
  EXPECT_THAT(m, HasSubstr("robot.initial_position: the initial position"));
  EXPECT_THAT(m, HasSubstr("must lie strictly inside"));
}

TEST(ScenarioFaults, ZeroOrNegativeDurationIsRejected) {
  EXPECT_THAT(errorOf("simulation: {duration: 0}"), HasSubstr("case.yaml:1: simulation.duration: must be > 0 (found `0`)"));
  EXPECT_THAT(errorOf("", {"simulation.duration=-1"}),
              HasSubstr("--set simulation.duration=-1: simulation.duration: must be > 0"));
}

TEST(ScenarioFaults, SampleRateMustGiveTwoSamplesOnTheGrid) {
  // samples at k / sample_hz from t = 0: sample_hz * duration >= 1
  EXPECT_THAT(errorOf("simulation: {duration: 2}\noutput: {sample_hz: 0.4}\n"),
              HasSubstr("case.yaml:2: output.sample_hz: must be >= 0.5 Hz (1 / simulation.duration, 2 s) "
                        "so that the output grid k / sample_hz holds at least 2 samples within the run "
                        "(found `0.4`)"));
  EXPECT_THAT(errorOf("", {"output.sample_hz=0.5"}),
              HasSubstr("--set output.sample_hz=0.5: output.sample_hz: must be >= 1 Hz"));
  EXPECT_THAT(errorOf("simulation: {duration: 1.0e-4}\n"),
              HasSubstr("case.yaml: output.sample_hz: must be >= 10000 Hz (1 / simulation.duration, "
                        "0.0001 s)"));
  EXPECT_THAT(errorOf("simulation: {duration: 1.0e-4}\n"), HasSubstr("(found `1000.0`, the default)"));
  // exactly 2 samples (t = 0 and t = duration) is enough, also after round-off
  EXPECT_EQ(parseOk("simulation: {duration: 2}\noutput: {sample_hz: 0.5}\n").simulation.sample_hz, 0.5);
  parseOk("simulation: {duration: 0.3}\noutput: {sample_hz: 3.3333333333333333}\n");
  parseOk("simulation: {duration: 0.1}\noutput: {sample_hz: 10}\n");
}

TEST(ScenarioFaults, ExtremeGainsAreAccepted) {
  // kp = 1e9 is legal input: what it does is the runner's business
  // (test_runner: RunnerFaults.ExtremeGainFinishesOrIsFlagged).
  EXPECT_EQ(cddr::scenario::parse("controller: {kp: 1.0e9, kd: 1.0e6}", "x.yaml").scenario.controller.kp, 1e9);
}

}  // namespace

namespace {

// Every scenario the project ships loads (a user's first contact with the
// loader must not be a rejection), and its resolved YAML loads back to the
// same text.
TEST(ShippedScenarios, EveryFileLoadsAndRoundTrips) {
  int count = 0;
  const auto root = std::filesystem::path(sourceDir()) / "scenarios";
  for (const auto& entry : std::filesystem::recursive_directory_iterator(root)) {
    if (entry.path().extension() != ".yaml") continue;
    if (entry.path().parent_path().filename() == "sweeps") continue;  // sweep files (test_sweep_file loads them)
    ++count;
    try {
      const auto s = cddr::scenario::load(entry.path().string()).scenario;
      const auto text = cddr::scenario::toYaml(s);
      const auto back = cddr::scenario::parse(text, entry.path().string()).scenario;
      EXPECT_EQ(cddr::scenario::toYaml(back), text) << entry.path();
    } catch (const cddr::scenario::ScenarioError& e) {
      ADD_FAILURE() << entry.path() << ": " << e.what();
    }
  }
  EXPECT_GE(count, 16) << "paper (4), torque reading (4), beyond (8)";
}

// ------------------------------------------------------ the key reference

void collectKeys(const YAML::Node& node, const std::string& prefix, std::vector<std::string>& keys) {
  for (const auto& kv : node) {
    const std::string key = prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>();
    if (kv.second.IsMap()) collectKeys(kv.second, key, keys);
    else keys.push_back(key);
  }
}

/// A table row of the key reference: its line and the text of its first cell.
struct ReferenceRow {
  int line;
  std::string first;  // the first cell, trimmed (a key row: "`key`")
};

/// The rows of the Markdown tables in `markdown` whose first cell holds a
/// backtick (the key rows; headers and separators have none).
std::vector<ReferenceRow> keyRows(const std::string& markdown) {
  std::vector<ReferenceRow> rows;
  std::istringstream in(markdown);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] != '|') continue;
    std::size_t end = 1;
    while (end < line.size() && !(line[end] == '|' && line[end - 1] != '\\')) ++end;
    std::string cell = line.substr(1, end - 1);
    cell.erase(0, cell.find_first_not_of(' '));
    cell.erase(cell.find_last_not_of(' ') + 1);
    if (cell.find('`') != std::string::npos) rows.push_back({n, cell});
  }
  return rows;
}

/// What the key reference `markdown` gets wrong about `keys` ("" if nothing):
/// every key must have exactly one row whose first cell is the key, and
/// every key row must name a key.
std::string keyReferenceProblems(const std::vector<std::string>& keys, const std::string& markdown) {
  std::string problems;
  std::map<std::string, int> count;
  for (const ReferenceRow& r : keyRows(markdown)) {
    const bool one = r.first.size() > 2 && r.first.front() == '`' && r.first.back() == '`' &&
                     r.first.find('`', 1) == r.first.size() - 1;
    const std::string key = one ? r.first.substr(1, r.first.size() - 2) : "";
    if (!one)
      problems += "line " + std::to_string(r.line) + ": the first cell \"" + r.first + "\" is not one key\n";
    else if (std::find(keys.begin(), keys.end(), key) == keys.end())
      problems += "line " + std::to_string(r.line) + ": a row for `" + key + "`, which the loader does not know\n";
    else
      ++count[key];
  }
  for (const std::string& key : keys) {
    if (count[key] == 0) problems += "no row for `" + key + "`\n";
    if (count[key] > 1) problems += std::to_string(count[key]) + " rows for `" + key + "`\n";
  }
  return problems;
}

TEST(ScenarioDocs, TestPremiseTheReferenceCheckIsExact) {
  const std::vector<std::string> keys{"robot.mass", "robot.pulley.radius"};
  const std::string head = "| key | meaning |\n|---|---|\n";
  const std::string good = head + "| `robot.mass` | m \\| kg |\n| `robot.pulley.radius` | r |\n";
  EXPECT_EQ(keyReferenceProblems(keys, good), "");
  // named in the text, or in another row, is not a row of its own
  EXPECT_EQ(keyReferenceProblems(keys, head + "| `robot.mass` | see `robot.pulley.radius` |\n"),
            "no row for `robot.pulley.radius`\n");
  // a stale row, a section for a key, a row twice, a key with extra words
  EXPECT_EQ(keyReferenceProblems(keys, good + "| `robot.pulley.radis` | old |\n"),
            "line 5: a row for `robot.pulley.radis`, which the loader does not know\n");
  EXPECT_EQ(keyReferenceProblems(keys, good + "| `robot.pulley` | r |\n"),
            "line 5: a row for `robot.pulley`, which the loader does not know\n");
  EXPECT_EQ(keyReferenceProblems(keys, good + "| `robot.mass` | again |\n"), "2 rows for `robot.mass`\n");
  EXPECT_EQ(keyReferenceProblems(keys, good + "| `robot.mass` (kg) | m |\n"),
            "line 5: the first cell \"`robot.mass` (kg)\" is not one key\n");
}

TEST(ScenarioDocs, EveryKeyHasExactlyOneRowInTheScenariosReadme) {
  // toYaml writes every key the loader knows (the resolved scenario); each
  // must have exactly one row in scenarios/README.md, the users' key
  // reference, and every row there must be a key the loader knows
  std::vector<std::string> keys;
  collectKeys(YAML::Load(toYaml(cddr::scenario::parse("", "defaults.yaml").scenario)), "", keys);
  ASSERT_GT(keys.size(), 30u) << "premise: toYaml lists every key";
  std::ifstream in(std::filesystem::path(sourceDir()) / "scenarios" / "README.md");
  ASSERT_TRUE(in) << "scenarios/README.md not found (CDDR_SOURCE_DIR = " << sourceDir() << ")";
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(keyReferenceProblems(keys, text.str()), "") << "scenarios/README.md against the loader's keys";
}

std::string readmeRow(const std::string& key) {
  std::ifstream in(std::filesystem::path(sourceDir()) / "scenarios" / "README.md");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("| `" + key + "` |", 0) == 0) return line;
  return "<no row for " + key + ">";
}

TEST(ScenarioDocs, PeriodIsTheTimeOfOneRevolution) {
  // trajectory.period is the time of ONE revolution (issue 9: plugin/ is
  // brought to agree); the reference must say so where a user looks it up
  EXPECT_THAT(readmeRow("trajectory.period"),
              HasSubstr("time for one revolution; the whole motion takes `period` × `revolutions`"));
  EXPECT_THAT(readmeRow("trajectory.revolutions"), HasSubstr("`period` × `revolutions`"));
}

}  // namespace

namespace cddr::scenario {
namespace {

std::string readmeText() {
  std::ifstream in(std::filesystem::path(sourceDir()) / "scenarios" / "README.md", std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(ScenarioDocs, KeyTablesAreTheOnesGeneratedFromTheSchema) {
  // scenarios/README.md's key tables come from the declared schema
  // (build/cddr_scenario_reference scenarios/README.md rewrites them).
  const std::string readme = readmeText();
  ASSERT_FALSE(readme.empty());
  const std::string generated = schema::withReferenceTables(readme);
  EXPECT_EQ(generated, readme) << "the key tables of scenarios/README.md differ from the schema; run "
                                  "build/cddr_scenario_reference scenarios/README.md";
}

TEST(ScenarioDocs, TestPremiseAStaleTableIsNoticed) {
  // A table with a changed default, or a section without its block, must not
  // pass the check above.
  const std::string readme = readmeText();
  std::string stale = readme;
  const std::string row = "| `robot.mass` |";
  ASSERT_NE(stale.find(row), std::string::npos);
  stale.replace(stale.find(row), row.size(), "| `robot.massive` |");
  EXPECT_NE(schema::withReferenceTables(stale), stale);
  std::string missing = readme;
  const std::string block = "<!-- keys: output -->";
  ASSERT_NE(missing.find(block), std::string::npos);
  missing.replace(missing.find(block), block.size(), "<!-- the output keys -->");
  EXPECT_THROW(schema::withReferenceTables(missing), std::runtime_error);
}

TEST(ScenarioSchema, EveryChoiceNameHasALibraryValueAndEveryDefaultIsAChoice) {
  // The names the loader accepts for a choice key are those of its table in
  // choices.hpp, and the default is one of them.
  const Scenario defaults;
  for (const schema::Field& f : schema::fields()) {
    if (f.kind != schema::Kind::Choice) continue;
    EXPECT_FALSE(f.choices.empty()) << f.path;
    const std::string def = f.text.get(defaults);
    EXPECT_NE(std::find(f.choices.begin(), f.choices.end(), def), f.choices.end())
        << f.path << ": the default `" << def << "` is not one of its choices";
    for (const std::string& name : f.choices) {
      const auto set = cddr::test_support::overridesForChoice(f.path, name, sourceDir());
      const Scenario s = cddr::scenario::parse("", "choice.yaml", set).scenario;
      EXPECT_EQ(f.text.get(s), name) << f.path;
    }
  }
}


TEST(ScenarioDocs, OutputTablesOfTheReadmeAreTheContracts) {
  // README.md lists every timeseries.csv column and summary.json number from
  // run_files.hpp (build/cddr_scenario_reference README.md rewrites them).
  std::ifstream in(std::filesystem::path(sourceDir()) / "README.md", std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  ASSERT_FALSE(text.str().empty());
  EXPECT_EQ(runfiles::withOutputTables(text.str()), text.str())
      << "README.md's output tables differ from run_files.hpp; run build/cddr_scenario_reference README.md";
}

// ------------------------------------------------- trajectory types (issue 12)
TEST(ScenarioPaths, WaypointsAndLinesParseAndRoundTrip) {
  const std::string w =
      "trajectory: {type: waypoints, points: [[0, 0], [0.1, 0.05], [-0.1, 0.1]], times: [0, 1, 2.5],\n"
      "             interpolation: quintic_pass}\n";
  const Scenario s = parseOk(w);
  ASSERT_EQ(s.trajectory.waypoints.points_m.size(), 3u);
  EXPECT_EQ(s.trajectory.waypoints.points_m[1], (Point{0.1, 0.05}));
  EXPECT_EQ(s.trajectory.waypoints.times_s, (std::vector<double>{0, 1, 2.5}));
  EXPECT_EQ(nameOf(s.trajectory.waypoints.interpolation), "quintic_pass");
  expectRoundTrip(w);
  expectRoundTrip("trajectory: {type: lines, points: [[0, 0], [0.1, 0]], speed_profile: trapezoidal,\n"
                  "             max_speed: 0.3, max_acceleration: 2, blend_radius: 0.01}\n");
  expectRoundTrip("trajectory: {type: lissajous, center: [0, 0], amplitude: [0.1, 0.05], frequency: [2, 1],\n"
                  "             phase_deg: 30, ramp: 0.2, duration: 3}\n");
}

TEST(ScenarioPaths, BadWaypointInputsAreNamed) {
  expectError("trajectory: {type: waypoints, points: [[0, 0]]}\n", {"trajectory.points", "at least 2 points"});
  expectError("trajectory: {type: waypoints}\n", {"trajectory.points", "at least 2 points"});
  expectError("trajectory: {type: waypoints, points: [[0, 0], [0.1, 0]], times: [0, 1, 2]}\n",
              {"trajectory.times", "one time per point: 2 points, 3 times"});
  expectError("trajectory: {type: waypoints, points: [[0, 0], [0.1, 0], [0, 0.1]], times: [0, 1, 0.5]}\n",
              {"trajectory.times", "strictly increasing", "times[3] = 0.5 s", "times[2] = 1 s"});
  expectError("trajectory: {type: waypoints, points: [[0, 0], [0.1, 0]], times: [0.2, 1]}\n",
              {"trajectory.times", "first time must be 0"});
  expectError("trajectory: {type: waypoints, points: [[0, 0], [0.9, 0]]}\n",
              {"trajectory.points[2]", "point 2"});
  expectError("trajectory: {type: waypoints, points: [[0, 0], [0.1, x]]}\n", {"trajectory.points[2]"});
  expectError("trajectory: {type: waypoints, points: [[0, 0], [0.1, 0]], times: [0, .nan]}\n",
              {"trajectory.times[2]"});
}

TEST(ScenarioPaths, BadLinesAndLissajousInputsAreNamed) {
  expectError("trajectory: {type: lines, points: [[0, 0], [0, 0], [0.1, 0]]}\n",
              {"trajectory.points", "repeats the point before it"});
  expectError("trajectory: {type: lines, points: [[0, 0], [0.1, 0]], blend_radius: 0.01}\n",
              {"trajectory.blend_radius", "trapezoidal"});
  expectError("trajectory: {type: lines, points: [[0, 0], [0.1, 0]], max_jerk: 0}\n",
              {"trajectory.max_jerk", "must be > 0"});
  expectError("trajectory: {type: lissajous, ramp: 2, duration: 3}\n",
              {"trajectory.duration", "at least twice trajectory.ramp"});
  expectError("trajectory: {type: lissajous, amplitude: [0.4, 0.1]}\n",
              {"case.yaml:1: trajectory.amplitude: the reference at t = ", "must lie strictly inside"});
  expectError("trajectory: {type: lissajous, frequency: [0, 1]}\n", {"trajectory.frequency", "> 0 Hz"});
}

TEST(ScenarioPaths, PathFilesAreFoundBesideTheScenarioAndTheirErrorsNamed) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "cddr_test_path_files";
  fs::create_directories(dir);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name, std::ios::binary) << text;
  };
  write("ok.csv", "t,x,y\n0,0,0\n1,0.1,0\n2,0.1,0.1\n");
  write("bad.gcode", "G0 X10\nG17\n");
  write("far.gcode", "G1 X900 F600\n");
  write("a.yaml", "robot: {cables: 4}\ntrajectory: {type: file, file: ok.csv}\n");
  write("b.yaml", "robot: {cables: 4}\ntrajectory: {type: gcode, file: bad.gcode}\n");
  write("c.yaml", "robot: {cables: 4}\ntrajectory: {type: gcode, file: far.gcode}\n");
  write("d.yaml", "robot: {cables: 4}\ntrajectory: {type: gcode}\n");
  // Relative to the scenario's folder, and absolute once loaded.
  const Scenario a = cddr::scenario::load((dir / "a.yaml").string()).scenario;
  EXPECT_EQ(fs::path(a.trajectory.source_file), (dir / "ok.csv").lexically_normal());
  auto loadError = [&](const std::string& name) {
    try {
      cddr::scenario::load((dir / name).string());
    } catch (const ScenarioError& e) {
      return std::string(e.what());
    }
    ADD_FAILURE() << name << " loaded";
    return std::string();
  };
  EXPECT_THAT(loadError("b.yaml"), HasSubstr("trajectory.file"));
  EXPECT_THAT(loadError("b.yaml"), HasSubstr("bad.gcode:2: unsupported word G17"));
  EXPECT_THAT(loadError("c.yaml"), HasSubstr("c.yaml:2: trajectory.file: the reference at t = "));
  EXPECT_THAT(loadError("c.yaml"), HasSubstr("must lie strictly inside the regular 4-gon"));
  EXPECT_THAT(loadError("d.yaml"), HasSubstr("needs the path of its file"));
  fs::remove_all(dir);
}

TEST(ScenarioPaths, SequencesReadTheirPiecesAsTrajectoriesAndNameThem) {
  const std::string seq =
      "robot: {cables: 4}\n"
      "trajectory:\n"
      "  type: sequence\n"
      "  segments:\n"
      "    - {type: lines, points: [[0, 0], [0.2, 0]]}\n"
      "    - {type: hold, center: [0.2, 0], duration: 0.5}\n";
  const Scenario s = parseOk(seq);
  ASSERT_EQ(s.trajectory.pieces.size(), 2u);
  EXPECT_EQ(nameOf(s.trajectory.pieces[0].type), "lines");
  EXPECT_EQ(s.trajectory.pieces[0].lines.points_m.size(), 2u);
  EXPECT_EQ(s.trajectory.pieces[1].hold.duration_s, 0.5);
  // The resolved scenario writes every key of every piece and reads back
  // to the same text.
  const std::string text = toYaml(s);
  EXPECT_EQ(toYaml(parseOk(text)), text);
  EXPECT_EQ(parseOk(text).trajectory.pieces[1].hold.point_m, (Point{0.2, 0}));
  // Errors inside a piece name it, with the file's line.
  expectError("robot: {cables: 4}\ntrajectory:\n  type: sequence\n  segments:\n    - {type: lines, points: [[0, 0], [0.9, 0]]}\n",
              {"case.yaml:5: trajectory.segments[1].points[2]", "must lie strictly inside"});
  expectError("trajectory:\n  type: sequence\n  segments:\n    - {type: sequence}\n",
              {"case.yaml:4: trajectory.segments[1].type", "cannot be a sequence itself"});
  expectError("trajectory:\n  type: sequence\n  segments:\n    - {type: hold, duraton: 1}\n",
              {"trajectory.segments[1].duraton", "unknown key"});
  expectError("trajectory: {type: sequence}\n", {"trajectory.segments", "at least one piece"});
  expectError("trajectory: {type: sequence, segments: [1, 2]}\n", {"trajectory.segments[1]", "expected a map"});
}

// ------------------------------------- pulleys left tangentially (issue 13)
TEST(ScenarioPulleyExit, ExitAndWrapParseOneForAllOrOnePerAnchorAndRoundTrip) {
  const Scenario d = parseOk("");
  EXPECT_EQ(nameOf(d.pulley.exit), "center") << "the paper's model by default";
  EXPECT_EQ(nameOf(d.pulley.wrap), "cw");
  EXPECT_TRUE(d.wraps.empty());
  const Scenario one = parseOk("robot: {pulley: {exit: tangent, wrap: ccw}}\n");
  EXPECT_EQ(nameOf(one.pulley.exit), "tangent");
  EXPECT_EQ(nameOf(one.robot.pulleys[2].wrap), "ccw");
  EXPECT_TRUE(one.notes.empty());
  const std::string list = "robot: {cables: 4, pulley: {exit: tangent, wrap: [cw, ccw, cw, ccw]}}\n";
  const Scenario four = parseOk(list);
  EXPECT_EQ(namesOf(four.wraps), (std::vector<std::string>{"cw", "ccw", "cw", "ccw"}));
  EXPECT_EQ(nameOf(four.robot.pulleys[1].wrap), "ccw");
  EXPECT_THAT(toYaml(four), HasSubstr("    wrap: [cw, ccw, cw, ccw]\n"));
  expectRoundTrip(list);
  expectRoundTrip("robot: {pulley: {exit: tangent, wrap: ccw}}\n");
  // One name given later (an override) replaces the list.
  const Scenario back = parseOk(list, {"robot.pulley.wrap=ccw"});
  EXPECT_TRUE(back.wraps.empty());
  EXPECT_EQ(nameOf(back.robot.pulleys[3].wrap), "ccw");
  // A wrap without a tangent exit does nothing: a note says so.
  const Scenario unused = parseOk("robot:\n  pulley: {wrap: ccw}\n");
  ASSERT_EQ(unused.notes.size(), 1u);
  EXPECT_THAT(unused.notes[0], HasSubstr("case.yaml:2: robot.pulley.wrap: not used"));
}

TEST(ScenarioPulleyExit, BadNamesAndListsAreNamedWithTheirLine) {
  expectError("robot:\n  pulley: {exit: tangnt}\n",
              {"case.yaml:2: robot.pulley.exit: unknown value; allowed: center, tangent (did you mean `tangent`?)",
               "(found `tangnt`)"});
  expectError("robot:\n  pulley:\n    wrap: [cw,\n           cwx, cw]\n",
              {"case.yaml:4: robot.pulley.wrap[2]: unknown value; allowed: cw, ccw", "(found `cwx`)"});
  expectError("robot:\n  pulley: {exit: tangent, wrap: [cw, ccw]}\n",
              {"case.yaml:2: robot.pulley.wrap: as a list needs one wrap per anchor: 3 anchors, 2 wraps"});
  expectError("robot: {pulley: {wrap: []}}\n", {"robot.pulley.wrap: an empty list"});
  expectError("robot: {pulley: {wrap: {a: 1}}}\n", {"robot.pulley.wrap", "expected one of the names, found a map"});
}

TEST(ScenarioPulleyExit, DrumsMustNotOverlapOrHoldTheAttachmentAtQZero) {
  // The unit triangle's anchors are 1 m apart: drums of 0.5 m touch.
  expectError("robot:\n  pulley: {exit: tangent,\n           radius: 0.5}\n",
              {"case.yaml:3: robot.pulley.radius: the drums of anchor 1", "overlap",
               "so the radius must be < 0.5 m", "(found `0.5`)"});
  // A vertex 0.057 m from the origin (beta = 0 there): inside a 0.06 m drum.
  expectError("robot:\n  anchors: [[-0.04, -0.04], [1, 0], [0, 1]]\n  pulley: {exit: tangent, radius: 0.06}\n"
              "trajectory: {type: hold, center: [0.2, 0.2]}\n",
              {"case.yaml:3: robot.pulley.radius: the drum of anchor 1 [-0.04, -0.04] contains the origin at q = 0"});
  // The same robot with centre exits is fine.
  parseOk("robot:\n  anchors: [[-0.04, -0.04], [1, 0], [0, 1]]\n  pulley: {radius: 0.06}\n"
          "trajectory: {type: hold, center: [0.2, 0.2]}\n");
  // A platform's attachment 3 0.042 m from its anchor's centre.
  const std::string platform =
      "robot:\n  anchors: [[-1, -0.75], [1, -0.75], [1, 0.75], [-1, 0.75]]\n  pulley: {exit: tangent}\n"
      "  platform:\n    inertia: 0.05\n    attachments: [[-0.15, -0.1], [0.15, -0.1],\n"
      "                  [0.97, 0.72], [-0.15, 0.1]]\n"
      "trajectory: {type: hold}\ncontroller: {kp: [2000, 2000, 60], kd: [60, 60, 2]}\n";
  expectError(platform, {"case.yaml:7: robot.platform.attachments[3]: the drum of anchor 3 [1, 0.75] contains "
                         "attachment 3 [0.97, 0.72] at q = 0"});
}

TEST(ScenarioPulleyExit, AReferencePathThatTakesAnAttachmentIntoADrumIsRefused) {
  // The paper's circle (0.2165 m about the centroid, 0.577 m from each
  // anchor) comes within 0.361 m of the anchors: drums of 0.4 m.
  expectError("robot: {pulley: {exit: tangent, radius: 0.4}}\ntrajectory:\n  radius: 0.2165\n",
              {"case.yaml:3: trajectory.radius: the reference path enters the drum of anchor",
               "at t = 0.293 s the end effector at X = [0.10227, 0.190822] m is 0.399829 m from the drum's centre",
               "(found `0.2165`)"});
  parseOk("robot: {pulley: {exit: tangent, radius: 0.35}}\ntrajectory: {radius: 0.2165}\n");
  // A platform whose centre stays 0.22 m from anchor 3 while its
  // attachment 3, 0.18 m further out, enters the drum.
  const std::string platform =
      "robot:\n  anchors: [[-1, -0.75], [1, -0.75], [1, 0.75], [-1, 0.75]]\n  pulley: {exit: tangent}\n"
      "  platform: {inertia: 0.05, attachments: [[-0.15, -0.1], [0.15, -0.1], [0.15, 0.1], [-0.15, 0.1]]}\n"
      "trajectory:\n  type: hold\n  center: [0.82, 0.62]\ncontroller: {kp: [2000, 2000, 60], kd: [60, 60, 2]}\n";
  expectError(platform, {"case.yaml:7: trajectory.center: the reference path enters the drum of anchor 3",
                         "cable 3's attachment (b = [0.15, 0.1] m"});
  // Turned by 90 degrees the attachment points elsewhere: accepted.
  parseOk(platform, {"trajectory.orientation.theta0_deg=90"});
  // The check follows the reference itself: a hold does not move, so a
  // follow_path orientation keeps theta0 there and never turns the
  // attachment back into the drum.
  parseOk(platform, {"trajectory.orientation.theta0_deg=90", "trajectory.orientation.profile=follow_path",
                     "trajectory.orientation.amplitude_deg=-100"});
  // A sequence names the piece.
  expectError("robot: {cables: 4, pulley: {exit: tangent, radius: 0.1}}\ntrajectory:\n  type: sequence\n"
              "  segments:\n    - {type: lines, points: [[0, 0], [0.2, 0]]}\n"
              "    - {type: lines, points: [[0.2, 0], [0.45, 0.45]]}\n",
              {"case.yaml:6: trajectory.segments[2]: the reference path enters the drum of anchor 3"});
}

TEST(ScenarioPaths, APlatformFollowsASequence) {
  // The pieces are read with the robot alone: the platform's own checks
  // (per-axis gains, the orientation) are the whole scenario's, not a piece's.
  const Scenario s = parseOk(
      "robot:\n  anchors: [[-1, -0.75], [1, -0.75], [1, 0.75], [-1, 0.75]]\n"
      "  platform: {inertia: 0.05, attachments: [[-0.15, -0.1], [0.15, -0.1], [0.15, 0.1], [-0.15, 0.1]]}\n"
      "trajectory:\n  type: sequence\n  segments:\n    - {type: lines, points: [[0, 0], [0.2, 0]]}\n"
      "controller: {kp: [2000, 2000, 60], kd: [60, 60, 2]}\n");
  EXPECT_EQ(s.trajectory.pieces.size(), 1u);
  // and the scenario's own platform checks still hold
  expectError("robot:\n  anchors: [[-1, -0.75], [1, -0.75], [1, 0.75], [-1, 0.75]]\n"
              "  platform: {inertia: 0.05, attachments: [[-0.15, -0.1], [0.15, -0.1], [0.15, 0.1], [-0.15, 0.1]]}\n"
              "trajectory:\n  type: sequence\n  segments:\n    - {type: lines, points: [[0, 0], [0.2, 0]]}\n",
              {"controller.kp: a platform needs one gain per axis"});
}

}  // namespace
}  // namespace cddr::scenario

namespace cddr::scenario {
namespace {

TEST(PaperCases, EachShippedPaperScenarioIsItsOwnCaseAndAChangedKeyIsNot) {
  // scenarios/paper/paper.json names the paper's four scenario files: each,
  // loaded as a user would, is classified as that case (its figure); a key
  // outside `may_differ` changed makes it another robot, and one inside
  // does not.
  const runfiles::PaperData& paper = runfiles::paperData();
  ASSERT_EQ(paper.cases.size(), 4u);
  for (const runfiles::PaperCase& c : paper.cases) {
    const std::string file = sourceDir() + "/scenarios/paper/" + c.scenario;
    const auto pc = paperCase(load(file));
    EXPECT_TRUE(pc.is) << c.scenario << ": " << ::testing::PrintToString(pc.mismatches);
    EXPECT_THAT(pc.name, HasSubstr(c.figure)) << c.scenario;
    const auto heavier = paperCase(load(file, {keys::robot::mass + "=1.5"}));
    EXPECT_FALSE(heavier.is) << c.scenario;
    EXPECT_THAT(::testing::PrintToString(heavier.mismatches), HasSubstr(keys::robot::mass + " = 1.5"));
    EXPECT_TRUE(paper.mayDiffer(keys::simulation::model));
    EXPECT_TRUE(paperCase(load(file, {keys::simulation::model + "=reduced"})).is) << c.scenario;
  }
}

}  // namespace
}  // namespace cddr::scenario
