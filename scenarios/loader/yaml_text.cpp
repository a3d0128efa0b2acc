// The scenario files' YAML text: safe reading, values as messages show
// them, the number syntax; see scenario_yaml.hpp.
#include "scenario_yaml.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

namespace cddr::scenario::yaml {
namespace {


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
/// is, for messages (printableText() then escapes what a message cannot show):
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
std::string printableText(const std::string& in, std::size_t max = 80) {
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
  return printableText(s);
}

bool isNumberText(const std::string& s) {
  bool digit = false;
  for (char c : s) {
    if (std::isdigit(static_cast<unsigned char>(c))) digit = true;
    else if (!(c == '.' || c == 'e' || c == 'E' || c == '+' || c == '-')) return false;
  }
  return digit;
}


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


std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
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
  return printableText(e.msg, 200);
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
        out.problem = "unexpected `" + printableText(std::string(1, c)) +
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

}  // namespace

YamlDocument read(const std::string& text) {
  const YamlText y = readYaml(text);
  return YamlDocument{y.docs.empty() ? YAML::Node() : y.docs[0], y.documents, y.problem, y.mark};
}
std::string printable(const std::string& s, std::size_t max) { return printableText(s, max); }
std::string shown(const YAML::Node& n) { return shownValue(n); }
std::string kind(const YAML::Node& n) { return kindOf(n); }
NumStatus toDouble(const YAML::Node& n, double& out) { return scalarToDouble(n, out); }
bool number(const YAML::Node& n, double& out) { return scalarToDouble(n, out) == NumStatus::kOk; }
bool utf8(const std::string& s) { return isUtf8(s); }
bool controlAt(const std::string& s, std::size_t i) { return isControlAt(s, i); }

namespace {
/// The longest name: a folder name has at most 255 bytes on the usual file
/// systems, and `cddr workspace` writes out/<name>_workspace.
constexpr std::size_t kMaxNameBytes = 255 - std::char_traits<char>::length("_workspace");

}  // namespace

std::string folderNameProblem(const std::string& name) {
  if (name.empty()) return "must not be empty";
  if (name == "." || name == "..") return "must not be `.` or `..`";
  if (name.find_first_of("/\\") != std::string::npos) return "must not contain a path separator (`/` or `\\`)";
  if (name[0] == '-') return "must not start with `-` (commands would read the folder's name as an option)";
  for (std::size_t i = 0; i < name.size(); ++i)
    if (controlAt(name, i)) return "must not contain control characters";
  if (!utf8(name)) return "must be UTF-8 text (the bytes shown as \\xNN are not)";
  if (name.size() > kMaxNameBytes)
    return "must be at most " + std::to_string(kMaxNameBytes) + " bytes long (it has " + std::to_string(name.size()) +
           ")";
  return "";
}

}  // namespace cddr::scenario::yaml
