// The scenario keys that differ between runs (report_parts.hpp): each run's
// scenario.yaml (the resolved scenario the run wrote) walked with yaml-cpp
// into key paths; a scalar, a null or a sequence is one value.
#include "report_parts.hpp"

#include "run_files.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

namespace fs = std::filesystem;

namespace cddr::render {
namespace {

/// Two numbers are the same parameter when within this relative distance
/// (scenario.yaml writes the shortest text that reads back exactly, so equal
/// values are equal; this only forgives hand-written rounding).
constexpr double kSameValueRelTol = 1e-9;

using KeyValues = std::vector<std::pair<std::string, YAML::Node>>;

void flatten(const YAML::Node& n, const std::string& path, KeyValues& out, int depth, const std::string& file) {
  // A resolved scenario is 3 levels deep with about 50 keys; aliases could
  // make a hand-edited file a huge tree, so stop well above that.
  if (depth > 16 || out.size() > 10000)
    throw std::runtime_error(file + ": too deeply nested or too many keys to compare");
  if (n.IsMap()) {
    for (auto it = n.begin(); it != n.end(); ++it) {
      const std::string k = it->first.IsScalar() ? it->first.Scalar() : "?";
      flatten(it->second, path.empty() ? k : path + "." + k, out, depth + 1, file);
    }
  } else if (!path.empty()) {
    out.emplace_back(path, n);
  }
}

KeyValues scenarioKeys(const std::string& run_dir) {
  const std::string file = (fs::path(run_dir) / runfiles::kScenario).string();
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(file + ": " + e.what());
  }
  KeyValues out;
  flatten(root, "", out, 0, file);
  return out;
}

bool sameNumber(double a, double b) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) && std::isnan(b);
  if (a == b) return true;   // also the infinities
  return std::abs(a - b) <= kSameValueRelTol * std::max(std::abs(a), std::abs(b));
}

bool sameValue(const YAML::Node& a, const YAML::Node& b) {
  if (a.Type() != b.Type()) return false;
  switch (a.Type()) {
    case YAML::NodeType::Scalar: {
      double x, y;
      if (YAML::convert<double>::decode(a, x) && YAML::convert<double>::decode(b, y)) return sameNumber(x, y);
      return a.Scalar() == b.Scalar();
    }
    case YAML::NodeType::Sequence:
      if (a.size() != b.size()) return false;
      for (std::size_t i = 0; i < a.size(); ++i)
        if (!sameValue(a[i], b[i])) return false;
      return true;
    case YAML::NodeType::Map: {
      if (a.size() != b.size()) return false;
      for (auto it = a.begin(); it != a.end(); ++it) {
        const YAML::Node other = b[it->first.Scalar()];
        if (!other || !sameValue(it->second, other)) return false;
      }
      return true;
    }
    default:
      return true;   // null, undefined
  }
}

std::string yamlText(const YAML::Node& n) {
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << n;
  return e.c_str();
}

}  // namespace

ParamDiff differingKeys(const std::vector<std::string>& run_dirs) {
  std::vector<KeyValues> runs;
  for (const std::string& dir : run_dirs) runs.push_back(scenarioKeys(dir));
  std::vector<std::string> order;
  std::set<std::string> seen;
  std::vector<std::map<std::string, YAML::Node>> byKey(runs.size());
  for (std::size_t r = 0; r < runs.size(); ++r)
    for (const auto& [k, v] : runs[r]) {
      byKey[r][k] = v;
      if (seen.insert(k).second) order.push_back(k);
    }
  ParamDiff d;
  for (const auto& k : order) {
    bool same = true;
    for (std::size_t r = 0; r < runs.size() && same; ++r) {
      const auto a = byKey[0].find(k), b = byKey[r].find(k);
      same = a != byKey[0].end() && b != byKey[r].end() && sameValue(a->second, b->second);
    }
    if (same) {
      ++d.identical;
      continue;
    }
    d.keys.push_back(k);
    std::vector<std::string> row;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const auto it = byKey[r].find(k);
      row.push_back(it == byKey[r].end() ? "" : yamlText(it->second));
    }
    d.values.push_back(row);
  }
  return d;
}

}  // namespace cddr::render
