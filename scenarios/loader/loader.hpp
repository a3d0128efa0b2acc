// The scenario loader's phases, over one YAML tree. Internal to
// scenarios/loader/: reader.cpp (the text, the overrides, the structure and
// the single values), relations.cpp (checks that relate keys), build.cpp
// (the model built once, and the checks its objects answer).
//
// Loading runs in phases:
//   0. parse the YAML text (a text that is not YAML, or holds several
//      documents, is rejected at once); apply the --set overrides to the tree;
//   1. structure: every map key known (with a suggestion when not), no
//      duplicates, sections are maps;
//   2. values: types, NaN/infinity, choice names, ranges of single keys (read
//      from the tree as it is: the first of duplicate keys, unknown keys
//      skipped, a section that is not a map gives its defaults), each into
//      the library's member its key is bound to (scenario_schema.hpp);
//   3. relations: anchors vs cables, anchor polygon convex and
//      counter-clockwise around the origin, min vs max tension, output grid
//      vs duration, points, circle and initial position inside the anchors'
//      polygon, platform and pulley exits;
//   4. the model: the path file read, the robot, the trajectory and the
//      controller built, and the reference checked against the frame and
//      the drums by sampling the trajectory itself.
// The override, structure and value errors are collected together and thrown
// as one ScenarioError (one per line), so a user fixes them in one round.
// Each later phase runs only when the ones before found nothing: its checks
// take every value before it as valid.
// Every message reads "<origin>:<line>: <key.path>: <problem> (found `<v>`)",
// or "--set <override>: ..." for a value that came from an override.
#pragma once

#include "key_tree.hpp"
#include "scenario.hpp"
#include "scenario_schema.hpp"

#include <yaml-cpp/yaml.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace cddr::scenario {

/// The trajectory must keep this distance from every edge of the anchors'
/// polygon, as a fraction of the polygon's longest edge (1 mm for a 1 m frame).
constexpr double kMarginFraction = 1.0e-3;
/// At most this many messages in one ScenarioError.
constexpr std::size_t kMaxErrors = 25;
/// A file path in a message is shown whole (but printable) up to this length.
constexpr std::size_t kMaxShownPath = 4096;

class Loader {
 public:
  explicit Loader(std::string origin);

  /// Phases 0-4 on a scenario text.
  Model run(const std::string& text, const std::vector<std::string>& overrides);
  /// Phases 0-3 on a scenario text, the robot resolved (parseValues).
  Scenario runValues(const std::string& text, const std::vector<std::string>& overrides);
  /// Phases 1-3 on a tree already parsed (a piece of trajectory.segments
  /// with the robot of its scenario).
  Scenario runOn(const YAML::Node& root);

 private:
  struct Entry {
    YAML::Node key;
    YAML::Node value;
  };

  // ---- messages (reader.cpp)
  std::optional<std::string> overrideFor(const std::string& path) const;
  std::string where(const std::string& path, const YAML::Mark& mark) const;
  void error(const std::string& path, const YAML::Mark& mark, const std::string& problem, const std::string& found);
  /// An error about the value at `path`, wherever it came from (file, --set
  /// or the default `fallback` text).
  void valueError(const std::string& path, const std::string& problem, const std::string& fallback);
  void note(Scenario& s, const std::string& path, const std::string& text) const;
  void flush();

  // ---- phase 0 (reader.cpp)
  void parse(const std::string& text);
  void applyOverride(const std::string& o);

  // ---- phase 1 (reader.cpp)
  void checkStructure(const YAML::Node& node, const tree::Key& spec, const std::string& path);

