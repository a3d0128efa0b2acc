// Strict loading of scenario files, phase 2 (loader.hpp): every declared
// key's value read from the tree (types, NaN and infinity, choice names,
// lists, a sequence's pieces) into the library's member its key is bound
// to, and the single-value checks.
#include "loader.hpp"

#include "scenario_text.hpp"
#include "scenario_yaml.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <limits>
#include <regex>
#include <sstream>

namespace cddr::scenario {

using text::formatNumber;
using tree::join;
using tree::plainList;
using yaml::kind;
using yaml::printable;
using yaml::shown;

namespace {

std::string fileStem(const std::string& origin) {
  std::string stem = std::filesystem::path(origin).stem().string();
  return stem.empty() ? std::string("scenario") : stem;
}

}  // namespace

// ---------------------------------------------------------- phase 2: values

std::optional<Loader::Entry> Loader::lookup(const std::string& path) const {
  YAML::Node cur;
  cur.reset(root_);
  YAML::Node key;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    const std::string part = path.substr(start, dot - start);
    if (!cur.IsMap()) return std::nullopt;
    bool found = false;
    for (auto it = cur.begin(); it != cur.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == part) {
        key.reset(it->first);
        YAML::Node v = it->second;
        cur.reset(v);
        found = true;
        break;
      }
    }
    if (!found) return std::nullopt;
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return Entry{key, cur};
}

std::optional<YAML::Node> Loader::lookupItem(const std::string& path) const {
  const std::size_t open = path.rfind('[');
  if (open == std::string::npos || path.back() != ']') return std::nullopt;
  auto e = lookup(path.substr(0, open));
  if (!e || !e->value.IsSequence()) return std::nullopt;
  std::size_t k = 0;
  const auto r = std::from_chars(path.data() + open + 1, path.data() + path.size() - 1, k);
  if (r.ec != std::errc() || k < 1 || k > e->value.size()) return std::nullopt;
  return e->value[k - 1];
}

/// A number at `value` (the node of `path`, or an element of it). The error,
/// if any, is reported at `path`. A coordinate of a point: `role` is "x" or
/// "y" and `whole` the point's text.
bool Loader::number(const std::string& path, const YAML::Node& value, const YAML::Mark& mark, bool allowInf,
                    double& out, const std::string& role, const std::string& whole) {
  const std::string shownWhole = whole.empty() ? shown(value) : whole;
  const std::string as = role.empty() ? "" : " as " + role;
  const std::string part = role.empty() ? "" : " (" + role + " = " + shown(value) + ")";
  double v = 0;
  switch (yaml::toDouble(value, v)) {
    case yaml::NumStatus::kNotNumber:
      error(path, mark,
            "expected a number" + as + ", found " + kind(value) + (role.empty() ? "" : " `" + shown(value) + "`"),
            shownWhole);
      return false;
    case yaml::NumStatus::kRange: error(path, mark, "number out of the range of a double" + part, shownWhole); return false;
    case yaml::NumStatus::kOk: break;
  }
  if (std::isnan(v)) {
    error(path, mark, "NaN is not allowed" + part, shownWhole);
    return false;
  }
  if (std::isinf(v) && !allowInf) {
    error(path, mark, "must be finite" + part, shownWhole);
    return false;
  }
  out = v;
  return true;
}

bool Loader::readDouble(const std::string& path, double& out, bool allowInf) {
  auto e = lookup(path);
  return e && number(path, e->value, e->key.Mark(), allowInf, out);
}

