// Strict loading of scenario files (see scenario.hpp and scenarios/README.md).
//
// Loading runs in phases:
//   0. parse the YAML text (a text that is not YAML, or holds several
//      documents, is rejected at once); apply the --set overrides to the tree;
//   1. structure: every map key known (with a suggestion when not), no
//      duplicates, sections are maps;
//   2. values: types, NaN/infinity, enum strings, ranges of single keys (read
//      from the tree as it is: the first of duplicate keys, unknown keys
//      skipped, a section that is not a map gives its defaults);
//   3. relations: anchors vs cables, anchor polygon convex and
//      counter-clockwise, min vs max tension, output grid vs duration,
//      trajectory and initial position inside the anchors' polygon.
// The override, structure and value errors are collected together and thrown
// as one ScenarioError (one per line), so a user fixes them in one round.
// Phase 3 runs only when there were none: its checks take every single value
// as valid (a polygon test on an anchor that is NaN would say nothing useful).
// Every message reads "<origin>:<line>: <key.path>: <problem> (found `<v>`)",
// or "--set <override>: ..." for a value that came from an override.
#include "scenario.hpp"

#include "path_files.hpp"

#include "scenario_schema.hpp"
#include "scenario_text.hpp"
#include "scenario_yaml.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <regex>
#include <sstream>
#include <utility>

namespace cddr::scenario {
namespace {

using namespace text;

constexpr double kPi = 3.14159265358979323846;
using schema::kMaxAccuracy;
using schema::kMaxCables;
/// The trajectory must keep this distance from every edge of the anchors'
/// polygon, as a fraction of the polygon's longest edge (1 mm for a 1 m frame).
constexpr double kMarginFraction = 1.0e-3;
constexpr std::size_t kMaxErrors = 25;
/// A file path in a message is shown whole (but printable) up to this length.
constexpr std::size_t kMaxShownPath = 4096;

// ------------------------------------------------------------------ schema

struct Key {
  std::string name;
  std::vector<Key> sub;  // empty: a value (leaf); otherwise a section (map)
  bool isSection() const { return !sub.empty(); }
  const Key* child(const std::string& n) const {
    for (const Key& k : sub)
      if (k.name == n) return &k;
    return nullptr;
  }
};

/// The tree of keys, built from the declared fields (scenario_schema.hpp).
const Key& schema() {
  static const Key root = [] {
    Key r;
    for (const schema::Field& f : schema::fields()) {
      Key* at = &r;
      std::size_t start = 0;
      while (true) {
        const std::size_t dot = f.path.find('.', start);
        const std::string part = f.path.substr(start, dot - start);
        Key* next = nullptr;
        for (Key& k : at->sub)
          if (k.name == part) next = &k;
        if (!next) {
          at->sub.push_back(Key{part, {}});
          next = &at->sub.back();
        }
        at = next;
        if (dot == std::string::npos) break;
        start = dot + 1;
      }
    }
    return r;
  }();
  return root;
}

std::string join(const std::string& parent, const std::string& name) {
  return parent.empty() ? name : parent + "." + name;
}

void allPaths(const Key& k, const std::string& prefix,
              std::vector<std::pair<std::string, std::string>>& out) {
  for (const Key& c : k.sub) {
    const std::string p = join(prefix, c.name);
    out.emplace_back(p, c.name);
    if (c.isSection()) allPaths(c, p, out);
  }
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

/// Edit distance counting insertions, deletions, substitutions and swaps of
/// adjacent letters (optimal string alignment).
std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev2(b.size() + 1), prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
        cur[j] = std::min(cur[j], prev2[j - 2] + 1);  // a transposition
    }
    prev2 = prev;
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string backticked(const std::vector<std::string>& items, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) s += (i + 1 == items.size() && std::string(sep) == ", ") ? " or " : sep;
    s += "`" + items[i] + "`";
  }
  return s;
}

std::string plainList(const std::vector<std::string>& items) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i];
  return s;
}

/// " (did you mean `x`?)" for an unknown `name` under section `parent`, or "".
std::string suggestKey(const Key& parent, const std::string& parentPath,
                       const std::string& name) {
  const std::string ln = lower(name);
  // 1. a sibling with a similar spelling
  std::size_t best = std::string::npos;
  std::vector<std::string> close;
  for (const Key& k : parent.sub) {
    const std::size_t d = editDistance(ln, lower(k.name));
    if (d < best) {
      best = d;
      close.clear();
    }
    if (d == best) close.push_back(join(parentPath, k.name));
  }
  const std::size_t threshold = ln.size() <= 3 ? 1 : std::max<std::size_t>(2, ln.size() / 3);
  if (best <= threshold && !close.empty())
    return " (did you mean " + backticked(close, ", ") + "?)";
  // 1b. a sibling with the same first word (sample_rate -> sample_hz)
  const std::string word = ln.substr(0, ln.find('_'));
  if (word.size() >= 4 && word.size() < ln.size()) {
    std::vector<std::string> same;
    for (const Key& k : parent.sub)
      if (lower(k.name).compare(0, word.size() + 1, word + "_") == 0)
        same.push_back(join(parentPath, k.name));
    if (!same.empty()) return " (did you mean " + backticked(same, ", ") + "?)";
  }
  // 2. the same (or nearly the same) name in another section
  std::vector<std::pair<std::string, std::string>> paths;
  allPaths(schema(), "", paths);
  std::vector<std::string> elsewhere;
  for (const auto& [path, leaf] : paths)
    if (editDistance(ln, lower(leaf)) <= (ln.size() > 4 ? 1u : 0u) && elsewhere.size() < 3)
      elsewhere.push_back(path);
  if (!elsewhere.empty()) return " (did you mean " + backticked(elsewhere, ", ") + "?)";
  return "";
}

std::vector<std::string> childNames(const Key& k) {
  std::vector<std::string> v;
  for (const Key& c : k.sub) v.push_back(c.name);
  return v;
}

// -------------------------------------------------------- text of values

/// The length (1 to 4) of the well-formed UTF-8 sequence that starts at
/// s[i], or 0 if the bytes there are not one: a lone continuation byte, a
/// truncated sequence, an overlong encoding, a surrogate (U+D800..U+DFFF) or
/// a code point above U+10FFFF (the table of well-formed sequences in the
/// Unicode standard, section 3.9).
std::size_t utf8Length(const std::string& s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned char lead = byte(i);
  if (lead < 0x80) return 1;
  std::size_t n = 0;
  unsigned char lo = 0x80, hi = 0xbf;  // the range of the second byte
  if (lead >= 0xc2 && lead <= 0xdf) n = 2;
  else if (lead == 0xe0) n = 3, lo = 0xa0;          // no overlong 3-byte forms
  else if (lead == 0xed) n = 3, hi = 0x9f;          // no surrogates
  else if (lead >= 0xe1 && lead <= 0xef) n = 3;
  else if (lead == 0xf0) n = 4, lo = 0x90;          // no overlong 4-byte forms
  else if (lead >= 0xf1 && lead <= 0xf3) n = 4;
  else if (lead == 0xf4) n = 4, hi = 0x8f;          // nothing above U+10FFFF
  else return 0;  // 0x80..0xc1 (continuation, overlong 2-byte lead), 0xf5..0xff
  if (i + n > s.size() || byte(i + 1) < lo || byte(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k)
    if (byte(i + k) < 0x80 || byte(i + k) > 0xbf) return 0;
  return n;
}

/// Whether s[i] starts a control character: C0 (below 0x20), DEL, or a C1
/// control U+0080..U+009F (the bytes 0xc2 0x80..0x9f).
bool isControlAt(const std::string& s, std::size_t i) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  if (byte(i) < 0x20 || byte(i) == 0x7f) return true;
  return byte(i) == 0xc2 && i + 1 < s.size() && byte(i + 1) >= 0x80 && byte(i + 1) <= 0x9f;
}

bool isUtf8(const std::string& s) {
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = utf8Length(s, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

/// s in double quotes with `"` and `\` escaped and every other byte as it
/// is, for messages (printable() then escapes what a message cannot show):
/// unlike quoted(), it keeps the bytes that are not UTF-8, where yaml-cpp's
/// emitter writes U+FFFD.
std::string quotedAsIs(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

/// Appends n as compact flow YAML to s, stopping once s is long enough to be
/// cut to 80 characters (aliases can make a tiny file an exponential tree).
void flowText(const YAML::Node& n, std::string& s, int depth) {
  if (s.size() > 100) return;
  if (depth > 50) {
    s += "...";
    return;
  }
  if (n.IsSequence() || n.IsMap()) {
    const bool seq = n.IsSequence();
    s += seq ? "[" : "{";
    bool first = true;
    for (auto it = n.begin(); it != n.end() && s.size() <= 100; ++it) {
      if (!first) s += ", ";
      first = false;
      if (seq) {
        flowText(*it, s, depth + 1);
      } else {
        flowText(it->first, s, depth + 1);
        s += ": ";
        flowText(it->second, s, depth + 1);
      }
    }
    s += seq ? "]" : "}";
    return;
  }
  if (!n.IsDefined() || n.IsNull()) {
    s += "~";
    return;
  }
  const std::string v = n.Scalar().substr(0, 100);
  if (!isUtf8(v)) {
    s += quotedAsIs(v);  // the emitter would replace the bytes
    return;
  }
  YAML::Emitter e;
  if (n.Tag() == "!") e << YAML::DoubleQuoted;
  e << YAML::Flow << v;
  s += e.c_str();
}

/// Text from the input as it may appear in a one-line message: valid UTF-8
/// with no control characters, at most `max` bytes (cut at a character, with
/// "..."). Control characters become \n, \t, \r or \xNN, and so does every
/// byte that is not part of well-formed UTF-8 (a binary file, a Latin-1
/// name), so a message never carries a raw invalid byte to the terminal.
std::string printable(const std::string& in, std::size_t max = 80) {
  auto hex = [](unsigned char c) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "\\x%02x", c);
    return std::string(buf);
  };
  std::string out;
  std::vector<std::size_t> ends;  // where each character of `out` ends
  for (std::size_t i = 0; i < in.size() && out.size() <= max;) {
    const unsigned char c = static_cast<unsigned char>(in[i]);
    const std::size_t n = utf8Length(in, i);
    if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c == '\r') out += "\\r";
    else if (n == 0 || isControlAt(in, i))
      for (std::size_t k = 0; k < std::max<std::size_t>(n, 1); ++k)
        out += hex(static_cast<unsigned char>(in[i + k]));
    else out.append(in, i, n);
    i += std::max<std::size_t>(n, 1);
    ends.push_back(out.size());
  }
  if (out.size() > max) {
    std::size_t keep = 0;
    for (std::size_t e : ends)
      if (e + 3 <= max) keep = e;
    out = out.substr(0, keep) + "...";
  }
  return out;
}

