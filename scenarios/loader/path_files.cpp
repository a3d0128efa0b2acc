// The CSV and G-code readers; see path_files.hpp.
#include "path_files.hpp"

#include "capped_read.hpp"
#include "scenario_schema.hpp"
#include "scenario_yaml.hpp"

#include <atomic>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

namespace cddr::scenario {
namespace {

std::atomic<long> g_reads{0};

std::string readWhole(const std::string& path, const char* what) {
  ++g_reads;
  try {
    return readCapped(path, what, pathFileCap(), "CDDR_MAX_PATH_FILE_BYTES");
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(yaml::printable(path, 4096) + ": cannot read the " + what + ": " + e.what());
  }
}

std::string trim(const std::string& s) {
  std::size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return s.substr(a, b - a);
}

/// The whole of `s` as a double (no trailing characters), or false.
bool toNumber(const std::string& s, double& out) {
  const std::string t = trim(s);
  if (t.empty()) return false;
  const char* b = t.data() + (t[0] == '+' ? 1 : 0);
  const auto r = std::from_chars(b, t.data() + t.size(), out);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

std::string shown(double v) {
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

}  // namespace

// ------------------------------------------------------------------- CSV
SampledPath parsePathCsv(const std::string& text, const std::string& origin) {
  SampledPath out;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  bool first = true;
  auto fail = [&](const std::string& why) {
    throw std::runtime_error(yaml::printable(origin, 4096) + ":" + std::to_string(number) + ": " +
                             yaml::printable(why, 400));
  };
  while (std::getline(in, line)) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string t = trim(line);
    if (t.empty() || t[0] == '#') continue;
    std::vector<std::string> fields;
    std::stringstream row(t);
    std::string field;
    while (std::getline(row, field, ',')) fields.push_back(field);
    if (!t.empty() && t.back() == ',') fields.push_back("");
    double v[3];
    bool numeric = fields.size() == 3;
    for (std::size_t k = 0; numeric && k < 3; ++k) numeric = toNumber(fields[k], v[k]);
    if (first && !numeric) {  // a header
      first = false;
      continue;
    }
    first = false;
    if (fields.size() != 3) fail("expected 3 fields t, x, y; found " + std::to_string(fields.size()) + ": `" + t + "`");
    static const char* names[] = {"t", "x", "y"};
    for (std::size_t k = 0; k < 3; ++k) {
      if (!toNumber(fields[k], v[k])) fail(std::string(names[k]) + " is not a number: `" + trim(fields[k]) + "`");
      if (!std::isfinite(v[k])) fail(std::string(names[k]) + " = " + trim(fields[k]) + " is not finite");
    }
    if (out.t_s.empty() && v[0] != 0.0) fail("the first time must be 0 s, not " + shown(v[0]) + " s");
    if (!out.t_s.empty() && !(v[0] > out.t_s.back()))
      fail("time " + shown(v[0]) + " s is not after the previous row's " + shown(out.t_s.back()) +
           " s (times must increase strictly)");
    // Bounds that keep the reference finite (scenarios/README.md).
    if (!out.t_s.empty() && !(v[0] - out.t_s.back() >= schema::kMinTimeStep))
      fail("time " + shown(v[0]) + " s is " + shown(v[0] - out.t_s.back()) + " s after the previous row's; rows " +
           "must be at least " + shown(schema::kMinTimeStep) + " s apart");
    if (v[0] > schema::kMaxDuration)
      fail("time " + shown(v[0]) + " s is beyond " + shown(schema::kMaxDuration) + " s, the longest run");
    if (std::abs(v[1]) > schema::kMaxCoordinate || std::abs(v[2]) > schema::kMaxCoordinate)
      fail("point (" + shown(v[1]) + ", " + shown(v[2]) + ") has a coordinate beyond " +
           shown(schema::kMaxCoordinate) + " m");
    out.t_s.push_back(v[0]);
    out.points_m.emplace_back(v[1], v[2]);
    out.lines.push_back(number);
  }
  if (out.t_s.size() < 2)
    throw std::runtime_error(yaml::printable(origin, 4096) + ": a path needs at least 2 rows of t, x, y; the file has " +
                             std::to_string(out.t_s.size()));
  return out;
}

long pathFileReads() { return g_reads.load(); }

SampledPath readPathCsv(const std::string& path) { return parsePathCsv(readWhole(path, "path CSV"), path); }

// ---------------------------------------------------------------- G-code
std::vector<PathSegment> parseGcode(const std::string& text, const std::string& origin, const Vec2& offset,
                                    std::vector<int>* lines) {
  if (lines) lines->clear();
  std::vector<PathSegment> segments;
  std::istringstream in(text);
  std::string line;
  int number = 0;
  bool absolute = true;
  double unit = 1e-3;                                       // m per program unit (G21, mm)
  double feed = std::numeric_limits<double>::infinity();    // m/s; none yet
  Vec2 at = Vec2::Zero();                                   // program position, units
  Vec2 atM = offset;                                        // the same in the frame, m (where the last move ended)
  bool ended = false;
  while (std::getline(in, line)) {
    ++number;
    auto fail = [&](const std::string& why) {
      throw std::runtime_error(yaml::printable(origin, 4096) + ":" + std::to_string(number) + ": " +
                             yaml::printable(why, 400));
    };
    // Comments: ( ... ) and ; to the end of the line.
    std::string code;
    int depth = 0;
    for (char c : line) {
      if (c == ';' && depth == 0) break;
      if (c == '(') ++depth;
      else if (c == ')') depth = std::max(0, depth - 1);
      else if (depth == 0) code += c;
    }
    // Words: a letter and a number.
    std::map<char, double> words;
    std::vector<int> gs;
    std::size_t i = 0;
    while (i < code.size()) {
      const char c = static_cast<char>(std::toupper(static_cast<unsigned char>(code[i])));
      if (std::isspace(static_cast<unsigned char>(c)) || c == '%') { ++i; continue; }
      if (!std::isalpha(static_cast<unsigned char>(c))) fail(std::string("unexpected `") + code[i] + "`");
      std::size_t j = i + 1;
      while (j < code.size() && (std::isdigit(static_cast<unsigned char>(code[j])) || code[j] == '.' ||
                                 code[j] == '-' || code[j] == '+' || code[j] == ' '))
        ++j;
      double v = 0;
      const std::string num = trim(code.substr(i + 1, j - i - 1));
      if (!toNumber(num, v) || !std::isfinite(v)) fail(std::string("word ") + c + " has no number: `" + trim(code.substr(i, j - i)) + "`");
      if (ended) fail("a word after the program's end (M2 / M30)");
      // G2.9 is not G3: a word with a fraction (G90.1, G20.5) is another
      // command, which this reader does not implement.
      if ((c == 'G' || c == 'M') && (v != std::floor(v) || std::abs(v) > 1e6))
        fail(std::string("unsupported word ") + c + num + " (a " + c +
             " word with a fraction is a command of its own; the subset is G0 G1 G2 G3 G20 G21 G90 G91, F, X Y I "
             "J, M2 M30)");
      if (c == 'G') gs.push_back(static_cast<int>(std::lround(v)));
      else if (c == 'N') {
      } else if (c == 'M') {
        if (v == 2 || v == 30) ended = true;
        else fail("unsupported word M" + num + " (the subset is G0 G1 G2 G3 G20 G21 G90 G91, F, X Y I J, M2 M30)");
      } else if (c == 'X' || c == 'Y' || c == 'I' || c == 'J' || c == 'F') {
        if (words.count(c)) fail(std::string("word ") + c + " twice on one line");
        // 1e6 program units (1 km in mm) is beyond any frame; bounded so the
        // path stays finite (the frame check says where a point lies).
        if (std::abs(v) > 1e6) fail(std::string("word ") + c + num + " is beyond 1e6 program units");
        words[c] = v;
      } else if (c == 'Z') {
        fail("Z moves are not supported: the robot is planar");
      } else {
        fail(std::string("unsupported word ") + c + num +
             " (the subset is G0 G1 G2 G3 G20 G21 G90 G91, F, X Y I J, M2 M30)");
      }
      i = j;
    }
    int motion = -1;
    for (int g : gs) {
      switch (g) {
        case 0: case 1: case 2: case 3:
          if (motion >= 0) fail("two motion commands on one line");
          motion = g;
          break;
        case 20: unit = 0.0254; break;
        case 21: unit = 1e-3; break;
        case 90: absolute = true; break;
        case 91: absolute = false; break;
        default: fail("unsupported word G" + std::to_string(g) + " (the subset is G0 G1 G2 G3 G20 G21 G90 G91)");
      }
    }
    if (words.count('F')) {
      if (!(words['F'] > 0)) fail("feed rate F must be > 0, not " + shown(words['F']));
      feed = words['F'] * unit / 60.0;  // units/min -> m/s
    }
    const bool moves = words.count('X') || words.count('Y');
    if (motion < 0) {
      if (moves || words.count('I') || words.count('J')) fail("X, Y, I or J without a motion command (G0 G1 G2 G3)");
      continue;
    }
    if ((motion == 0 || motion == 1) && (words.count('I') || words.count('J')))
      fail("I and J belong to arcs (G2 / G3), not G" + std::to_string(motion));
    Vec2 to = at;
    if (words.count('X')) to.x() = absolute ? words['X'] : at.x() + words['X'];
    if (words.count('Y')) to.y() = absolute ? words['Y'] : at.y() + words['Y'];
    PathSegment seg;
    seg.start_m = atM;
    seg.end_m = offset + unit * to;
    if (motion == 1) {
      if (!std::isfinite(feed)) fail("G1 needs a feed rate F (on this line or before)");
      seg.max_speed_mps = feed;
    }
    if (motion == 2 || motion == 3) {
      if (!words.count('I') && !words.count('J')) fail("an arc needs its centre offset I and/or J (R is not supported)");
      if (!std::isfinite(feed)) fail("G" + std::to_string(motion) + " needs a feed rate F (on this line or before)");
      const Vec2 c = at + Vec2(words.count('I') ? words['I'] : 0.0, words.count('J') ? words['J'] : 0.0);
      const double r0 = (at - c).norm(), r1 = (to - c).norm();
      if (!(r0 > 0)) fail("the arc's centre is its start point (radius 0)");
      // G-code rounds its numbers: the radii may differ by 0.1 % or 2 um,
      // the tolerance of common controllers.
      if (std::abs(r1 - r0) > std::max(1e-3 * r0, 2e-6 / unit))
        fail("the arc's end is " + shown(r1) + " from its centre but its start is " + shown(r0) +
             " (program units); they must agree to 0.1 %");
      seg.arc = true;
      seg.ccw = motion == 3;
      seg.center_m = offset + unit * c;
      // The end exactly on the circle of the start (G-code rounds its numbers).
      const double rM = (seg.start_m - seg.center_m).norm();
      seg.end_m = to == at ? seg.start_m : seg.center_m + (seg.end_m - seg.center_m).normalized() * rM;
      seg.max_speed_mps = feed;
    } else if (to == at) {
      continue;  // a zero-length line
    }
    segments.push_back(seg);
    if (lines) lines->push_back(number);
    at = to;
    atM = seg.end_m;
  }
  if (segments.empty()) throw std::runtime_error(yaml::printable(origin, 4096) + ": the program has no moves");
  return segments;
}

std::vector<PathSegment> readGcode(const std::string& path, const Vec2& offset_m, std::vector<int>* lines) {
  return parseGcode(readWhole(path, "G-code program"), path, offset_m, lines);
}

}  // namespace cddr::scenario