bool Loader::readInt(const std::string& path, long long& out) {
  auto e = lookup(path);
  if (!e) return false;
  const YAML::Node& n = e->value;
  std::string s = n.IsScalar() ? n.Scalar() : std::string();
  bool ok = n.IsScalar() && n.Tag() != "!" && !s.empty();
  for (std::size_t i = 0; ok && i < s.size(); ++i)
    ok = std::isdigit(static_cast<unsigned char>(s[i])) || (i == 0 && (s[i] == '-' || s[i] == '+'));
  long long v = 0;
  if (ok) {
    const char* b = s.data() + (s[0] == '+' ? 1 : 0);
    auto r = std::from_chars(b, s.data() + s.size(), v);
    ok = r.ec == std::errc() && r.ptr == s.data() + s.size();
    if (r.ec == std::errc::result_out_of_range || v > 1000000000LL || v < -1000000000LL) {
      error(path, e->key.Mark(), "integer out of range", shown(n));
      return false;
    }
  }
  if (!ok) {
    error(path, e->key.Mark(), "expected an integer, found " + kind(n), shown(n));
    return false;
  }
  out = v;
  return true;
}

bool Loader::readBool(const std::string& path, bool& out) {
  auto e = lookup(path);
  if (!e) return false;
  const YAML::Node& n = e->value;
  if (n.IsScalar() && n.Tag() != "!") {
    const std::string& s = n.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") {
      out = true;
      return true;
    }
    if (s == "false" || s == "False" || s == "FALSE") {
      out = false;
      return true;
    }
  }
  error(path, e->key.Mark(), "expected `true` or `false`, found " + kind(n), shown(n));
  return false;
}

bool Loader::readString(const std::string& path, std::string& out, bool* given) {
  auto e = lookup(path);
  if (given) *given = e.has_value();
  if (!e) return true;
  if (!e->value.IsScalar()) {
    error(path, e->key.Mark(), "expected a string, found " + kind(e->value), shown(e->value));
    return false;
  }
  // toYaml could not write other bytes back (yaml-cpp's emitter replaces
  // them), and the name becomes a folder and a JSON string
  if (!yaml::utf8(e->value.Scalar())) {
    error(path, e->key.Mark(), "must be UTF-8 text (the bytes shown as \\xNN are not)", shown(e->value));
    return false;
  }
  out = e->value.Scalar();
  return true;
}

bool Loader::readEnum(const std::string& path, std::string& out, const std::vector<std::string>& allowed) {
  auto e = lookup(path);
  return e && enumValue(path, e->value, e->key.Mark(), allowed, out);
}

bool Loader::readEnums(const std::string& path, std::string& one, std::vector<std::string>& list,
                       const std::vector<std::string>& allowed, bool& is_list) {
  auto e = lookup(path);
  if (!e) return false;
  const YAML::Node& n = e->value;
  is_list = n.IsSequence();
  if (!is_list) return enumValue(path, n, e->key.Mark(), allowed, one);
  if (n.size() == 0) {
    error(path, e->key.Mark(), "an empty list: give one name for every anchor, or a list with one per anchor", shown(n));
    return false;
  }
  std::vector<std::string> names;
  bool ok = true;
  for (std::size_t i = 0; i < n.size(); ++i) {
    std::string name;
    const YAML::Mark m = n[i].Mark().line >= 0 ? n[i].Mark() : e->key.Mark();
    ok = enumValue(itemPath(path, i + 1), n[i], m, allowed, name) && ok;
    names.push_back(name);
  }
  if (ok) list = names;
  return ok;
}

bool Loader::enumValue(const std::string& path, const YAML::Node& n, const YAML::Mark& mark,
                       const std::vector<std::string>& allowed, std::string& out) {
  const std::string s = n.IsScalar() ? n.Scalar() : std::string();
  if (n.IsScalar() && std::find(allowed.begin(), allowed.end(), s) != allowed.end()) {
    out = s;
    return true;
  }
  std::string hint;
  if (n.IsScalar()) {
    std::size_t best = std::string::npos;
    std::string cand;
    for (const std::string& a : allowed) {
      const std::size_t d = tree::editDistance(tree::lower(s), a);
      if (d < best) best = d, cand = a;
    }
    if (best <= std::max<std::size_t>(2, s.size() / 3)) hint = " (did you mean `" + cand + "`?)";
  }
  error(path, mark,
        (n.IsScalar() ? std::string("unknown value") : "expected one of the names, found " + kind(n)) +
            "; allowed: " + plainList(allowed) + hint,
        shown(n));
  return false;
}