/// The value as written (scalars) or as compact flow YAML, one line, short.
std::string shownValue(const YAML::Node& n) {
  std::string s;
  if (!n.IsDefined() || n.IsNull()) {
    s = "null";
  } else if (n.IsScalar()) {
    s = n.Scalar();
    if (n.Tag() == "!" || s.size() > 200) s = quotedAsIs(s.substr(0, 200));
  } else {
    // Only as much as is shown: aliases can make a small file a huge tree.
    flowText(n, s, 0);
  }
  return printable(s);
}

bool isNumberText(const std::string& s) {
  bool digit = false;
  for (char c : s) {
    if (std::isdigit(static_cast<unsigned char>(c))) digit = true;
    else if (!(c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-')) return false;
  }
  return digit;
}

enum class NumStatus { kOk, kNotNumber, kRange };

/// A YAML scalar as a double: decimal or exponent notation, .inf, -.inf, .nan.
NumStatus scalarToDouble(const YAML::Node& n, double& out) {
  if (!n.IsScalar() || n.Tag() == "!") return NumStatus::kNotNumber;
  const std::string& t = n.Tag();
  if (t != "?" && t != "tag:yaml.org,2002:float" && t != "tag:yaml.org,2002:int")
    return NumStatus::kNotNumber;
  const std::string& s = n.Scalar();
  if (s == ".inf" || s == ".Inf" || s == ".INF" || s == "+.inf" || s == "+.Inf" || s == "+.INF") {
    out = std::numeric_limits<double>::infinity();
    return NumStatus::kOk;
  }
  if (s == "-.inf" || s == "-.Inf" || s == "-.INF") {
    out = -std::numeric_limits<double>::infinity();
    return NumStatus::kOk;
  }
  if (s == ".nan" || s == ".NaN" || s == ".NAN") {
    out = std::numeric_limits<double>::quiet_NaN();
    return NumStatus::kOk;
  }
  if (!isNumberText(s)) return NumStatus::kNotNumber;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (*b == '+') {
    ++b;
    if (b == e || *b == '+' || *b == '-') return NumStatus::kNotNumber;
  }
  double v = 0;
  auto r = std::from_chars(b, e, v);
  if (r.ec == std::errc::result_out_of_range) return NumStatus::kRange;
  if (r.ec != std::errc() || r.ptr != e) return NumStatus::kNotNumber;
  out = v;
  return NumStatus::kOk;
}


/// What kind of YAML value n is, for "expected X, found Y".
std::string kindOf(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "nothing (null)";
  if (n.IsMap()) return "a map";
  if (n.IsSequence()) return "a list of " + std::to_string(n.size());
  if (n.Tag() == "!") return "a quoted string";
  const std::string& s = n.Scalar();
  double ignored = 0;
  if (scalarToDouble(n, ignored) != NumStatus::kNotNumber || lower(s) == ".inf" ||
      lower(s) == "-.inf" || lower(s) == "+.inf" || lower(s) == ".nan")
    return "a number";
  if (lower(s) == "true" || lower(s) == "false") return "a boolean";
  return "a string";
}


/// Why yaml-cpp rejected a text, as one sentence.
std::string yamlProblem(const YAML::Exception& e) {
  if (dynamic_cast<const YAML::DeepRecursion*>(&e))
    return "the YAML nests too deeply (more than a few hundred levels of lists or maps)";
  return printable(e.msg, 200);
}

/// Counts the documents of a YAML text without building them, and stops at
/// the point where yaml-cpp 0.7 would loop forever: a stray `,` (or other
/// flow indicator) at the top level of a block document makes
/// Parser::HandleNextDocument return an empty document at the same position
/// without consuming anything, so YAML::LoadAll never ends (found by
/// tests/fuzz/fuzz_scenario, input `,`).
class DocumentCounter : public YAML::EventHandler {
 public:
  void OnDocumentStart(const YAML::Mark& mark) override {
    ++documents;
    stuck = documents > 1 && mark.pos == last.pos;
    last = mark;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { node(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                const std::string&) override {
    node(m);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    node(m);
  }
  void OnMapEnd() override {}
  void node(const YAML::Mark& m) {
    if (documents == 2 && second.line < 0) second = m;
  }
  int documents = 0;
  YAML::Mark second = YAML::Mark::null_mark();  // the second document's root
  bool stuck = false;
  YAML::Mark last = YAML::Mark::null_mark();
};

/// The outcome of reading a YAML text safely: the documents (at most 2, as
/// that is enough to say "more than one"), or the problem.
struct YamlText {
  std::vector<YAML::Node> docs;
  int documents = 0;      // counted, at most 3
  std::string problem;    // non-empty: rejected
  YAML::Mark mark = YAML::Mark::null_mark();
};

YamlText readYaml(const std::string& text) {
  YamlText out;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    DocumentCounter counter;
    while (counter.documents < 3 && parser.HandleNextDocument(counter)) {
      if (counter.stuck) {
        const std::size_t pos = static_cast<std::size_t>(std::max(0, counter.last.pos));
        const char c = pos < text.size() ? text[pos] : '?';
        out.problem = "unexpected `" + printable(std::string(1, c)) +
                      "` outside a [list] or {map} (quote the value if it is text)";
        out.mark = counter.last;
        return out;
      }
    }
    out.documents = counter.documents;
    if (out.documents <= 1) {
      YAML::Node n = YAML::Load(text);
      if (out.documents == 1) out.docs.push_back(n);
    } else {
      // the second document's position, for the message
      out.docs.resize(2);
      out.docs[1] = YAML::Node();
      out.mark = counter.second;
    }
  } catch (const YAML::Exception& e) {
    out.problem = yamlProblem(e);
    out.mark = e.mark;
  } catch (const std::exception& e) {  // e.g. std::bad_alloc from a huge text
    out.problem = std::string("cannot be read: ") + e.what();
  }
  return out;
}

/// The path of the i-th anchor (0-based index) in messages: anchors and
/// cables are numbered from 1 everywhere the user looks (the video, the
/// CSV's t1_N..., the summary's "cable 1"), so robot.anchors[1] is the first.
std::string anchorPath(std::size_t i) { return "robot.anchors[" + std::to_string(i + 1) + "]"; }

/// "anchor 1" for index 0, as anchorPath.
std::string anchorName(std::size_t i) { return "anchor " + std::to_string(i + 1); }

/// The longest name: a folder name has at most 255 bytes on the usual file
/// systems, and `cddr workspace` writes out/<name>_workspace.
constexpr std::size_t kMaxNameBytes = 255 - std::char_traits<char>::length("_workspace");

/// Why `name` cannot be the output folder out/<name> ("" if it can): it must
/// be one path component (no separator, not `.` or `..`), printable, not
/// read as a command-line option and short enough for a folder name.
std::string folderNameProblem(const std::string& name) {
  if (name.empty()) return "must not be empty";
  if (name == "." || name == "..") return "must not be `.` or `..`";
  if (name.find_first_of("/\\") != std::string::npos)
    return "must not contain a path separator (`/` or `\\`)";
  if (name[0] == '-')
    return "must not start with `-` (commands would read the folder's name as an option)";
  for (std::size_t i = 0; i < name.size(); ++i)
    if (isControlAt(name, i)) return "must not contain control characters";
  if (!isUtf8(name)) return "must be UTF-8 text (the bytes shown as \\xNN are not)";
  if (name.size() > kMaxNameBytes)
    return "must be at most " + std::to_string(kMaxNameBytes) + " bytes long (it has " +
           std::to_string(name.size()) + ")";
  return "";
}

std::string fileStem(const std::string& origin) {
  std::string stem = std::filesystem::path(origin).stem().string();
  return stem.empty() ? std::string("scenario") : stem;
}

std::vector<Vec2> toVec2(const std::vector<Point>& ps) {
  std::vector<Vec2> v;
  for (const Point& p : ps) v.emplace_back(p[0], p[1]);
  return v;
}
Point sub(const Point& a, const Point& b) { return {a[0] - b[0], a[1] - b[1]}; }
double norm(const Point& a) { return std::hypot(a[0], a[1]); }

/// A G-code path as the points it passes, in order: every segment's end and,
/// before it along an arc (which can bulge beyond its ends), 63 points.
std::vector<Point> gcodePoints(const std::vector<PathSegment>& segments) {
  std::vector<Point> along;
  for (const PathSegment& g : segments) {
    if (g.arc) {
      const Vec2 a = g.start_m - g.center_m, b = g.end_m - g.center_m;
      double sweep = std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b));
      if (g.ccw && sweep <= 0) sweep += 2 * M_PI;
      if (!g.ccw && sweep >= 0) sweep -= 2 * M_PI;
      for (int k = 1; k < 64; ++k) {
        const double phi = std::atan2(a.y(), a.x()) + sweep * k / 64.0;
        along.push_back({g.center_m.x() + a.norm() * std::cos(phi), g.center_m.y() + a.norm() * std::sin(phi)});
      }
    }
    along.push_back({g.end_m.x(), g.end_m.y()});
  }
  return along;
}

/// The reference path of a (valid) trajectory as a polyline, in metres: the
/// corners of `lines`, the points of `waypoints` and `file` (the splines
/// between them are not followed), a `circle` as the whole circle in 720
/// chords (within 1e-5 of its radius), a `lissajous` figure over its whole
/// time tau in [0, duration - ramp] in chords of at most 1/720 of a period,
/// a `gcode` program with its arcs in 64 chords. A file that cannot be read
/// gives no points (its error is reported where the file is checked).
std::vector<Point> pathPolyline(const TrajectoryConfig& t) {
  std::vector<Point> path;
  if (t.type == "hold") {
    path.push_back(t.center);
  } else if (t.type == "circle") {
    for (int k = 0; k <= 720; ++k) {
      const double phi = 2 * kPi * k / 720;
      path.push_back({t.center[0] + t.radius * std::cos(phi), t.center[1] + t.radius * std::sin(phi)});
    }
  } else if (t.type == "waypoints" || t.type == "lines") {
    path = t.points;
  } else if (t.type == "lissajous") {
    const double tau = std::max(t.duration - t.ramp, 0.0);
    const double f = std::max(t.frequency[0], t.frequency[1]);
    const int chords = static_cast<int>(std::clamp(std::ceil(720 * tau * f), 720.0, 200000.0));
    for (int k = 0; k <= chords; ++k) {
      const double s = tau * k / chords;
      path.push_back({t.center[0] + t.amplitude[0] * std::sin(2 * kPi * t.frequency[0] * s + t.phase_deg * kPi / 180),
                      t.center[1] + t.amplitude[1] * std::sin(2 * kPi * t.frequency[1] * s)});
    }
  } else if (t.type == "file" || t.type == "gcode") {
    try {
      if (t.type == "file") {
        for (const Vec2& p : readPathCsv(t.file).points_m) path.push_back({p.x(), p.y()});
      } else {
        const std::vector<PathSegment> segments = readGcode(t.file, Vec2(t.center[0], t.center[1]));
        if (!segments.empty()) path.push_back({segments.front().start_m.x(), segments.front().start_m.y()});
        for (const Point& p : gcodePoints(segments)) path.push_back(p);
      }
    } catch (const std::runtime_error&) {
      path.clear();
    }
  }
  return path;
}

/// The closest the point X + R(theta) b comes to C for theta in [lo, hi]
/// (rad), m: an arc of radius |b| about X (a point when b = 0).
double arcDistance(const Point& X, const Point& b, double lo, double hi, const Point& C) {
  const Point D = sub(C, X);
  const double rho = norm(b), d = norm(D);
  if (rho == 0 || d == 0) return std::abs(d - rho);
  // theta turns b towards D at theta* = angle(D) - angle(b) (mod 2 pi): the
  // closest point of the whole circle, | d - rho | away.
  double ahead = std::remainder(std::atan2(D[1], D[0]) - std::atan2(b[1], b[0]) - lo, 2 * kPi);
  if (ahead < 0) ahead += 2 * kPi;
  if (ahead <= hi - lo) return std::abs(d - rho);
  double best = std::numeric_limits<double>::infinity();
  for (const double theta : {lo, hi}) {
    const Point P{X[0] + std::cos(theta) * b[0] - std::sin(theta) * b[1],
                  X[1] + std::sin(theta) * b[0] + std::cos(theta) * b[1]};
    best = std::min(best, norm(sub(P, C)));
  }
  return best;
}

/// Why `key` (split at its dots into `parts`) is not a key path of the
/// schema, or "": the check of every `--set` path (and of a sweep's axes).
std::string keyPathProblem(const std::string& key, const std::vector<std::string>& parts) {
  for (const std::string& p : parts)
    if (p.empty()) return "malformed override: empty component in key path `" + printable(key) + "`";
  const Key* k = &schema();
  std::string path;
  for (const std::string& part : parts) {
    if (!k->isSection())
      return "`" + path + "` is a value, not a section, so `" + printable(key) + "` is not a key";
    const Key* c = k->child(part);
    const std::string next = join(path, part);
    if (!c) return "unknown key `" + printable(next) + "`" + suggestKey(*k, path, part);
    k = c;
    path = next;
  }
  return "";
}

// ------------------------------------------------------------------ loader

class Loader {
 public:
  explicit Loader(std::string origin)
      : source_(origin),
        origin_(origin.empty() ? std::string("<scenario text>") : printable(origin, kMaxShownPath)) {}

  /// The same checks on a tree already parsed (a piece of trajectory.segments
  /// with the robot of its scenario).
  Scenario runOn(const YAML::Node& root) {
    root_ = root;
    piece_ = true;
    checkStructure(root_, schema(), "");
    Scenario s = readValues();
    flush();
    checkRelations(s);
    flush();
    return s;
  }

  Scenario run(const std::string& text, const std::vector<std::string>& overrides) {
    parse(text);
    for (const std::string& o : overrides) applyOverride(o);
    if (root_.IsDefined() && !root_.IsNull() && !root_.IsMap())
      error("", root_.Mark(),
            "the top level must be a map of sections (" + plainList(childNames(schema())) + ")",
            shownValue(root_));
    checkStructure(root_, schema(), "");
    Scenario s = readValues();
    flush();  // every override, structure and value error, in one message
    checkRelations(s);
    flush();
    return s;
  }

 private:
  struct Entry {
    YAML::Node key;
    YAML::Node value;
  };

  // ---- messages

  std::optional<std::string> overrideFor(const std::string& path) const {
    std::string p = path;
    while (!p.empty()) {
      auto it = overridden_.find(p);
      if (it != overridden_.end()) return it->second;
      const std::size_t cut = p.find_last_of(".[");
      if (cut == std::string::npos) break;
      p = p.substr(0, cut);
    }
    return std::nullopt;
  }

  std::string where(const std::string& path, const YAML::Mark& mark) const {
    if (auto o = overrideFor(path)) return "--set " + printable(*o, 120) + ": ";
    if (mark.line >= 0) return origin_ + ":" + std::to_string(mark.line + 1) + ": ";
    return origin_ + ": ";
  }

  void error(const std::string& path, const YAML::Mark& mark, const std::string& problem,
             const std::string& found) {
    std::string m = where(path, mark);
    if (!path.empty()) m += printable(path, 120) + ": ";
    m += problem;
    if (!found.empty()) m += " (found `" + found + "`)";
    errors_.push_back(std::move(m));
  }

  /// An error about the value at `path`, wherever it came from (file, --set
  /// or the default `fallback` text).
  void valueError(const std::string& path, const std::string& problem,
                  const std::string& fallback) {
    if (auto e = lookup(path)) {
      error(path, e->key.Mark(), problem, shownValue(e->value));
    } else if (auto item = lookupItem(path)) {  // path[k]: the k-th element of a list
      error(path, item->Mark().line >= 0 ? item->Mark() : YAML::Mark::null_mark(), problem, shownValue(*item));
    } else {
      std::string m = where(path, YAML::Mark::null_mark()) + path + ": " + problem +
                      " (found `" + printable(fallback) + "`, the default)";
      errors_.push_back(std::move(m));
    }
  }

  void flush() {
    if (errors_.empty()) return;
    std::string all;
    const std::size_t n = std::min(errors_.size(), kMaxErrors);
    for (std::size_t i = 0; i < n; ++i) all += (i ? "\n" : "") + errors_[i];
    if (errors_.size() > n)
      all += "\n... and " + std::to_string(errors_.size() - n) + " more errors";
    throw ScenarioError(all);
  }

  // ---- phase 0: text and overrides

  void parse(const std::string& text) {
    const YamlText y = readYaml(text);
    if (!y.problem.empty()) {
      std::string m = origin_;
      if (y.mark.line >= 0)
        m += ":" + std::to_string(y.mark.line + 1) + ":" + std::to_string(y.mark.column + 1);
      throw ScenarioError(m + ": invalid YAML: " + y.problem);
    }
    if (y.documents > 1) {
      error("", y.mark,
            "the file holds " + std::string(y.documents > 2 ? "more than 2" : "2") +
                " YAML documents; a scenario is exactly one",
            "");
      flush();
    }
    if (y.docs.empty() || y.docs[0].IsNull())
      root_ = YAML::Node(YAML::NodeType::Map);
    else
      root_ = y.docs[0];
  }

  void applyOverride(const std::string& o) {
    auto bad = [&](const std::string& problem) {
      errors_.push_back("--set " + printable(o, 120) + ": " + problem);
    };
    const std::size_t eq = o.find('=');
    if (eq == std::string::npos) {
      bad("malformed override: expected `key.path=value` (e.g. `robot.mass=2`), found no `=`");
      return;
    }
    std::string key = o.substr(0, eq);
    const std::string text = o.substr(eq + 1);
    key.erase(0, key.find_first_not_of(" \t"));
    key.erase(key.find_last_not_of(" \t") + 1);
    if (key.empty()) {
      bad("malformed override: empty key path before `=` (expected `key.path=value`)");
      return;
    }
    std::vector<std::string> parts;
    {
      std::size_t start = 0;
      while (true) {
        const std::size_t dot = key.find('.', start);
        parts.push_back(key.substr(start, dot - start));
        if (dot == std::string::npos) break;
        start = dot + 1;
      }
    }
    if (const std::string problem = keyPathProblem(key, parts); !problem.empty()) {
      bad(problem);
      return;
    }
    const YamlText y = readYaml(text);
    const std::string shown = printable(text);
    if (!y.problem.empty()) {
      bad("the value `" + shown + "` is not valid YAML: " + y.problem);
      return;
    }
    if (y.documents > 1) {
      bad("the value `" + shown + "` holds several YAML documents; give one value");
      return;
    }
    YAML::Node value = y.docs.empty() ? YAML::Node(YAML::NodeType::Null) : y.docs[0];
    // graft it into the tree (sections are created as needed); a section of
    // the file that is not a map is left alone: phase 1 reports it
    if (!root_.IsMap()) return;
    YAML::Node cur;
    cur.reset(root_);
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
      YAML::Node next = cur[parts[i]];
      if (next.IsDefined() && !next.IsNull() && !next.IsMap()) return;
      cur.reset(next);
    }
    cur[parts.back()] = value;
    for (auto it = overridden_.begin(); it != overridden_.end();) {
      const std::string& p = it->first;
      const bool under = p == key || (p.size() > key.size() && p.compare(0, key.size(), key) == 0 &&
                                      (p[key.size()] == '.' || p[key.size()] == '['));
      it = under ? overridden_.erase(it) : std::next(it);
    }
    overridden_[key] = o;
  }

  // ---- phase 1: structure

  void checkStructure(const YAML::Node& node, const Key& spec, const std::string& path) {
    if (!node.IsDefined() || node.IsNull()) return;  // an empty section: all defaults
    if (!node.IsMap()) {
      if (!path.empty())
        error(path, node.Mark(),
              "expected a map (with keys " + plainList(childNames(spec)) + "), found " +
                  kindOf(node),
              shownValue(node));
      return;
    }
    std::map<std::string, int> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      const YAML::Node k = it->first;
      const YAML::Node v = it->second;
      if (!k.IsScalar()) {
        error(path, k.Mark(), "keys must be plain names, found " + kindOf(k), shownValue(k));
        continue;
      }
      const std::string name = k.Scalar();
      const std::string full = join(path, name);
      auto [pos, fresh] = seen.emplace(name, k.Mark().line);
      if (!fresh) {
        error(full, k.Mark(),
              "duplicate key" +
                  (pos->second >= 0 ? " (first given on line " + std::to_string(pos->second + 1) + ")"
                                    : std::string()),
              "");
        continue;
      }
      const Key* c = spec.child(name);
      if (!c) {
        std::string m = where(full, k.Mark()) + "unknown key `" + printable(full) + "`" +
                        suggestKey(spec, path, name) + "; the keys " +
                        (path.empty() ? std::string("at the top level") : "of `" + path + "`") +
                        " are " + plainList(childNames(spec));
        errors_.push_back(std::move(m));
        continue;
      }
      if (c->isSection()) checkStructure(v, *c, full);
    }
  }

  // ---- phase 2: values

  std::optional<Entry> lookup(const std::string& path) const {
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

  bool has(const std::string& path) const { return lookup(path).has_value(); }

  /// The element of "list.path[k]" (1-based), if the list and element exist.
  std::optional<YAML::Node> lookupItem(const std::string& path) const {
    const std::size_t open = path.rfind('[');
    if (open == std::string::npos || path.back() != ']') return std::nullopt;
    auto e = lookup(path.substr(0, open));
    if (!e || !e->value.IsSequence()) return std::nullopt;
    std::size_t k = 0;
    const auto r = std::from_chars(path.data() + open + 1, path.data() + path.size() - 1, k);
    if (r.ec != std::errc() || k < 1 || k > e->value.size()) return std::nullopt;
    return e->value[k - 1];
  }

  /// A number at `value` (the node of `path`, or an element of it). The
  /// error, if any, is reported at `path`.
  /// A coordinate of a point: `role` is "x" or "y" and `whole` the point's text.
  bool number(const std::string& path, const YAML::Node& value, const YAML::Mark& mark,
              bool allowInf, double& out, const std::string& role = "",
              const std::string& whole = "") {
    const std::string shown = whole.empty() ? shownValue(value) : whole;
    const std::string as = role.empty() ? "" : " as " + role;
    const std::string part = role.empty() ? "" : " (" + role + " = " + shownValue(value) + ")";
    double v = 0;
    switch (scalarToDouble(value, v)) {
      case NumStatus::kNotNumber:
        error(path, mark,
              "expected a number" + as + ", found " + kindOf(value) +
                  (role.empty() ? "" : " `" + shownValue(value) + "`"),
              shown);
        return false;
      case NumStatus::kRange:
        error(path, mark, "number out of the range of a double" + part, shown);
        return false;
      case NumStatus::kOk:
        break;
    }
    if (std::isnan(v)) {
      error(path, mark, "NaN is not allowed" + part, shown);
      return false;
    }
    if (std::isinf(v) && !allowInf) {
      error(path, mark, "must be finite" + part, shown);
      return false;
    }
    out = v;
    return true;
  }

  void readDouble(const std::string& path, double& out, bool allowInf = false) {
    if (auto e = lookup(path)) number(path, e->value, e->key.Mark(), allowInf, out);
  }

  void readInt(const std::string& path, int& out) {
    auto e = lookup(path);
    if (!e) return;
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
        error(path, e->key.Mark(), "integer out of range", shownValue(n));
        return;
      }
    }
    if (!ok) {
      error(path, e->key.Mark(), "expected an integer, found " + kindOf(n), shownValue(n));
      return;
    }
    out = static_cast<int>(v);
  }

  void readBool(const std::string& path, bool& out) {
    auto e = lookup(path);
    if (!e) return;
    const YAML::Node& n = e->value;
    if (n.IsScalar() && n.Tag() != "!") {
      const std::string& s = n.Scalar();
      if (s == "true" || s == "True" || s == "TRUE") {
        out = true;
        return;
      }
      if (s == "false" || s == "False" || s == "FALSE") {
        out = false;
        return;
      }
    }
    error(path, e->key.Mark(), "expected `true` or `false`, found " + kindOf(n), shownValue(n));
  }

  /// False when the key is given but is not a string (the error is reported).
  bool readString(const std::string& path, std::string& out) {
    auto e = lookup(path);
    if (!e) return true;
    if (!e->value.IsScalar()) {
      error(path, e->key.Mark(), "expected a string, found " + kindOf(e->value), shownValue(e->value));
      return false;
    }
    // toYaml could not write other bytes back (yaml-cpp's emitter replaces
    // them), and the name becomes a folder and a JSON string
    if (!isUtf8(e->value.Scalar())) {
      error(path, e->key.Mark(),
            "must be UTF-8 text (the bytes shown as \\xNN are not)", shownValue(e->value));
      return false;
    }
    out = e->value.Scalar();
    return true;
  }

  void readEnum(const std::string& path, std::string& out, const std::vector<std::string>& allowed) {
    auto e = lookup(path);
    if (!e) return;
    enumValue(path, e->value, e->key.Mark(), allowed, out);
  }

  /// A choice key that also takes a list of names, one per anchor (`list`;
  /// one name goes to `out` and empties `list`).
  void readEnums(const std::string& path, std::string& out, std::vector<std::string>& list,
                 const std::vector<std::string>& allowed) {
    auto e = lookup(path);
    if (!e) return;
    const YAML::Node& n = e->value;
    if (!n.IsSequence()) {
      list.clear();
      enumValue(path, n, e->key.Mark(), allowed, out);
      return;
    }
    if (n.size() == 0) {
      error(path, e->key.Mark(), "an empty list: give one name for every anchor, or a list with one per anchor",
            shownValue(n));
      return;
    }
    std::vector<std::string> names;
    bool ok = true;
    for (std::size_t i = 0; i < n.size(); ++i) {
      std::string name;
      const YAML::Mark m = n[i].Mark().line >= 0 ? n[i].Mark() : e->key.Mark();
      ok = enumValue(path + "[" + std::to_string(i + 1) + "]", n[i], m, allowed, name) && ok;
      names.push_back(name);
    }
    if (ok) list = names;
  }

  /// One name of `allowed` at `n`, or the error (with a suggestion).
  bool enumValue(const std::string& path, const YAML::Node& n, const YAML::Mark& mark,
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
        const std::size_t d = editDistance(lower(s), a);
        if (d < best) best = d, cand = a;
      }
      if (best <= std::max<std::size_t>(2, s.size() / 3)) hint = " (did you mean `" + cand + "`?)";
    }
    error(path, mark,
          (n.IsScalar() ? std::string("unknown value") : "expected one of the names, found " + kindOf(n)) +
              "; allowed: " + plainList(allowed) + hint,
          shownValue(n));
    return false;
  }

  bool point(const std::string& path, const YAML::Node& n, const YAML::Mark& mark, Point& out) {
    if (!n.IsSequence() || n.size() != 2) {
      error(path, mark, "expected a point [x, y] (a list of 2 numbers), found " + kindOf(n),
            shownValue(n));
      return false;
    }
    Point p{};
    for (std::size_t i = 0; i < 2; ++i)
      if (!number(path, n[i], mark, false, p[i], i == 0 ? "x" : "y", shownValue(n))) return false;
    out = p;
    return true;
  }

  /// A point, or (when allowNull) null meaning NaN (the documented default).
  void readPoint(const std::string& path, Point& out, bool allowNull = false) {
    auto e = lookup(path);
    if (!e) return;
    if (allowNull && e->value.IsNull()) {
      out = {std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
      return;
    }
    point(path, e->value, e->key.Mark(), out);
  }

  /// robot.anchors: a list of points, or null (= regular polygon).
  /// A list of points [[x, y], ...] of at least minItems (null: none). The
  /// items are named path[i], 1-based (robot.anchors[2]).
  void readPoints(const std::string& path, std::vector<Point>& out, int minItems) {
    auto e = lookup(path);
    if (!e || e->value.IsNull()) return;
    const YAML::Node& n = e->value;
    const bool anchors = path == "robot.anchors";
    if (!n.IsSequence()) {
      error(path, e->key.Mark(),
            std::string("expected a list of points [[x, y], ...] (or null") +
                (anchors ? " for the regular polygon" : "") + "), found " + kindOf(n),
            shownValue(n));
      return;
    }
    std::vector<Point> ps;
    bool ok = true;
    for (std::size_t i = 0; i < n.size(); ++i) {
      Point p{};
      const YAML::Mark m = n[i].Mark().line >= 0 ? n[i].Mark() : e->key.Mark();
      if (point(path + "[" + std::to_string(i + 1) + "]", n[i], m, p)) ps.push_back(p);
      else ok = false;
    }
    if (!ok) return;
    if (ps.size() < static_cast<std::size_t>(minItems)) {
      error(path, e->key.Mark(),
            "at least " + std::to_string(minItems) + (anchors ? " anchors are needed (a planar robot needs n >= 3 cables)"
                                                              : " points are needed") +
                "; the list has " + std::to_string(ps.size()),
            shownValue(n));
      return;
    }
    if (ps.size() > static_cast<std::size_t>(kMaxCables) && anchors) {
      error(path, e->key.Mark(), "at most " + std::to_string(kMaxCables) + " anchors", "");
      return;
    }
    out = ps;
  }

  /// A list of finite numbers [a, b, ...] (null: none); items named path[i].
  void readNumbers(const std::string& path, std::vector<double>& out) {
    auto e = lookup(path);
    if (!e || e->value.IsNull()) return;
    const YAML::Node& n = e->value;
    if (!n.IsSequence()) {
      error(path, e->key.Mark(), "expected a list of numbers [a, b, ...] (or null), found " + kindOf(n), shownValue(n));
      return;
    }
    std::vector<double> vs;
    bool ok = true;
    for (std::size_t i = 0; i < n.size(); ++i) {
      double v = 0;
      const YAML::Mark m = n[i].Mark().line >= 0 ? n[i].Mark() : e->key.Mark();
      if (number(path + "[" + std::to_string(i + 1) + "]", n[i], m, false, v)) vs.push_back(v);
      else ok = false;
    }
    if (ok) out = vs;
  }

  /// trajectory.segments: each element is loaded as the trajectory of a
  /// scenario with this scenario's robot (a second Loader over the same
  /// nodes, so lines stay the file's), and its messages name the piece,
  /// trajectory.segments[k].
  void readSegments(const std::string& path, std::vector<TrajectoryConfig>& out) {
    auto e = lookup(path);
    if (!e || e->value.IsNull()) return;
    const YAML::Node& n = e->value;
    if (!n.IsSequence()) {
      error(path, e->key.Mark(), "expected a list of trajectory maps [{type: ..., ...}, ...], found " + kindOf(n),
            shownValue(n));
      return;
    }
    if (n.size() == 0) {
      error(path, e->key.Mark(), "a sequence needs at least one piece", shownValue(n));
      return;
    }
    std::vector<TrajectoryConfig> pieces;
    bool ok = true;
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string piece = path + "[" + std::to_string(i + 1) + "]";
      const YAML::Node item = n[i];
      if (item.IsMap() && item["orientation"]) {
        error(piece + ".orientation", item["orientation"].Mark(),
              "a piece of a sequence has no orientation of its own: give trajectory.orientation once, for the "
              "whole sequence",
              shownValue(item["orientation"]));
        ok = false;
        continue;
      }
      if (item.IsMap() && item["type"] && item["type"].IsScalar() && item["type"].Scalar() == "sequence") {
        error(piece + ".type", item["type"].Mark(), "a piece of a sequence cannot be a sequence itself", "sequence");
        ok = false;
        continue;
      }
      YAML::Node tree(YAML::NodeType::Map);
      if (auto r = lookup("robot")) tree["robot"] = r->value;
      tree["trajectory"] = item;
      try {
        pieces.push_back(Loader(source_).runOn(tree).trajectory);
      } catch (const ScenarioError& err) {
        ok = false;
        std::istringstream lines(err.what());
        for (std::string line; std::getline(lines, line);) {
          // Name the piece's keys (trajectory.x -> trajectory.segments[k].x).
          static const std::regex key("\\btrajectory(?=[.:])");
          line = std::regex_replace(line, key, piece);
          errors_.push_back(line);
        }
      }
    }
    if (ok) out = pieces;
  }

  void require(bool ok, const std::string& path, double v, const std::string& problem) {
    if (!ok) valueError(path, problem, formatNumber(v));
  }
  void positive(const std::string& path, double v) { require(v > 0, path, v, "must be > 0"); }
  void nonNegative(const std::string& path, double v) { require(v >= 0, path, v, "must be >= 0"); }

  /// Reads the value of one declared field into `s`, reporting what is wrong.
  void readField(const schema::Field& f, Scenario& s) {
    using schema::Kind;
    switch (f.kind) {
      case Kind::Text:
        readString(f.path, f.text(s));
        return;
      case Kind::Choice:
        if (f.texts) readEnums(f.path, f.text(s), f.texts(s), f.choices);
        else readEnum(f.path, f.text(s), f.choices);
        return;
      case Kind::Number: readDouble(f.path, f.number(s), f.allow_infinity); return;
      case Kind::Integer: readInt(f.path, f.integer(s)); return;
      case Kind::Bool: readBool(f.path, f.boolean(s)); return;
      case Kind::Point: readPoint(f.path, f.point(s)); return;
      case Kind::OptionalPoint: readPoint(f.path, f.point(s), /*allowNull=*/true); return;
      case Kind::Points: readPoints(f.path, f.points(s), f.min_items); return;
      case Kind::Numbers: readNumbers(f.path, f.numbers(s)); return;
      case Kind::Segments: readSegments(f.path, f.segments(s)); return;
      case Kind::Gains: {
        auto e = lookup(f.path);
        if (e && e->value.IsSequence()) readNumbers(f.path, f.numbers(s));
        else readDouble(f.path, f.number(s), false);
        return;
      }
    }
  }

  /// The declared single-value check of a field, on the value read (or its
  /// default, which must pass too).
  void checkField(const schema::Field& f, Scenario& s) {
    if (!f.check) return;
    if (f.kind == schema::Kind::Gains) {
      const std::string problem = f.check(f.number(s));
      if (!problem.empty()) valueError(f.path, problem, formatNumber(f.number(s)));
      const std::vector<double>& axes = f.numbers(s);
      for (std::size_t i = 0; i < axes.size(); ++i)
        if (const std::string p = f.check(axes[i]); !p.empty())
          valueError(f.path + "[" + std::to_string(i + 1) + "]", p, formatNumber(axes[i]));
    } else if (f.kind == schema::Kind::Number) {
      const std::string problem = f.check(f.number(s));
      if (!problem.empty()) valueError(f.path, problem, formatNumber(f.number(s)));
    } else if (f.kind == schema::Kind::Integer) {
      const std::string problem = f.check(f.integer(s));
      if (!problem.empty()) valueError(f.path, problem, std::to_string(f.integer(s)));
    }
  }

  Scenario readValues() {
    Scenario s;
    s.source_file = source_;
    if (!fileStem(source_).empty()) s.name = fileStem(source_);

    // Every declared key, in order, then every single-value check.
    bool nameRead = true;
    for (const schema::Field& f : schema::fields()) {
      if (f.resolve_absent && !has(f.path)) {
        if (auto note = f.resolve_absent(s)) s.notes.push_back(where(f.path, YAML::Mark::null_mark()) + *note);
        continue;
      }
      if (f.path == "name") nameRead = readString(f.path, s.name);
      else readField(f, s);
    }
    if (nameRead) {  // given or the file's stem: it must name a folder
      const std::string problem = folderNameProblem(s.name);
      if (!problem.empty())
        valueError("name",
                   problem + "; it names the run's output folder out/<name>" +
                       (has("name") ? "" : " (the default is the file's stem: set `name:`)"),
                   s.name);
    }
    for (const schema::Field& f : schema::fields()) checkField(f, s);
    // Two pairs of keys read together, reported with the single values
    // (they need nothing else to be valid).
    require(s.controller.tau_max > s.controller.tau_min, "controller.tau_max", s.controller.tau_max,
            "must be > controller.tau_min");
    if (s.controller.rate_measurement == "differenced" && !(s.controller.rate_hz > 0))
      valueError("controller.rate_measurement", "`differenced` needs a sampled controller: set controller.rate_hz > 0",
                 s.controller.rate_measurement);
    return s;
  }

  // ---- phase 3: relations between keys

  YAML::Mark markOf(const std::string& path) const {
    auto e = lookup(path);
    return e ? e->key.Mark() : YAML::Mark::null_mark();
  }

  YAML::Mark anchorMark(std::size_t i) const {
    auto e = lookup("robot.anchors");
    if (!e) return YAML::Mark::null_mark();
    if (e->value.IsSequence() && i < e->value.size() && e->value[i].Mark().line >= 0)
      return e->value[i].Mark();
    return e->key.Mark();
  }

  std::string anchorsFound(const std::vector<Point>& A) const {
    auto e = lookup("robot.anchors");
    return e ? shownValue(e->value) : formatPoints(A);
  }

  void anchorError(std::size_t i, const std::string& problem, const Point& p) {
    const std::string path = anchorPath(i);
    auto e = lookup("robot.anchors");
    const bool written = e && e->value.IsSequence() && i < e->value.size();
    error(path, anchorMark(i), problem, written ? shownValue(e->value[i]) : formatPoint(p));
  }

  /// The explicit anchors must be a convex polygon listed counter-clockwise.
  /// The explicit anchors must be a convex polygon listed counter-clockwise
  /// (the plugin's checkConvexPolygon decides; this says it in the file's terms).
  bool checkAnchorPolygon(const std::vector<Point>& A) {
    using Problem = PolygonCheck::Problem;
    const PolygonCheck c = checkConvexPolygon(toVec2(A));
    switch (c.problem) {
      case Problem::None: return true;
      case Problem::Coincident:
        anchorError(c.vertex, "coincides with " + anchorPath(c.other) + " " + shortPoint(A[c.other]) +
                                  "; the anchors must be distinct",
                    A[c.vertex]);
        return false;
      case Problem::Collinear:
        error("robot.anchors", markOf("robot.anchors"), "the anchors are collinear (their polygon has no area)",
              anchorsFound(A));
        return false;
      case Problem::Clockwise:
        error("robot.anchors", markOf("robot.anchors"),
              "the anchors are listed clockwise; list them counter-clockwise (reverse the list)", anchorsFound(A));
        return false;
      case Problem::NotConvex:
        anchorError(c.vertex,
                    "the anchors do not form a convex polygon listed counter-clockwise: the "
                    "boundary turns clockwise at this anchor" +
                        std::string(c.clockwise_overall ? " (the list looks clockwise overall)" : "") +
                        "; list the vertices of a convex polygon counter-clockwise",
                    A[c.vertex]);
        return false;
      case Problem::SelfIntersecting:
        error("robot.anchors", markOf("robot.anchors"),
              "the anchor polygon winds " + std::to_string(c.windings) +
                  " times around (it intersects itself); list the anchors once around, "
                  "counter-clockwise",
              anchorsFound(A));
        return false;
    }
    return false;
  }

  /// Smallest distance from p to the edge lines of the CCW convex polygon A
  /// (positive inside), and the edge's first vertex (the plugin's insideDistance).
  static std::pair<double, std::size_t> insideDistanceOf(const std::vector<Point>& A, const Point& p) {
    int edge = 0;
    const double d = insideDistance(toVec2(A), Vec2(p[0], p[1]), &edge);
    return {d, static_cast<std::size_t>(edge)};
  }

  void checkRelations(Scenario& s) {
    RobotConfig& r = s.robot;
    const std::string polygon =
        r.anchors.empty() ? "the regular " + std::to_string(r.cables) + "-gon of side " +
                                shortNumber(r.side) + " m (robot.cables, robot.side)"
                          : "the polygon of robot.anchors";
    if (!r.anchors.empty()) {
      if (has("robot.cables") && static_cast<std::size_t>(r.cables) != r.anchors.size())
        valueError("robot.cables",
                   "disagrees with robot.anchors, which lists " + std::to_string(r.anchors.size()) +
                       " anchors (drop robot.cables or make them agree)",
                   std::to_string(r.cables));
      r.cables = static_cast<int>(r.anchors.size());
      if (!checkAnchorPolygon(r.anchors)) return;
    }

    const AllocatorConfig& a = s.allocator;
    if (!(a.max_tension > a.min_tension)) {
      const std::string both = " (min " + shortNumber(a.min_tension) + " N, max " +
                               shortNumber(a.max_tension) + " N)";
      if (has("allocator.max_tension") || !has("allocator.min_tension"))
        valueError("allocator.max_tension",
                   "must be greater than allocator.min_tension" + both,
                   formatNumber(a.max_tension));
      else
        valueError("allocator.min_tension", "must be less than allocator.max_tension" + both,
                   formatNumber(a.min_tension));
    }

    // The plants sample at t_k = k / sample_hz for k = 0 .. floor(duration *
    // sample_hz + 1e-9) (and always at t = duration): the grid needs t_1.
    const double hz = s.output.sample_hz, duration = s.simulation.duration;
    if (hz * duration + 1e-9 < 1.0)
      valueError("output.sample_hz",
                 "must be >= " + shortNumber(1.0 / duration) + " Hz (1 / simulation.duration, " +
                     shortNumber(duration) + " s) so that the output grid k / sample_hz holds at "
                     "least 2 samples within the run",
                 formatNumber(hz));

    const std::vector<Point> A = anchorPositions(r);
    double longest = 0;
    for (std::size_t i = 0; i < A.size(); ++i)
      longest = std::max(longest, norm(sub(A[(i + 1) % A.size()], A[i])));
    const double margin = kMarginFraction * longest;
    auto edgeName = [&](std::size_t i) {
      const std::size_t j = (i + 1) % A.size();
      return "the edge from " + anchorName(i) + " " + shortPoint(A[i]) + " to " + anchorName(j) +
             " " + shortPoint(A[j]);
    };
    auto pointInside = [&](const std::string& path, const Point& p, const std::string& what) {
      const auto [d, edge] = insideDistanceOf(A, p);
      if (d >= margin) return true;
      std::ostringstream m;
      m << what << " " << shortPoint(p) << " must lie strictly inside " << polygon
        << ", at least the margin " << shortNumber(margin) << " m from every edge; it is "
        << (d < 0 ? "outside, " : "") << shortNumber(std::fabs(d)) << " m "
        << (d < 0 ? "beyond " : "from ") << edgeName(edge);
      valueError(path, m.str(), shortPoint(p));
      return false;
    };

    const TrajectoryConfig& t = s.trajectory;
    if (t.type == "sequence") {
      // Each piece was checked as it was read (readSegments).
      if (t.segments.empty())
        valueError("trajectory.segments", "a `sequence` trajectory needs a list of at least one piece", "~");
    } else if (t.type == "waypoints" || t.type == "lines") {
      if (t.points.size() < 2)
        valueError("trajectory.points", "a `" + t.type + "` trajectory needs a list of at least 2 points", "~");
      for (std::size_t i = 0; i < t.points.size(); ++i) {
        const std::string item = "trajectory.points[" + std::to_string(i + 1) + "]";
        pointInside(item, t.points[i], "point " + std::to_string(i + 1));
        if (t.type == "lines" && i > 0 && t.points[i] == t.points[i - 1])
          valueError("trajectory.points", item + " " + shortPoint(t.points[i]) + " repeats the point before it",
                     shortPoint(t.points[i]));
      }
      if (t.type == "waypoints" && !t.times.empty()) {
        if (t.times.size() != t.points.size())
          valueError("trajectory.times",
                     "needs one time per point: " + std::to_string(t.points.size()) + " points, " +
                         std::to_string(t.times.size()) + " times",
                     "");
        else if (t.times[0] != 0.0)
          valueError("trajectory.times", "the first time must be 0 (the start), not " + shortNumber(t.times[0]) + " s",
                     "");
        for (std::size_t i = 1; i < t.times.size(); ++i)
          if (!(t.times[i] > t.times[i - 1])) {
            valueError("trajectory.times",
                       "must be strictly increasing: times[" + std::to_string(i + 1) + "] = " +
                           shortNumber(t.times[i]) + " s is not after times[" + std::to_string(i) +
                           "] = " + shortNumber(t.times[i - 1]) + " s",
                       "");
            break;
          }
      }
      if (t.type == "lines" && t.blend_radius > 0 && t.speed_profile != "trapezoidal")
        valueError("trajectory.blend_radius",
                   "needs trajectory.speed_profile: trapezoidal (a circular blend entered at speed steps the "
                   "acceleration, which the jerk limit of s_curve forbids); use 0 to stop at every corner",
                   formatNumber(t.blend_radius));
    } else if (t.type == "file" || t.type == "gcode") {
      TrajectoryConfig& tc = s.trajectory;
      if (tc.file.empty()) {
        valueError("trajectory.file", "a `" + t.type + "` trajectory needs the path of its file", "\"\"");
      } else {
        // Relative to the scenario file's folder; absolute from here on, so
        // that the resolved scenario (written elsewhere) still finds it.
        std::filesystem::path file(tc.file);
        if (file.is_relative() && !s.source_file.empty())
          file = std::filesystem::path(s.source_file).parent_path() / file;
        std::error_code ec;
        const auto absolute = std::filesystem::absolute(file, ec);
        if (!ec) tc.file = absolute.lexically_normal().string();
        try {
          std::vector<Point> along;  // points of the path to check against the frame
          if (t.type == "file") {
            for (const Vec2& p : readPathCsv(tc.file).points_m) along.push_back({p.x(), p.y()});
          } else {
            along = gcodePoints(readGcode(tc.file, Vec2(t.center[0], t.center[1])));
          }
          for (const Point& p : along)
            if (!pointInside("trajectory.file", p, "a point of the path " + shortPoint(p))) break;
        } catch (const std::runtime_error& e) {
          valueError("trajectory.file", e.what(), text::quoted(tc.file));
        }
      }
    } else if (t.type == "lissajous") {
      if (!(t.amplitude[0] >= 0 && t.amplitude[1] >= 0))
        valueError("trajectory.amplitude", "must be >= 0 in x and y", shortPoint(t.amplitude));
      if (!(t.frequency[0] > 0 && t.frequency[1] > 0))
        valueError("trajectory.frequency", "must be > 0 Hz in x and y", shortPoint(t.frequency));
      if (!(t.duration >= 2 * t.ramp))
        valueError("trajectory.duration",
                   "must be at least twice trajectory.ramp = " + shortNumber(t.ramp) +
                       " s (the figure ramps in and out)",
                   formatNumber(t.duration));
      // The figure lies in the box centre +- amplitude: its corners inside
      // the (convex) polygon keep the whole figure inside.
      // One message for the first corner outside.
      if (pointInside("trajectory.center", t.center, "the figure's centre")) {
        bool inside = true;
        for (int sx : {-1, 1})
          for (int sy : {-1, 1})
            if (inside)
              inside = pointInside("trajectory.amplitude",
                                   Point{t.center[0] + sx * t.amplitude[0], t.center[1] + sy * t.amplitude[1]},
                                   "the corner of the figure's box");
      }
    } else if (t.type == "hold") {
      pointInside("trajectory.center", t.center, "the held point");
    } else if (pointInside("trajectory.center", t.center, "the circle's centre")) {
      const auto [d, edge] = insideDistanceOf(A, t.center);
      if (d - t.radius < margin) {
        std::ostringstream m;
        m << "the circle (centre " << shortPoint(t.center) << ", radius " << shortNumber(t.radius)
          << " m) must lie strictly inside " << polygon << ", at least the margin "
          << shortNumber(margin) << " m from every edge; the centre is " << shortNumber(d)
          << " m from " << edgeName(edge) << ", so the radius must be <= "
          << shortNumber(d - margin) << " m";
        valueError("trajectory.radius", m.str(), shortNumber(t.radius));
      }
    }
    if (!std::isnan(r.initial_position[0]) && !std::isnan(r.initial_position[1]))
      pointInside("robot.initial_position", r.initial_position, "the initial position");
    checkPlatform(s, A, pointInside);
    checkPulleyExits(s, A);
  }

  /// The platform's keys against each other, the anchors and the controller.
  template <class PointInside>
  void checkPlatform(Scenario& s, const std::vector<Point>& A, PointInside& pointInside) {
    // A piece of a sequence is read with the robot alone (no controller, no
    // orientation): the platform is its whole scenario's to check.
    if (piece_) return;
    const PlatformConfig& pf = s.robot.platform;
    const OrientationConfig& o = s.trajectory.orientation;
    const bool platform = !pf.attachments.empty();
    if (!platform) {
      // (The resolved scenario writes these keys for every robot: only
      // values other than the defaults are a platform's.)
      if (pf.inertia != PlatformConfig{}.inertia)
        valueError("robot.platform.inertia", "is a platform's: give robot.platform.attachments too (or drop it)",
                   formatNumber(pf.inertia));
      const OrientationConfig none;
      if (o.profile != none.profile)
        valueError("trajectory.orientation.profile",
                   "orients a platform: the point mass has no orientation (give robot.platform)", o.profile);
      if (o.theta0_deg != none.theta0_deg)
        valueError("trajectory.orientation.theta0_deg",
                   "orients a platform: the point mass has no orientation (give robot.platform)",
                   formatNumber(o.theta0_deg));
      if (o.amplitude_deg != none.amplitude_deg)
        valueError("trajectory.orientation.amplitude_deg",
                   "orients a platform: the point mass has no orientation (give robot.platform)",
                   formatNumber(o.amplitude_deg));
      for (const auto& [key, axes] : {std::pair{"controller.kp", &s.controller.kp_axes},
                                      std::pair{"controller.kd", &s.controller.kd_axes}})
        if (!axes->empty() && axes->size() != 2)
          valueError(key,
                     "needs one gain per axis of the point mass, [x, y] (" + std::to_string(axes->size()) +
                         " given; [x, y, theta] is a platform's)",
                     "");
      return;
    }
    if (pf.attachments.size() != A.size())
      valueError("robot.platform.attachments",
                 "needs one attachment per cable: " + std::to_string(A.size()) + " anchors, " +
                     std::to_string(pf.attachments.size()) + " attachments",
                 "");
    if (!(pf.inertia > 0))
      valueError("robot.platform.inertia", "must be > 0 for a platform (kg m², about its centre of mass)",
                 formatNumber(pf.inertia));
    for (std::size_t i = 0; i < pf.attachments.size(); ++i)
      pointInside("robot.platform.attachments[" + std::to_string(i + 1) + "]", pf.attachments[i],
                  "attachment " + std::to_string(i + 1) + " at q = 0");
    for (const auto& [key, axes] : {std::pair{"controller.kp", &s.controller.kp_axes},
                                    std::pair{"controller.kd", &s.controller.kd_axes}})
      if (axes->size() != 3)
        valueError(key,
                   "a platform needs one gain per axis, [x, y, theta] (the theta gain has other units: N m/rad, "
                   "N m s/rad)",
                   axes->empty() ? formatNumber(key == std::string("controller.kp") ? s.controller.kp
                                                                                     : s.controller.kd)
                                 : std::to_string(axes->size()) + " gains");
    bool momentless = true;
    for (const Point& b : pf.attachments) momentless = momentless && b[0] == 0 && b[1] == 0;
    if (momentless)
      s.notes.push_back(where("robot.platform.attachments", YAML::Mark::null_mark()) +
                        "every attachment is at the centre of mass: the cables exert no moment, so theta is "
                        "neither controlled nor observed (it keeps its start value); this platform moves as a "
                        "point mass");
    if (A.size() == 3)
      s.notes.push_back(where("robot.platform.attachments", YAML::Mark::null_mark()) +
                        "a platform on 3 cables is only just constrained: its 3 tensions are fixed by the wrench "
                        "(no redundancy), so they cannot all stay positive everywhere; expect allocation failures "
                        "and slack where the wrench leaves the cone of the cables (4 or more cables give room)");
  }

  /// robot.pulley.exit and wrap against the anchors, the platform and the
  /// reference path. A tangent exit's cable leaves the drum of radius r
  /// centred on its anchor: its attachment must stay outside that drum
  /// (there is no tangent from inside it), and the drums must not overlap.
  void checkPulleyExits(Scenario& s, const std::vector<Point>& A) {
    if (piece_) return;  // the robot and the whole path are the sequence's scenario's to check
    const PulleyConfig& pc = s.robot.pulley;
    if (!pc.wraps.empty() && pc.wraps.size() != A.size())
      valueError("robot.pulley.wrap",
                 "as a list needs one wrap per anchor: " + std::to_string(A.size()) + " anchors, " +
                     std::to_string(pc.wraps.size()) + " wraps (or give one name for every pulley)",
                 "");
    if (pc.exit != choiceName(pulleyExits(), "robot.pulley.exit", Exit::Tangent)) {
      // (The resolved scenario writes the key for every robot: only a value
      // other than the default is a tangent exit's.)
      if (pc.wrap != PulleyConfig{}.wrap || !pc.wraps.empty())
        s.notes.push_back(where("robot.pulley.wrap", markOf("robot.pulley.wrap")) +
                          "robot.pulley.wrap: not used, the cables leave their pulleys at the centre "
                          "(robot.pulley.exit: " + pc.exit + ")");
      return;
    }
    const double r = pc.radius;
    if (!(r > 0)) return;  // reported with the value
    const std::string drum = " (robot.pulley.exit: tangent, drums of radius " + shortNumber(r) + " m centred on the anchors)";
    for (std::size_t i = 0; i < A.size(); ++i)
      for (std::size_t j = i + 1; j < A.size(); ++j)
        if (const double d = norm(sub(A[i], A[j])); !(d > 2 * r)) {
          valueError("robot.pulley.radius",
                     "the drums of " + anchorName(i) + " " + shortPoint(A[i]) + " and " + anchorName(j) + " " +
                         shortPoint(A[j]) + " overlap: their centres are " + shortNumber(d) +
                         " m apart, so the radius must be < " + shortNumber(d / 2) + " m" + drum,
                     formatNumber(r));
          return;
        }
    // beta = 0 at q = 0, where the attachment (the origin for the point
    // mass, b_i for a platform) must be off its drum.
    const std::vector<Point>& b = s.robot.platform.attachments;
    const bool platform = !b.empty();
    if (platform && b.size() != A.size()) return;  // reported by checkPlatform
    bool ok = true;
    for (std::size_t i = 0; i < A.size(); ++i) {
      const Point P0 = platform ? b[i] : Point{0, 0};
      if (const double d = norm(sub(P0, A[i])); !(d > r)) {
        const std::string what = platform ? "attachment " + std::to_string(i + 1) + " " + shortPoint(P0) : "the origin";
        valueError(platform ? "robot.platform.attachments[" + std::to_string(i + 1) + "]" : "robot.pulley.radius",
                   "the drum of " + anchorName(i) + " " + shortPoint(A[i]) + " contains " + what +
                       " at q = 0 (where beta = 0), " + shortNumber(d) + " m from its centre; the cable needs it "
                       "outside the drum" + drum,
                   platform ? shortPoint(P0) : formatNumber(r));
        ok = false;
      }
    }
    if (!ok) return;

    // Along the reference: cable i's attachment P_i = X + R(theta) b_i, for
    // theta anywhere the orientation reference goes (constant: theta0), at
    // points at most 1 mm apart on the path (for a path of up to 20 m).
    const OrientationConfig& o = s.trajectory.orientation;
    const double theta0 = o.theta0_deg * kPi / 180;
    const double turn = o.profile == "follow_path" ? o.amplitude_deg * kPi / 180 : 0.0;
    const double lo = std::min(theta0, theta0 + turn), hi = std::max(theta0, theta0 + turn);
    struct Drawn {
      std::string key, value;   // the key that draws the path, and its value as a message shows it
      std::vector<Point> path;  // its polyline
    };
    std::vector<Drawn> paths;
    const TrajectoryConfig& t = s.trajectory;
    if (t.type == "sequence") {
      for (std::size_t k = 0; k < t.segments.size(); ++k)
        paths.push_back({"trajectory.segments[" + std::to_string(k + 1) + "]", "", pathPolyline(t.segments[k])});
    } else if (t.type == "circle") {
      paths.push_back({"trajectory.radius", formatNumber(t.radius), pathPolyline(t)});
    } else if (t.type == "hold") {
      paths.push_back({"trajectory.center", shortPoint(t.center), pathPolyline(t)});
    } else if (t.type == "lissajous") {
      paths.push_back({"trajectory.amplitude", shortPoint(t.amplitude), pathPolyline(t)});
    } else if (t.type == "waypoints" || t.type == "lines") {
      paths.push_back({"trajectory.points", formatPoints(t.points), pathPolyline(t)});
    } else {
      paths.push_back({"trajectory.file", text::quoted(t.file), pathPolyline(t)});
    }
    if (!std::isnan(s.robot.initial_position[0]) && !std::isnan(s.robot.initial_position[1]))
      paths.push_back({"robot.initial_position", shortPoint(s.robot.initial_position), {s.robot.initial_position}});
    double total = 0;
    for (const Drawn& d : paths)
      for (std::size_t k = 1; k < d.path.size(); ++k) total += norm(sub(d.path[k], d.path[k - 1]));
    const double spacing = std::max(1e-3, total / 20000);
    // The closest approach to a drum's rim over the whole path.
    struct Approach {
      double inside_m = -std::numeric_limits<double>::infinity();  // r - distance, > -inf once found
      double d_m = 0;
      std::size_t anchor = 0;
      Point X{};
      const Drawn* drawn = nullptr;
    } worst;
    for (const Drawn& drawn : paths) {
      const std::vector<Point>& poly = drawn.path;
      for (std::size_t k = 0; k < poly.size(); ++k) {
        const Point from = k > 0 ? poly[k - 1] : poly[k];
        const int steps = k > 0 ? std::max(1, static_cast<int>(std::ceil(norm(sub(poly[k], from)) / spacing))) : 1;
        for (int j = 1; j <= steps; ++j) {
          const double f = static_cast<double>(j) / steps;
          const Point X{from[0] + f * (poly[k][0] - from[0]), from[1] + f * (poly[k][1] - from[1])};
          for (std::size_t i = 0; i < A.size(); ++i) {
            const double d = arcDistance(X, platform ? b[i] : Point{0, 0}, lo, hi, A[i]);
            if (r - d > worst.inside_m) worst = {r - d, d, i, X, &drawn};
          }
        }
      }
    }
    if (!worst.drawn || worst.inside_m < 0) return;
    const std::size_t i = worst.anchor;
    std::ostringstream m;
    m << "the reference path enters the drum of " << anchorName(i) << " " << shortPoint(A[i]) << ": ";
    if (platform && norm(b[i]) > 0)
      m << "with the platform at X = " << shortPoint(worst.X) << " m, cable " << i + 1 << "'s attachment (b = "
        << shortPoint(b[i]) << " m, at the orientations of the reference)";
    else
      m << "the end effector at X = " << shortPoint(worst.X) << " m";
    m << " comes within " << shortNumber(worst.d_m) << " m of the drum's centre; the cable can leave the drum "
      << "tangentially only for a point outside it (keep the path further from the anchor, or use a smaller "
         "radius)"
      << drum;
    valueError(worst.drawn->key, m.str(), worst.drawn->value);
  }

  std::string source_;  // as given (Scenario::source_file)
  std::string origin_;  // as shown in messages
  YAML::Node root_;
  std::map<std::string, std::string> overridden_;  // key path -> the --set text
  std::vector<std::string> errors_;
  /// A piece of trajectory.segments, checked with its scenario's robot (the
  /// orientation is the whole sequence's: its scenario checks the path).
  bool piece_ = false;
};

}  // namespace

