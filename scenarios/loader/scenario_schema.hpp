// The declared schema of a scenario: every key once, in file order, with the
// member it fills, its unit, meaning, allowed values and its check. The
// loader (reading, single-value checks, the key tree for unknown keys and
// suggestions), toYaml and the key reference of scenarios/README.md are all
// driven by this table (scenario_schema.cpp). Checks that relate several keys
// stay hand-written, in scenario.cpp's relation phase.
//
// Adding a key: its path in scenario_keys.hpp, one entry in the table bound
// to the member of the library's struct it fills (its default is that
// struct's), the code that uses the value, and a test.
#pragma once

#include "choices.hpp"
#include "scenario.hpp"
#include "scenario_keys.hpp"

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace cddr::scenario::schema {

/// Upper bound on robot.cables (and on the anchors listed): far beyond any
/// planar robot, it only stops a typo from allocating a gigantic polygon.
constexpr int kMaxCables = 1000;
/// Loosest integrator accuracy accepted.
constexpr double kMaxAccuracy = 1.0e-2;
/// Longest fixed step of `integrator: time_stepping` accepted, s: ten times
/// the default 1 ms. The method is first order, so a longer step only
/// stops a typo (a step in ms) from giving a meaningless run.
constexpr double kMaxTimeStep_s = 1.0e-2;
/// simulation.accuracy when absent with elastic cables (accuracyDefault).
constexpr double kElasticAccuracy = 1.0e-7;
/// Longest simulation.duration, s (about 116 days): a double then still
/// resolves t to 2e-9 s, far below any integrator step.
constexpr double kMaxDuration = 1.0e7;
/// Highest output.sample_hz: a row every microsecond.
constexpr double kMaxSampleHz = 1.0e6;
/// Most rows of timeseries.csv (duration x sample_hz), and the largest file
/// its rows may make (bytes, estimated at 14 bytes a value): a run whose
/// outputs would exceed either is refused when loaded, with the figure.
constexpr double kMaxRows = 1.0e8;
constexpr double kMaxCsvBytes = 2.0e10;
/// The shortest time step between two timed points of a path (`waypoints`
/// times, the rows of a path CSV), s: the references between them stay
/// finite (a step of 1e-300 s turns a metre into 1e300 m/s).
constexpr double kMinTimeStep = 1.0e-6;
/// The largest coordinate of a path file's point, m (any frame is far
/// smaller; the frame check then says where).
constexpr double kMaxCoordinate = 1.0e3;
/// Motion limits of `lines`, `waypoints` and G-code (m/s, m/s^2, m/s^3):
/// far beyond a cable robot, they keep the timed pieces finite.
constexpr double kMaxSpeed = 1.0e3;
constexpr double kMaxAcceleration = 1.0e6;
constexpr double kMaxJerk = 1.0e9;

enum class Kind {
  Text,           ///< a UTF-8 string
  Choice,         ///< one of `choices`
  Number,         ///< a double (finite unless allow_infinity)
  Integer,        ///< an int, written without a fraction
  Bool,           ///< true / false
  Point,          ///< [x, y]
  OptionalPoint,  ///< [x, y] or ~ (NaN, NaN)
  Points,         ///< [[x, y], ...] or ~ (empty), at least min_items
  Numbers,        ///< [a, b, ...] or ~ (empty)
  Segments,       ///< [{trajectory keys}, ...] or ~ (empty): trajectory.segments
  Gains,          ///< a number (into `number`, `numbers` emptied) or a list of
                  ///< numbers, one per pose axis (into `numbers`): controller.kp, kd
};

/// How a field reads and writes its member: `get` gives the value as the
/// YAML file has it (degrees, a choice's name, [x, y]), `set` converts it
/// into the library's member (radians, the enum, a Vec2). A key that serves
/// several parameter sets (trajectory.center: the circle's centre, the held
/// point, the Lissajous centre, the G-code origin) sets each of them and
/// reads the first.
template <class T>
struct Binding {
  std::function<T(const Scenario&)> get;
  std::function<void(Scenario&, const T&)> set;
  explicit operator bool() const { return static_cast<bool>(get); }
};

struct Field {
  std::string path;     ///< "robot.pulley.radius" (keys:: in scenario_keys.hpp)
  Kind kind = Kind::Number;
  std::string unit;     ///< "" when dimensionless or not a number
  std::string meaning;  ///< one line for the key reference
  std::string allowed;  ///< what the key accepts, for the key reference ("" = from `choices`)
  /// The default as the key reference shows it; "" = the value of a
  /// default-constructed Scenario as toYaml writes it.
  std::string default_doc;
  /// Appended to the default in the key reference ("(unbounded)").
  std::string default_note;

  bool allow_infinity = false;        ///< Number
  int min_items = 0;                  ///< Points: the fewest points a list may have
  std::vector<std::string> choices;   ///< Choice: the names of choices.hpp
  std::vector<std::string> choice_docs;  ///< Choice: a few words per name ("" = none)
  /// Number and Integer: the problem with a value ("" = fine), e.g. "must be > 0".
  std::function<std::string(double)> check;

  // The binding; the one of its kind is set (Gains: `number` and `numbers`).
  Binding<double> number;
  Binding<long long> integer;
  Binding<bool> boolean;
  Binding<std::string> text;                      ///< Text, and Choice as one name
  /// Choice, optional: a list of names is accepted too, one per anchor
  /// (one name: `text`, and the list emptied).
  Binding<std::vector<std::string>> texts;
  Binding<Vec2> point;                            ///< Point, OptionalPoint (NaN: ~)
  Binding<std::vector<Vec2>> points;
  Binding<std::vector<double>> numbers;           ///< Numbers, and Gains as a list
  Binding<std::vector<TrajectorySpec>> segments;

  /// Optional: the default when the key is absent, decided from the other
  /// keys; returns the note that tells the user (nullopt = no note).
  std::optional<std::string> (*resolve_absent)(Scenario&) = nullptr;
  /// Optional: the value as toYaml writes it, when not the plain value (with
  /// a comment, or derived from other keys).
  std::string (*yaml)(const Scenario&) = nullptr;
};

/// Every key, in file order (the order of toYaml and of the key reference).
const std::vector<Field>& fields();

/// The field of a key path, or nullptr.
const Field* find(const std::string& path);

/// The value of `f` in `s` as the resolved scenario writes it (after "key: ").
std::string yamlValue(const Field& f, const Scenario& s);

/// The key reference of scenarios/README.md: the markdown table of the keys
/// of one top-level section ("" for the top-level keys), generated from the
/// fields: key, meaning, unit, default (of a default Scenario), allowed.
std::string referenceTable(const std::string& section);
/// The sections of the reference, in order ("" first).
std::vector<std::string> referenceSections();
/// `readme` with every table between `<!-- keys: SECTION -->` and
/// `<!-- /keys -->` (SECTION `top` for the top-level keys) replaced by
/// referenceTable(SECTION). Throws std::runtime_error when a section has no
/// such block, or a block names no section.
std::string withReferenceTables(const std::string& readme);

}  // namespace cddr::scenario::schema