bool Loader::point(const std::string& path, const YAML::Node& n, const YAML::Mark& mark, Vec2& out) {
  if (!n.IsSequence() || n.size() != 2) {
    error(path, mark, "expected a point [x, y] (a list of 2 numbers), found " + kind(n), shown(n));
    return false;
  }
  Vec2 p;
  for (std::size_t i = 0; i < 2; ++i)
    if (!number(path, n[i], mark, false, p[static_cast<Eigen::Index>(i)], i == 0 ? "x" : "y", shown(n))) return false;
  out = p;
  return true;
}

bool Loader::readPoint(const std::string& path, Vec2& out, bool allowNull) {
  auto e = lookup(path);
  if (!e) return false;
  if (allowNull && e->value.IsNull()) {
    out = Vec2::Constant(std::numeric_limits<double>::quiet_NaN());
    return true;
  }
  return point(path, e->value, e->key.Mark(), out);
}

Loader::ListRead Loader::readList(const std::string& path, const std::string& expected, std::optional<Entry>& e) {
  e = lookup(path);
  if (!e) return ListRead::Absent;
  if (e->value.IsNull()) return ListRead::Null;
  if (!e->value.IsSequence()) {
    error(path, e->key.Mark(), "expected " + expected + ", found " + kind(e->value), shown(e->value));
    return ListRead::Bad;
  }
  return ListRead::List;
}

bool Loader::readPoints(const std::string& path, std::vector<Vec2>& out, int minItems) {
  const bool anchors = path == keys::robot::anchors;
  std::optional<Entry> e;
  switch (readList(path,
                   std::string("a list of points [[x, y], ...] (or null") + (anchors ? " for the regular polygon" : "") + ")",
                   e)) {
    case ListRead::Absent:
    case ListRead::Bad: return false;
    case ListRead::Null: out.clear(); return true;
    case ListRead::List: break;
  }
  const YAML::Node& n = e->value;
  std::vector<Vec2> ps;
  bool ok = true;
  for (std::size_t i = 0; i < n.size(); ++i) {
    Vec2 p;
    const YAML::Mark m = n[i].Mark().line >= 0 ? n[i].Mark() : e->key.Mark();
    if (point(itemPath(path, i + 1), n[i], m, p)) ps.push_back(p);
    else ok = false;
  }
  if (!ok) return false;
  if (ps.size() < static_cast<std::size_t>(minItems)) {
    error(path, e->key.Mark(),
          "at least " + std::to_string(minItems) +
              (anchors ? " anchors are needed (a planar robot needs n >= 3 cables)" : " points are needed") +
              "; the list has " + std::to_string(ps.size()),
          shown(n));
    return false;
  }
  if (ps.size() > static_cast<std::size_t>(schema::kMaxCables) && anchors) {
    error(path, e->key.Mark(), "at most " + std::to_string(schema::kMaxCables) + " anchors", "");
    return false;
  }
  out = ps;
  return true;
}

bool Loader::readNumbers(const std::string& path, std::vector<double>& out) {
  std::optional<Entry> e;
  switch (readList(path, "a list of numbers [a, b, ...] (or null)", e)) {
    case ListRead::Absent:
    case ListRead::Bad: return false;
    case ListRead::Null: out.clear(); return true;
    case ListRead::List: break;
  }
  const YAML::Node& n = e->value;
  std::vector<double> vs;
  bool ok = true;
  for (std::size_t i = 0; i < n.size(); ++i) {
    double v = 0;
    const YAML::Mark m = n[i].Mark().line >= 0 ? n[i].Mark() : e->key.Mark();
    if (number(itemPath(path, i + 1), n[i], m, false, v)) vs.push_back(v);
    else ok = false;
  }
  if (ok) out = vs;
  return ok;
}