Scenario loadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  namespace fs = std::filesystem;
  const std::string shown = printable(path, kMaxShownPath);
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (!fs::exists(st))
    throw ScenarioError(shown + ": cannot read the scenario file: it does not exist");
  if (fs::is_directory(st))
    throw ScenarioError(shown + ": cannot read the scenario file: it is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw ScenarioError(shown + ": cannot read the scenario file: " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ScenarioError(shown + ": cannot read the scenario file: read error");
  return parseScenario(text.str(), path, overrides);
}

Scenario parseScenario(const std::string& yaml_text, const std::string& origin,
                       const std::vector<std::string>& overrides) {
  // The loader reports every problem it knows as a ScenarioError; this net
  // keeps the promise for anything it does not (a yaml-cpp exception from a
  // tree shape not foreseen, std::bad_alloc). The fuzz targets treat
  // "internal error" as a bug.
  const std::string shown =
      origin.empty() ? std::string("<scenario text>") : printable(origin, kMaxShownPath);
  try {
    return Loader(origin).run(yaml_text, overrides);
  } catch (const ScenarioError&) {
    throw;
  } catch (const YAML::Exception& e) {
    throw ScenarioError(shown + ": internal error while reading the scenario (yaml-cpp: " +
                        printable(e.what(), 200) + ")");
  } catch (const std::exception& e) {
    throw ScenarioError(shown + ": internal error while reading the scenario (" +
                        printable(e.what(), 200) + ")");
  }
}

