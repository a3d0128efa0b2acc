// Scenario loading refuses what it must: unknown keys, wrong types,
// non-physical values, bad anchor polygons and references outside the
// frame, each message naming origin, line, key and value.

#include "scenario_test_support.hpp"

namespace {

using namespace scenario_test;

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

}  // namespace
