// The shipped scenarios load and round-trip, and scenarios/README.md
// documents every key as the schema declares it.

#include "scenario_test_support.hpp"

namespace {

using namespace scenario_test;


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
  // trajectory.period is the time of ONE revolution (plugin/ agrees:
  // Trajectory::period); the reference must say so where a user looks it up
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

// ------------------------------------------------------------- trajectory types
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

// ------------------------------------------------- pulleys left tangentially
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