std::string keyPathProblem(const std::string& key_path) {
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const std::size_t dot = key_path.find('.', start);
    parts.push_back(key_path.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return keyPathProblem(key_path, parts);
}

namespace yaml {
YamlDocument read(const std::string& text) {
  const YamlText y = readYaml(text);
  return YamlDocument{y.docs.empty() ? YAML::Node() : y.docs[0], y.documents, y.problem, y.mark};
}
std::string printable(const std::string& s, std::size_t max) { return scenario::printable(s, max); }
std::string shown(const YAML::Node& n) { return shownValue(n); }
std::string kind(const YAML::Node& n) { return kindOf(n); }
bool number(const YAML::Node& n, double& out) { return scalarToDouble(n, out) == NumStatus::kOk; }
std::size_t editDistance(const std::string& a, const std::string& b) { return scenario::editDistance(a, b); }
}  // namespace yaml

std::vector<Point> anchorPositions(const RobotConfig& robot) {
  if (!robot.anchors.empty()) return robot.anchors;
  const int n = robot.cables;
  if (n < 3 || n > kMaxCables)
    throw ScenarioError("robot.cables: must be in [3, " + std::to_string(kMaxCables) +
                        "] (found `" + std::to_string(n) + "`)");
  if (!(robot.side > 0) || !std::isfinite(robot.side))
    throw ScenarioError("robot.side: must be > 0 and finite (found `" +
                        formatNumber(robot.side) + "`)");
  std::vector<Point> A;
  for (const Vec2& a : regularPolygonAnchors(n, robot.side)) A.push_back({a.x(), a.y()});
  return A;
}

std::string toYaml(const Scenario& scenario) {
  // Written from the declared fields, in their order, each section once.
  const Scenario& s = scenario;
  std::ostringstream o;
  o << "# cddr scenario, fully resolved: every key, defaults filled in (SI units).\n";
  if (!s.source_file.empty())  // one comment line, whatever bytes the path holds
    o << "# loaded from: " << printable(s.source_file, kMaxShownPath) << "\n";
  std::vector<std::string> open;  // the sections written so far, outermost first
  for (const schema::Field& f : schema::fields()) {
    std::vector<std::string> parts;
    for (std::size_t start = 0;;) {
      const std::size_t dot = f.path.find('.', start);
      parts.push_back(f.path.substr(start, dot - start));
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
    std::size_t common = 0;
    while (common < open.size() && common + 1 < parts.size() && open[common] == parts[common]) ++common;
    open.resize(common);
    for (std::size_t d = common; d + 1 < parts.size(); ++d) {
      o << std::string(2 * d, ' ') << parts[d] << ":\n";
      open.push_back(parts[d]);
    }
    o << std::string(2 * (parts.size() - 1), ' ') << parts.back() << ": " << schema::yamlValue(f, s);
    o << "\n";
  }
  return o.str();
}

}  // namespace cddr::scenario