/// trajectory.segments: each element is loaded as the trajectory of a
/// scenario with this scenario's robot (a second Loader over the same nodes,
/// so lines stay the file's), and its messages name the piece,
/// trajectory.segments[k].
bool Loader::readSegments(const std::string& path, std::vector<TrajectorySpec>& out) {
  std::optional<Entry> e;
  switch (readList(path, "a list of trajectory maps [{type: ..., ...}, ...]", e)) {
    case ListRead::Absent:
    case ListRead::Bad: return false;
    case ListRead::Null: out.clear(); return true;
    case ListRead::List: break;
  }
  const YAML::Node& n = e->value;
  if (n.size() == 0) {
    error(path, e->key.Mark(), "a sequence needs at least one piece", shown(n));
    return false;
  }
  const std::string section = tree::split(keys::trajectory::type).front();
  const std::string orientation = tree::split(keys::trajectory::orientation::profile)[1];
  const std::string type = tree::split(keys::trajectory::type).back();
  const std::string robot = tree::split(keys::robot::mass).front();
  std::vector<TrajectorySpec> pieces;
  bool ok = true;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string piece = itemPath(path, i + 1);
    const YAML::Node item = n[i];
    if (item.IsMap() && item[orientation]) {
      error(join(piece, orientation), item[orientation].Mark(),
            "a piece of a sequence has no orientation of its own: give " + section + "." + orientation +
                " once, for the whole sequence",
            shown(item[orientation]));
      ok = false;
      continue;
    }
    const std::string sequence = choiceName(trajectoryTypes(), keys::trajectory::type, TrajectoryType::Sequence);
    if (item.IsMap() && item[type] && item[type].IsScalar() && item[type].Scalar() == sequence) {
      error(join(piece, type), item[type].Mark(), "a piece of a sequence cannot be a sequence itself", sequence);
      ok = false;
      continue;
    }
    YAML::Node piecesTree(YAML::NodeType::Map);
    if (auto r = lookup(robot)) piecesTree[robot] = r->value;
    piecesTree[section] = item;
    try {
      pieces.push_back(Loader(source_).runOn(piecesTree).trajectory);
    } catch (const ScenarioError& err) {
      ok = false;
      std::istringstream lines(err.what());
      for (std::string line; std::getline(lines, line);) {
        // Name the piece's keys (trajectory.x -> trajectory.segments[k].x).
        static const std::regex key("\\b" + section + "(?=[.:])");
        line = std::regex_replace(line, key, piece);
        errors_.push_back(line);
      }
    }
  }
  if (ok) out = pieces;
  return ok;
}

void Loader::require(bool ok, const std::string& path, double v, const std::string& problem) {
  if (!ok) valueError(path, problem, formatNumber(v));
}

void Loader::readField(const schema::Field& f, Scenario& s) {
  using schema::Kind;
  switch (f.kind) {
    case Kind::Text: {
      std::string v = f.text.get(s);
      bool given = false;
      if (readString(f.path, v, &given) && given) f.text.set(s, v);
      return;
    }
    case Kind::Choice: {
      std::string one = f.text.get(s);
      if (!f.texts) {
        if (readEnum(f.path, one, f.choices)) f.text.set(s, one);
        return;
      }
      std::vector<std::string> list;
      bool isList = false;
      if (!readEnums(f.path, one, list, f.choices, isList)) return;
      if (isList) {
        f.texts.set(s, list);
      } else {
        f.text.set(s, one);
        f.texts.set(s, {});
      }
      return;
    }
    case Kind::Number: {
      double v = f.number.get(s);
      if (readDouble(f.path, v, f.allow_infinity)) f.number.set(s, v);
      return;
    }
    case Kind::Integer: {
      long long v = f.integer.get(s);
      if (readInt(f.path, v)) f.integer.set(s, v);
      return;
    }
    case Kind::Bool: {
      bool v = f.boolean.get(s);
      if (readBool(f.path, v)) f.boolean.set(s, v);
      return;
    }
    case Kind::Point:
    case Kind::OptionalPoint: {
      Vec2 v = f.point.get(s);
      if (readPoint(f.path, v, f.kind == Kind::OptionalPoint)) f.point.set(s, v);
      return;
    }
    case Kind::Points: {
      std::vector<Vec2> v;
      if (readPoints(f.path, v, f.min_items)) f.points.set(s, v);
      return;
    }
    case Kind::Numbers: {
      std::vector<double> v;
      if (readNumbers(f.path, v)) f.numbers.set(s, v);
      return;
    }
    case Kind::Segments: {
      std::vector<TrajectorySpec> v;
      if (readSegments(f.path, v)) f.segments.set(s, v);
      return;
    }
    case Kind::Gains: {
      auto e = lookup(f.path);
      if (e && e->value.IsSequence()) {
        std::vector<double> v;
        if (readNumbers(f.path, v)) f.numbers.set(s, v);
      } else {
        double v = f.number.get(s);
        if (readDouble(f.path, v, false)) {
          f.number.set(s, v);
          f.numbers.set(s, {});
        }
      }
      return;
    }
  }
}

