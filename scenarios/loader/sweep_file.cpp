// Strict loading of sweep files (see sweep_file.hpp). Like the scenario
// loader: every problem of the file is collected and thrown together, one
// per line, "<file>:<line>: <key>: <problem> (found `<value>`)". Expanding
// the cases and loading each one's scenario is sweep_cases.cpp.
#include "sweep_file.hpp"

#include "capped_read.hpp"

#include "run_files.hpp"
#include "scenario_keys.hpp"
#include "scenario_schema.hpp"
#include "scenario_text.hpp"
#include "scenario_yaml.hpp"
#include "key_tree.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace cddr::sweep {
namespace {

namespace y = scenario::yaml;

/// More cases than this is a typo (a linspace of 1e6 points), not a study.
constexpr long kMaxCases = 100000;
constexpr std::size_t kMaxErrors = 25;

const std::vector<std::string> kTopKeys = {"name", "description", "base", "set", "axes", "render", "plots", "scatter"};
const std::vector<std::string> kAxesKeys = {"grid", "zip", "random"};
const std::vector<std::string> kRenderKeys = {"best", "worst", "by", "better"};
/// Figures plotted when `plots:` is absent (those summaryNumbers() has).
const std::vector<std::string> kDefaultPlots = {"peak_error_m", "rms_error_m", "min_tension_N", "max_torque_Nm"};

/// v to 12 significant digits: a linspace or logspace point without the
/// round-off of its arithmetic.
double rounded(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return std::strtod(buf, nullptr);
}

std::string list(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

/// " (did you mean `x`?)" when a name of `known` is close to `name`.
std::string suggestion(const std::string& name, const std::vector<std::string>& known) {
  std::size_t best = std::string::npos;
  std::string pick;
  for (const std::string& k : known) {
    const std::size_t d = scenario::tree::editDistance(name, k);
    if (d < best) best = d, pick = k;
  }
  const std::size_t threshold = name.size() <= 3 ? 1 : std::max<std::size_t>(2, name.size() / 3);
  return best <= threshold ? " (did you mean `" + pick + "`?)" : "";
}

std::vector<std::string> figureKeys() {
  std::vector<std::string> keys;
  for (const auto& n : runfiles::summaryNumbers()) keys.push_back(n.key);
  return keys;
}

/// A node's value as `--set` text: a scalar as written, else flow YAML.
std::string overrideText(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  YAML::Emitter e;
  e << YAML::Flow << n;
  return e.c_str();
}

class SweepLoader {
 public:
  explicit SweepLoader(const std::string& origin) : origin_(origin.empty() ? "<sweep text>" : origin) {}

  SweepFile run(const std::string& yaml_text) {
    const y::YamlDocument doc = y::read(yaml_text);
    if (!doc.problem.empty()) {
      std::string m = y::printable(origin_, 4096);
      if (doc.mark.line >= 0) m += ":" + std::to_string(doc.mark.line + 1) + ":" + std::to_string(doc.mark.column + 1);
      throw SweepError(m + ": invalid YAML: " + doc.problem);
    }
    if (doc.documents > 1) fail(doc.mark, "", "the file holds several YAML documents; a sweep is exactly one", "");
    const YAML::Node root = doc.root;
    if (!root.IsDefined() || !root.IsMap()) {
      fail(root.IsDefined() ? root.Mark() : YAML::Mark::null_mark(), "",
           "a sweep file is a map with keys " + list(kTopKeys), root.IsDefined() ? y::shown(root) : "");
      flush();
    }
    SweepFile s;
    s.source_file = origin_.empty() ? "" : fs::absolute(origin_).lexically_normal().string();
    s.name = fs::path(origin_).stem().string();
    const auto top = entries(root, "", kTopKeys);
    if (auto* e = at(top, "name")) {
      s.name = text(*e, "name");
      if (const std::string problem = y::folderNameProblem(s.name); !problem.empty())
        fail(e->value.Mark(), "name", problem + "; it names the sweep's folder out/<name>", y::printable(s.name));
    } else if (const std::string problem = y::folderNameProblem(s.name); !problem.empty()) {
      fail(YAML::Mark::null_mark(), "name",
           problem + " (the default is the file's stem: set `name:`); it names the sweep's folder out/<name>",
           y::printable(s.name));
    }
    if (auto* e = at(top, "description")) s.description = text(*e, "description");
    if (auto* e = at(top, "base")) {
      const std::string b = text(*e, "base");
      fs::path p(b);
      if (p.is_relative()) p = fs::absolute(origin_).parent_path() / p;
      s.base = p.lexically_normal().string();
    } else {
      fail(root.Mark(), "base", "missing: the base scenario file, relative to the sweep file", "");
    }
    if (auto* e = at(top, "set")) readSet(*e, s);
    if (auto* e = at(top, "axes")) readAxes(*e, s);
    else fail(root.Mark(), "axes", "missing: at least one of grid, zip, random", "");
    if (auto* e = at(top, "render")) readRender(*e, s);
    if (auto* e = at(top, "plots")) readPlots(*e, s);
    else
      for (const std::string& k : kDefaultPlots)
        if (hasFigure(k)) s.plots.push_back(k);
    if (auto* e = at(top, "scatter")) readScatter(*e, s);
    checkKeysOnce(s);
    flush();
    checkTotal(s, root.Mark());
    flush();
    resolveRelative(s);
    flush();
    return s;
  }

 private:
  struct Entry {
    std::string path, name;
    YAML::Node key, value;
  };

  void fail(const YAML::Mark& mark, const std::string& path, const std::string& problem, const std::string& found) {
    std::string m = y::printable(origin_, 4096);
    if (mark.line >= 0) m += ":" + std::to_string(mark.line + 1);
    m += ": ";
    if (!path.empty()) m += y::printable(path, 120) + ": ";
    m += problem;
    if (!found.empty()) m += " (found `" + found + "`)";
    errors_.push_back(m);
  }
  void fail(const Entry& e, const std::string& problem) { fail(e.key.Mark(), e.path, problem, y::shown(e.value)); }

  void flush() {
    if (errors_.empty()) return;
    std::string all;
    const std::size_t n = std::min(errors_.size(), kMaxErrors);
    for (std::size_t i = 0; i < n; ++i) all += (i ? "\n" : "") + errors_[i];
    if (errors_.size() > n) all += "\n... and " + std::to_string(errors_.size() - n) + " more errors";
    throw SweepError(all);
  }

  /// The entries of a map, duplicates and (when `known` is given) unknown
  /// keys reported.
  std::vector<Entry> entries(const YAML::Node& map, const std::string& path, const std::vector<std::string>& known) {
    std::vector<Entry> out;
    std::set<std::string> seen;
    for (auto it = map.begin(); it != map.end(); ++it) {
      const YAML::Node k = it->first;
      if (!k.IsScalar()) {
        fail(k.Mark(), path, "keys must be plain names, found " + y::kind(k), y::shown(k));
        continue;
      }
      const std::string name = k.Scalar();
      const std::string full = path.empty() ? name : path + "." + name;
      if (!seen.insert(name).second) {
        fail(k.Mark(), full, "duplicate key", "");
        continue;
      }
      if (!known.empty() && std::find(known.begin(), known.end(), name) == known.end()) {
        fail(k.Mark(), "",
             "unknown key `" + y::printable(full) + "`" + suggestion(name, known) + "; the keys " +
                 (path.empty() ? std::string("at the top level") : "of `" + path + "`") + " are " + list(known),
             "");
        continue;
      }
      out.push_back(Entry{full, name, k, it->second});
    }
    return out;
  }

  static const Entry* at(const std::vector<Entry>& es, const std::string& name) {
    for (const Entry& e : es)
      if (e.name == name) return &e;
    return nullptr;
  }

  std::string text(const Entry& e, const char* what) {
    if (!e.value.IsScalar()) {
      fail(e, std::string("expected ") + what + " as text, found " + y::kind(e.value));
      return "";
    }
    return e.value.Scalar();
  }

  bool number(const Entry& e, const YAML::Node& n, double& v, const std::string& what) {
    if (!y::number(n, v)) {
      fail(n.Mark(), e.path, "expected " + what + " as a number, found " + y::kind(n), y::shown(n));
      return false;
    }
    if (!std::isfinite(v)) {
      fail(n.Mark(), e.path, what + " must be finite", y::shown(n));
      return false;
    }
    return true;
  }

  bool integer(const Entry& e, const YAML::Node& n, long lo, long hi, long& out, const std::string& what) {
    double v = 0;
    if (!number(e, n, v, what)) return false;
    if (v != std::floor(v) || n.Scalar().find_first_of(".eE") != std::string::npos) {
      fail(n.Mark(), e.path, what + " must be a whole number", y::shown(n));
      return false;
    }
    if (v < lo || v > hi) {
      fail(n.Mark(), e.path, what + " must be in " + std::to_string(lo) + ".." + std::to_string(hi), y::shown(n));
      return false;
    }
    out = static_cast<long>(v);
    return true;
  }

  /// The axis key's own problem as a `--set` path, reported at its line.
  bool keyPath(const Entry& e) {
    const std::string problem = scenario::keyPathProblem(e.name);
    if (problem.empty()) return true;
    fail(e.key.Mark(), "", "axis `" + y::printable(e.name) + "`: " + problem + " (an axis is a `--set` key path)", "");
    return false;
  }

  void readSet(const Entry& e, SweepFile& s) {
    if (!e.value.IsMap()) {
      fail(e, "expected a map of `key.path: value` overrides, found " + y::kind(e.value));
      return;
    }
    for (const Entry& k : entries(e.value, "set", {})) {
      if (!keyPath(k)) continue;
      s.set.push_back(k.name + "=" + overrideText(k.value));
      setKeys_.push_back(k);
    }
  }

  /// A grid or zip axis's values: a list, or {linspace|logspace: [a, b, n]}.
  bool values(const Entry& e, std::vector<std::string>& out) {
    if (e.value.IsSequence()) {
      if (e.value.size() == 0) {
        fail(e, "an axis needs at least one value");
        return false;
      }
      for (const YAML::Node& v : e.value) out.push_back(overrideText(v));
      return true;
    }
    if (e.value.IsMap() && e.value.size() == 1) {
      const std::string form = e.value.begin()->first.IsScalar() ? e.value.begin()->first.Scalar() : "";
      const YAML::Node abn = e.value.begin()->second;
      if (form == "linspace" || form == "logspace") {
        if (!abn.IsSequence() || abn.size() != 3) {
          fail(abn.Mark(), e.path, form + " takes [a, b, n], found " + y::kind(abn), y::shown(abn));
          return false;
        }
        double a = 0, b = 0;
        long n = 0;
        if (!number(e, abn[0], a, form + " start a") || !number(e, abn[1], b, form + " end b") ||
            !integer(e, abn[2], 1, kMaxCases, n, form + " count n"))
          return false;
        if (form == "logspace" && (a <= 0 || b <= 0)) {
          fail(abn.Mark(), e.path, "logspace needs a > 0 and b > 0", y::shown(abn));
          return false;
        }
        for (long i = 0; i < n; ++i) {
          const double f = n == 1 ? 0.0 : double(i) / double(n - 1);
          // The ends exactly as written; geometric steps for logspace.
          const double v = i == 0 ? a : i == n - 1 ? b
                           : form == "linspace" ? a + (b - a) * f
                                                : std::exp(std::log(a) + (std::log(b) - std::log(a)) * f);
          out.push_back(numberText(i == 0 || i == n - 1 ? v : rounded(v)));
        }
        return true;
      }
    }
    fail(e, "expected a list of values, {linspace: [a, b, n]} or {logspace: [a, b, n]}, found " + y::kind(e.value));
    return false;
  }

  void readAxes(const Entry& e, SweepFile& s) {
    if (!e.value.IsMap()) {
      fail(e, "expected a map with keys " + list(kAxesKeys) + ", found " + y::kind(e.value));
      return;
    }
    for (const Entry& group : entries(e.value, "axes", kAxesKeys)) {
      if (!group.value.IsMap() || group.value.size() == 0) {
        fail(group, "expected a map of `key.path: ...` axes, found " + y::kind(group.value));
        continue;
      }
      if (group.name == "random") {
        readRandom(group, s);
        continue;
      }
      const AxisKind kind = group.name == "grid" ? AxisKind::Grid : AxisKind::Zip;
      std::vector<std::pair<Entry, std::size_t>> zipped;
      for (const Entry& k : entries(group.value, group.path, {})) {
        if (!keyPath(k)) continue;
        Axis a;
        a.key = k.name;
        a.kind = kind;
        a.line = k.key.Mark().line + 1;
        if (!values(k, a.values)) continue;
        if (kind == AxisKind::Zip) zipped.emplace_back(k, a.values.size());
        s.axes.push_back(a);
        axisKeys_.push_back(k);
      }
      for (const auto& [k, n] : zipped)
        if (n != zipped.front().second)
          fail(k.key.Mark(), k.path,
               "the zip axes vary together, so they need the same number of values: `" + zipped.front().first.name +
                   "` has " + std::to_string(zipped.front().second) + ", this one " + std::to_string(n),
               "");
    }
  }

  void readRandom(const Entry& group, SweepFile& s) {
    bool haveSamples = false;
    for (const Entry& k : entries(group.value, group.path, {})) {
      long v = 0;
      if (k.name == "samples") {
        // Given, even when its value is refused (that error says why).
        haveSamples = true;
        if (integer(k, k.value, 1, kMaxCases, v, "samples")) s.samples = static_cast<int>(v);
        continue;
      }
      if (k.name == "seed") {
        if (integer(k, k.value, 0, 4294967295L, v, "seed")) s.seed = static_cast<std::uint64_t>(v);
        continue;
      }
      if (!keyPath(k)) continue;
      const scenario::schema::Field* f = scenario::schema::find(k.name);
      if (!f || !(f->kind == scenario::schema::Kind::Number || f->kind == scenario::schema::Kind::Gains)) {
        fail(k.key.Mark(), k.path, "a random axis needs a key holding one real number (as " + scenario::keys::robot::mass + ")", "");
        continue;
      }
      Axis a;
      a.key = k.name;
      a.kind = AxisKind::Random;
      a.line = k.key.Mark().line + 1;
      if (readDistribution(k, a)) {
        s.axes.push_back(a);
        axisKeys_.push_back(k);
      }
    }
    if (!haveSamples) fail(group.key.Mark(), group.path, "missing `samples`: the number of random draws", "");
  }

  bool readDistribution(const Entry& k, Axis& a) {
    const char* forms = "{uniform: [a, b]}, {normal: {mean: m, std: s}} or {relative: percent}";
    if (!k.value.IsMap() || k.value.size() != 1 || !k.value.begin()->first.IsScalar()) {
      fail(k, std::string("expected one of ") + forms + ", found " + y::kind(k.value));
      return false;
    }
    const std::string form = k.value.begin()->first.Scalar();
    const YAML::Node v = k.value.begin()->second;
    if (form == "uniform") {
      a.distribution = Distribution::Uniform;
      if (!v.IsSequence() || v.size() != 2) {
        fail(v.Mark(), k.path, "uniform takes [a, b], found " + y::kind(v), y::shown(v));
        return false;
      }
      if (!number(k, v[0], a.a, "uniform's a") || !number(k, v[1], a.b, "uniform's b")) return false;
      if (!(a.a < a.b)) {
        fail(v.Mark(), k.path, "uniform [a, b] needs a < b", y::shown(v));
        return false;
      }
      return true;
    }
    if (form == "normal") {
      a.distribution = Distribution::Normal;
      if (!v.IsMap()) {
        fail(v.Mark(), k.path, "normal takes {mean: m, std: s}, found " + y::kind(v), y::shown(v));
        return false;
      }
      const Entry wrapped{k.path + ".normal", "normal", k.value.begin()->first, v};
      const auto es = entries(v, wrapped.path, {"mean", "std"});
      const Entry *mean = at(es, "mean"), *sd = at(es, "std");
      if (!mean || !sd) {
        fail(v.Mark(), wrapped.path, "normal needs both `mean` and `std`", y::shown(v));
        return false;
      }
      if (!number(*mean, mean->value, a.a, "mean") || !number(*sd, sd->value, a.b, "std")) return false;
      if (a.b < 0) {
        fail(sd->key.Mark(), sd->path, "must be >= 0", y::shown(sd->value));
        return false;
      }
      return true;
    }
    if (form == "relative") {
      a.distribution = Distribution::Relative;
      if (!number(k, v, a.a, "relative's percent")) return false;
      if (!(a.a > 0 && a.a < 100)) {
        fail(v.Mark(), k.path, "relative is a percentage in (0, 100): the value is drawn within +-percent of the base",
             y::shown(v));
        return false;
      }
      return true;
    }
    fail(k.value.begin()->first.Mark(), k.path,
         "unknown distribution `" + y::printable(form) + "`" + suggestion(form, {"uniform", "normal", "relative"}) +
             "; expected " + forms,
         "");
    return false;
  }

  bool hasFigure(const std::string& key) {
    const auto keys = figureKeys();
    return std::find(keys.begin(), keys.end(), key) != keys.end();
  }

  /// A summary figure's name, checked against summaryNumbers().
  bool figure(const YAML::Node& n, const std::string& path, std::string& out) {
    if (!n.IsScalar()) {
      fail(n.Mark(), path, "expected a summary figure's name, found " + y::kind(n), y::shown(n));
      return false;
    }
    out = n.Scalar();
    if (hasFigure(out)) return true;
    fail(n.Mark(), path,
         "unknown summary figure `" + y::printable(out) + "`" + suggestion(out, figureKeys()) +
             " (the numbers of summary.json: " + list(figureKeys()) + ")",
         "");
    return false;
  }

  void readRender(const Entry& e, SweepFile& s) {
    RenderSelection& r = s.render;
    if (e.value.IsScalar()) {
      const std::string v = e.value.Scalar();
      if (v == "none") r.mode = RenderSelection::Mode::None;
      else if (v == "all") r.mode = RenderSelection::Mode::All;
      else fail(e, "expected none, all or {best: N, by: FIGURE} / {worst: N, by: FIGURE}");
      return;
    }
    if (!e.value.IsMap()) {
      fail(e, "expected none, all or {best: N, by: FIGURE} / {worst: N, by: FIGURE}, found " + y::kind(e.value));
      return;
    }
    const auto es = entries(e.value, "render", kRenderKeys);
    const Entry *best = at(es, "best"), *worst = at(es, "worst"), *by = at(es, "by"), *better = at(es, "better");
    if (!best == !worst) {
      fail(e.key.Mark(), "render", "give exactly one of `best: N` and `worst: N`", "");
      return;
    }
    const Entry& count = best ? *best : *worst;
    long n = 0;
    if (integer(count, count.value, 1, kMaxCases, n, "the count")) r.count = static_cast<int>(n);
    r.mode = best ? RenderSelection::Mode::Best : RenderSelection::Mode::Worst;
    if (!by) fail(e.key.Mark(), "render.by", "missing: the summary figure that ranks the cases", "");
    else figure(by->value, by->path, r.by);
    if (better) {
      const std::string v = better->value.IsScalar() ? better->value.Scalar() : "";
      if (v == "lower" || v == "higher") r.higher_is_better = v == "higher";
      else fail(*better, "expected lower or higher");
    }
  }

  void readPlots(const Entry& e, SweepFile& s) {
    if (!e.value.IsSequence()) {
      fail(e, "expected a list of summary figures, found " + y::kind(e.value));
      return;
    }
    for (const YAML::Node& n : e.value) {
      std::string f;
      if (figure(n, "plots", f)) s.plots.push_back(f);
    }
  }

  void readScatter(const Entry& e, SweepFile& s) {
    if (!e.value.IsSequence()) {
      fail(e, "expected a list of [x, y] summary-figure pairs, found " + y::kind(e.value));
      return;
    }
    for (const YAML::Node& pair : e.value) {
      if (!pair.IsSequence() || pair.size() != 2) {
        fail(pair.Mark(), "scatter", "expected [x, y]: two summary figures, found " + y::kind(pair), y::shown(pair));
        continue;
      }
      std::string x, yf;
      if (figure(pair[0], "scatter", x) && figure(pair[1], "scatter", yf)) s.scatter.push_back({x, yf});
    }
  }

  /// A key is swept by one axis at most, and not also fixed by `set:`.
  void checkKeysOnce(const SweepFile&) {
    std::set<std::string> seen;
    for (const Entry& k : axisKeys_)
      if (!seen.insert(k.name).second)
        fail(k.key.Mark(), "", "axis `" + k.name + "` is swept twice; a key can be on one axis only", "");
    for (const Entry& k : setKeys_)
      if (seen.count(k.name))
        fail(k.key.Mark(), "set." + k.name, "is also an axis; a key is either fixed by `set:` or swept", "");
  }

  void checkTotal(const SweepFile& s, const YAML::Mark& mark) {
    long total = std::max(1, s.samples);
    std::size_t zip = 0;
    for (const Axis& a : s.axes) {
      if (a.kind == AxisKind::Grid) total *= static_cast<long>(a.values.size());
      if (a.kind == AxisKind::Zip) zip = a.values.size();
      if (total > kMaxCases) break;
    }
    if (zip) total *= static_cast<long>(zip);
    if (s.samples > 0 && std::none_of(s.axes.begin(), s.axes.end(), [](const Axis& a) { return a.kind == AxisKind::Random; }))
      fail(mark, "axes.random", "has `samples` but no key to draw", "");
    if (total > kMaxCases)
      fail(mark, "axes", "the sweep has more than " + std::to_string(kMaxCases) + " cases", "");
  }

  /// The base scenario's value of each relative axis (the base with `set:`).
  void resolveRelative(SweepFile& s) {
    const bool any = std::any_of(s.axes.begin(), s.axes.end(),
                                 [](const Axis& a) { return a.distribution == Distribution::Relative && a.kind == AxisKind::Random; });
    if (!any) return;
    scenario::Scenario base;
    try {
      base = scenario::load(s.base, s.set).scenario;
    } catch (const std::exception& e) {
      throw SweepError(y::printable(origin_, 4096) + ": base: the base scenario (with `set:`) is rejected:\n" + e.what());
    }
    for (Axis& a : s.axes) {
      if (a.kind != AxisKind::Random || a.distribution != Distribution::Relative) continue;
      const scenario::schema::Field* f = scenario::schema::find(a.key);
      if (f->kind == scenario::schema::Kind::Gains && !f->numbers.get(base).empty()) {
        fail(YAML::Mark::null_mark(), a.key,
             "the base gives one gain per axis; a relative draw needs a single number (line " +
                 std::to_string(a.line) + ")",
             "");
        continue;
      }
      a.b = f->number.get(base);
      if (a.b == 0 || !std::isfinite(a.b))
        fail(YAML::Mark::null_mark(), a.key,
             "a relative draw around the base value " + scenario::text::shortNumber(a.b) +
                 " gives nothing useful (line " + std::to_string(a.line) + "); use uniform or normal",
             "");
    }
  }

  std::string origin_;
  std::vector<std::string> errors_;
  std::vector<Entry> axisKeys_, setKeys_;
};


}  // namespace

SweepFile parseSweepFile(const std::string& yaml_text, const std::string& origin) {
  try {
    return SweepLoader(origin).run(yaml_text);
  } catch (const SweepError&) {
    throw;
  } catch (const std::exception& e) {
    throw SweepError(origin + ": internal error while reading the sweep file (" + e.what() + ")");
  }
}

SweepFile loadSweepFile(const std::string& path) {
  std::string text;
  try {
    text = scenario::readCapped(path, "sweep file", scenario::scenarioFileCap(), "CDDR_MAX_SCENARIO_BYTES");
  } catch (const std::runtime_error& e) {
    throw SweepError(y::printable(path, 4096) + ": cannot read the sweep file: " + e.what());
  }
  return parseSweepFile(text, path);
}

}  // namespace cddr::sweep