  // ---- phase 2 (reader.cpp)
  std::optional<Entry> lookup(const std::string& path) const;
  bool has(const std::string& path) const { return lookup(path).has_value(); }
  std::optional<YAML::Node> lookupItem(const std::string& path) const;
  bool number(const std::string& path, const YAML::Node& value, const YAML::Mark& mark, bool allowInf, double& out,
              const std::string& role = "", const std::string& whole = "");
  bool readDouble(const std::string& path, double& out, bool allowInf = false);
  bool readInt(const std::string& path, long long& out);
  bool readBool(const std::string& path, bool& out);
  /// False when the key is given but is not a string (the error is reported).
  bool readString(const std::string& path, std::string& out, bool* given = nullptr);
  bool readEnum(const std::string& path, std::string& out, const std::vector<std::string>& allowed);
  /// A choice key that also takes a list of names, one per anchor.
  bool readEnums(const std::string& path, std::string& one, std::vector<std::string>& list,
                 const std::vector<std::string>& allowed, bool& is_list);
  bool enumValue(const std::string& path, const YAML::Node& n, const YAML::Mark& mark,
                 const std::vector<std::string>& allowed, std::string& out);
  bool point(const std::string& path, const YAML::Node& n, const YAML::Mark& mark, Vec2& out);
  bool readPoint(const std::string& path, Vec2& out, bool allowNull = false);
  /// The list at `path` for the readers of lists: absent (nothing read), `~`
  /// (the default: none), not a list (reported: `expected` says what it
  /// should be), or a list (in `e`).
  enum class ListRead { Absent, Null, Bad, List };
  ListRead readList(const std::string& path, const std::string& expected, std::optional<Entry>& e);
  bool readPoints(const std::string& path, std::vector<Vec2>& out, int minItems);
  bool readNumbers(const std::string& path, std::vector<double>& out);
  bool readSegments(const std::string& path, std::vector<TrajectorySpec>& out);
  void require(bool ok, const std::string& path, double v, const std::string& problem);
  void readField(const schema::Field& f, Scenario& s);
  void checkField(const schema::Field& f, const Scenario& s);
  Scenario readValues();

  // ---- phase 3 (relations.cpp)
  YAML::Mark markOf(const std::string& path) const;
  YAML::Mark anchorMark(std::size_t i) const;
  std::string anchorsFound(const std::vector<Vec2>& A) const;
  void anchorError(std::size_t i, const std::string& problem, const Vec2& p);
  bool checkAnchorPolygon(const std::vector<Vec2>& A);
  void checkRelations(Scenario& s);
  void checkTrajectory(Scenario& s, const std::vector<Vec2>& A, double margin, const std::string& polygon);
  void checkPlatform(Scenario& s, const std::vector<Vec2>& A, double margin, const std::string& polygon);
  void checkPulleyExits(Scenario& s, const std::vector<Vec2>& A);
  /// The frame as messages name it ("the regular 3-gon of side 1 m (...)").
  static std::string polygonName(const FrameSpec& frame);
  /// kMarginFraction of the polygon's longest edge, m.
  static double frameMargin(const std::vector<Vec2>& A);
  /// Why X is not strictly inside the polygon A with `margin` ("" when it is).
  std::string outsideProblem(const std::vector<Vec2>& A, const Vec2& X, double margin, const std::string& what,
                             const std::string& polygon) const;

  // ---- phase 4 (build.cpp)
  Model build(Scenario s);
  void resolveRobot(Scenario& s) const;
  bool readPathFile(Scenario& s);
  /// The first point of a path file read (readPathFile) that lies outside
  /// the frame, as " (FILE:LINE holds [x, y], outside the frame)"; "" when
  /// none does.
  std::string pathPointOutside() const { return pathPointOutside_; }
  void checkReference(const Model& m);

  std::string source_;  // as given (Scenario::source_file)
  std::string origin_;  // as shown in messages
  YAML::Node root_;
  std::map<std::string, std::string> overridden_;  // key path -> the --set text
  std::vector<std::string> errors_;
  std::string pathPointOutside_;
  /// A piece of trajectory.segments, checked with its scenario's robot (the
  /// orientation is the whole sequence's: its scenario checks the path).
  bool piece_ = false;
};

/// The path of the i-th anchor (0-based index) in messages: anchors and
/// cables are numbered from 1 everywhere the user looks (the video, the
/// CSV's t1_N..., the summary's "cable 1"), so robot.anchors[1] is the first.
std::string anchorPath(std::size_t i);
/// "anchor 1" for index 0, as anchorPath.
std::string anchorName(std::size_t i);
/// "key[k]" for the k-th item (1-based) of a list key.
std::string itemPath(const std::string& key, std::size_t k);
/// The process's load interrupt (setLoadInterrupt) says stop.
bool loadInterrupted();

}  // namespace cddr::scenario