void Loader::checkField(const schema::Field& f, const Scenario& s) {
  if (!f.check) return;
  if (f.kind == schema::Kind::Gains) {
    const double one = f.number.get(s);
    if (const std::string problem = f.check(one); !problem.empty()) valueError(f.path, problem, formatNumber(one));
    const std::vector<double> axes = f.numbers.get(s);
    for (std::size_t i = 0; i < axes.size(); ++i)
      if (const std::string p = f.check(axes[i]); !p.empty()) valueError(itemPath(f.path, i + 1), p, formatNumber(axes[i]));
  } else if (f.kind == schema::Kind::Number) {
    const double v = f.number.get(s);
    if (const std::string problem = f.check(v); !problem.empty()) valueError(f.path, problem, formatNumber(v));
  } else if (f.kind == schema::Kind::Integer) {
    const long long v = f.integer.get(s);
    if (const std::string problem = f.check(static_cast<double>(v)); !problem.empty())
      valueError(f.path, problem, std::to_string(v));
  }
}

Scenario Loader::readValues() {
  Scenario s;
  s.source_file = source_;
  if (!fileStem(source_).empty()) s.name = fileStem(source_);

  // Every declared key, in order, then every single-value check.
  bool nameRead = true;
  for (const schema::Field& f : schema::fields()) {
    if (f.resolve_absent && !has(f.path)) {
      if (auto n = f.resolve_absent(s)) s.notes.push_back(where(f.path, YAML::Mark::null_mark()) + *n);
      continue;
    }
    if (f.path == keys::name) {
      bool given = false;
      nameRead = readString(f.path, s.name, &given);
    } else {
      readField(f, s);
    }
  }
  if (nameRead) {  // given or the file's stem: it must name a folder
    const std::string problem = yaml::folderNameProblem(s.name);
    if (!problem.empty())
      valueError(keys::name,
                 problem + "; it names the run's output folder out/<name>" +
                     (has(keys::name) ? "" : " (the default is the file's stem: set `" + keys::name + ":`)"),
                 s.name);
  }
  for (const schema::Field& f : schema::fields()) checkField(f, s);
  // Two pairs of keys read together, reported with the single values
  // (they need nothing else to be valid).
  require(s.controller.tau_max_Nm > s.controller.tau_min_Nm, keys::controller::tau_max, s.controller.tau_max_Nm,
          "must be > " + keys::controller::tau_min);
  if (s.controller.rate_measurement == RateMeasurement::Differenced && !(s.controller.rate_hz > 0))
    valueError(keys::controller::rate_measurement,
               "`" + choiceName(rateMeasurements(), keys::controller::rate_measurement, RateMeasurement::Differenced) +
                   "` needs a sampled controller: set " + keys::controller::rate_hz + " > 0",
               choiceName(rateMeasurements(), keys::controller::rate_measurement, s.controller.rate_measurement));
  return s;
}


}  // namespace cddr::scenario
