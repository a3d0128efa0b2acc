// Strict loading of scenario files, phases 0 and 1 (loader.hpp): the text,
// the overrides and the structure, the messages of every phase, and the
// entry points. Phase 2 (the values) is values.cpp.
#include "loader.hpp"
#include "capped_read.hpp"

#include "scenario_text.hpp"
#include "scenario_yaml.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <utility>

namespace cddr::scenario {

using text::formatNumber;
using tree::join;
using tree::plainList;
using yaml::kind;
using yaml::printable;
using yaml::shown;


std::string anchorPath(std::size_t i) { return itemPath(keys::robot::anchors, i + 1); }
std::string anchorName(std::size_t i) { return "anchor " + std::to_string(i + 1); }
std::string itemPath(const std::string& key, std::size_t k) { return key + "[" + std::to_string(k) + "]"; }

Scenario::Scenario() {
  // The library's default is on; a scenario decides it from its load
  // (gravityCompensationDefault), and a default scenario has none.
  controller.gravity_compensation = false;
}

Loader::Loader(std::string origin)
    : source_(origin), origin_(origin.empty() ? std::string("<scenario text>") : printable(origin, kMaxShownPath)) {}

Scenario Loader::runOn(const YAML::Node& root) {
  root_ = root;
  piece_ = true;
  checkStructure(root_, tree::keys(), "");
  Scenario s = readValues();
  flush();
  checkRelations(s);
  flush();
  return s;
}

Model Loader::run(const std::string& text, const std::vector<std::string>& overrides) {
  return build(runValues(text, overrides));
}

Scenario Loader::runValues(const std::string& text, const std::vector<std::string>& overrides) {
  parse(text);
  for (const std::string& o : overrides) applyOverride(o);
  if (root_.IsDefined() && !root_.IsNull() && !root_.IsMap())
    error("", root_.Mark(), "the top level must be a map of sections (" + plainList(tree::childNames(tree::keys())) + ")",
          shown(root_));
  checkStructure(root_, tree::keys(), "");
  Scenario s = readValues();
  flush();  // every override, structure and value error, in one message
  checkRelations(s);
  flush();
  resolveRobot(s);
  return s;
}

// ---------------------------------------------------------------- messages

std::optional<std::string> Loader::overrideFor(const std::string& path) const {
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

std::string Loader::where(const std::string& path, const YAML::Mark& mark) const {
  if (auto o = overrideFor(path)) return "--set " + printable(*o, 120) + ": ";
  if (mark.line >= 0) return origin_ + ":" + std::to_string(mark.line + 1) + ": ";
  return origin_ + ": ";
}

void Loader::error(const std::string& path, const YAML::Mark& mark, const std::string& problem,
                   const std::string& found) {
  std::string m = where(path, mark);
  if (!path.empty()) m += printable(path, 120) + ": ";
  m += problem;
  if (!found.empty()) m += " (found `" + found + "`)";
  errors_.push_back(std::move(m));
}

void Loader::valueError(const std::string& path, const std::string& problem, const std::string& fallback) {
  if (auto e = lookup(path)) {
    error(path, e->key.Mark(), problem, shown(e->value));
  } else if (auto item = lookupItem(path)) {  // path[k]: the k-th element of a list
    error(path, item->Mark().line >= 0 ? item->Mark() : YAML::Mark::null_mark(), problem, shown(*item));
  } else {
    std::string m =
        where(path, YAML::Mark::null_mark()) + path + ": " + problem + " (found `" + printable(fallback) + "`, the default)";
    errors_.push_back(std::move(m));
  }
}

void Loader::note(Scenario& s, const std::string& path, const std::string& text) const {
  s.notes.push_back(where(path, markOf(path)) + text);
}

void Loader::flush() {
  if (errors_.empty()) return;
  std::string all;
  const std::size_t n = std::min(errors_.size(), kMaxErrors);
  for (std::size_t i = 0; i < n; ++i) all += (i ? "\n" : "") + errors_[i];
  if (errors_.size() > n) all += "\n... and " + std::to_string(errors_.size() - n) + " more errors";
  throw ScenarioError(all);
}

// ---------------------------------------------------- phase 0: text and overrides

void Loader::parse(const std::string& text) {
  const yaml::YamlDocument y = yaml::read(text);
  if (!y.problem.empty()) {
    std::string m = origin_;
    if (y.mark.line >= 0) m += ":" + std::to_string(y.mark.line + 1) + ":" + std::to_string(y.mark.column + 1);
    throw ScenarioError(m + ": invalid YAML: " + y.problem);
  }
  if (y.documents > 1) {
    error("", y.mark,
          "the file holds " + std::string(y.documents > 2 ? "more than 2" : "2") +
              " YAML documents; a scenario is exactly one",
          "");
    flush();
  }
  if (!y.root.IsDefined() || y.root.IsNull()) root_ = YAML::Node(YAML::NodeType::Map);
  else root_ = y.root;
}

void Loader::applyOverride(const std::string& o) {
  auto bad = [&](const std::string& problem) { errors_.push_back("--set " + printable(o, 120) + ": " + problem); };
  const std::size_t eq = o.find('=');
  if (eq == std::string::npos) {
    bad("malformed override: expected `key.path=value` (e.g. `" + keys::robot::mass + "=2`), found no `=`");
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
  const std::vector<std::string> parts = tree::split(key);
  if (const std::string problem = tree::keyPathProblem(key, parts); !problem.empty()) {
    bad(problem);
    return;
  }
  const yaml::YamlDocument y = yaml::read(text);
  const std::string shownText = printable(text);
  if (!y.problem.empty()) {
    bad("the value `" + shownText + "` is not valid YAML: " + y.problem);
    return;
  }
  if (y.documents > 1) {
    bad("the value `" + shownText + "` holds several YAML documents; give one value");
    return;
  }
  YAML::Node value = y.root.IsDefined() ? y.root : YAML::Node(YAML::NodeType::Null);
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

// -------------------------------------------------------- phase 1: structure

void Loader::checkStructure(const YAML::Node& node, const tree::Key& spec, const std::string& path) {
  if (!node.IsDefined() || node.IsNull()) return;  // an empty section: all defaults
  if (!node.IsMap()) {
    if (!path.empty())
      error(path, node.Mark(),
            "expected a map (with keys " + plainList(tree::childNames(spec)) + "), found " + kind(node), shown(node));
    return;
  }
  std::map<std::string, int> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node k = it->first;
    const YAML::Node v = it->second;
    if (!k.IsScalar()) {
      error(path, k.Mark(), "keys must be plain names, found " + kind(k), shown(k));
      continue;
    }
    const std::string name = k.Scalar();
    const std::string full = join(path, name);
    auto [pos, fresh] = seen.emplace(name, k.Mark().line);
    if (!fresh) {
      error(full, k.Mark(),
            "duplicate key" +
                (pos->second >= 0 ? " (first given on line " + std::to_string(pos->second + 1) + ")" : std::string()),
            "");
      continue;
    }
    const tree::Key* c = spec.child(name);
    if (!c) {
      std::string m = where(full, k.Mark()) + "unknown key `" + printable(full) + "`" +
                      tree::suggestKey(spec, path, name) + "; the keys " +
                      (path.empty() ? std::string("at the top level") : "of `" + path + "`") + " are " +
                      plainList(tree::childNames(spec));
      errors_.push_back(std::move(m));
      continue;
    }
    if (c->isSection()) checkStructure(v, *c, full);
  }
}

// ------------------------------------------------------------- entry points

Model load(const std::string& path, const std::vector<std::string>& overrides) {
  const std::string shownPath = printable(path, kMaxShownPath);
  std::string text;
  try {
    text = readCapped(path, "scenario file", scenarioFileCap(), "CDDR_MAX_SCENARIO_BYTES");
  } catch (const std::runtime_error& e) {
    throw ScenarioError(shownPath + ": cannot read the scenario file: " + e.what());
  }
  return parse(text, path, overrides);
}

Model parse(const std::string& yaml_text, const std::string& origin, const std::vector<std::string>& overrides) {
  // The loader reports every problem it knows as a ScenarioError; this net
  // keeps the promise for anything it does not (a yaml-cpp exception from a
  // tree shape not foreseen, std::bad_alloc). The fuzz targets treat
  // "internal error" as a bug.
  const std::string shownOrigin = origin.empty() ? std::string("<scenario text>") : printable(origin, kMaxShownPath);
  try {
    return Loader(origin).run(yaml_text, overrides);
  } catch (const ScenarioError&) {
    throw;
  } catch (const LoadInterrupted&) {
    throw;
  } catch (const YAML::Exception& e) {
    throw ScenarioError(shownOrigin + ": internal error while reading the scenario (yaml-cpp: " +
                        printable(e.what(), 200) + ")");
  } catch (const std::exception& e) {
    throw ScenarioError(shownOrigin + ": internal error while reading the scenario (" + printable(e.what(), 200) + ")");
  }
}

Scenario parseValues(const std::string& yaml_text, const std::string& origin,
                     const std::vector<std::string>& overrides) {
  return Loader(origin).runValues(yaml_text, overrides);
}

std::string keyPathProblem(const std::string& key_path) {
  return tree::keyPathProblem(key_path, tree::split(key_path));
}

}  // namespace cddr::scenario
