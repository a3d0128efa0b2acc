// Scenario loading: overrides (--set), the fuzz corpus and hostile input,
// and numerical faults.

#include "scenario_test_support.hpp"

namespace {

using namespace scenario_test;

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
