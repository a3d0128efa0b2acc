// The key tree and its suggestions; see key_tree.hpp.
#include "key_tree.hpp"

#include "scenario_schema.hpp"
#include "scenario_yaml.hpp"

#include <algorithm>
#include <cctype>

namespace cddr::scenario::tree {

using yaml::printable;


/// The tree of keys, built from the declared fields (scenario_schema.hpp).
const Key& keys() {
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

namespace {
void allPaths(const Key& k, const std::string& prefix,
              std::vector<std::pair<std::string, std::string>>& out) {
  for (const Key& c : k.sub) {
    const std::string p = join(prefix, c.name);
    out.emplace_back(p, c.name);
    if (c.isSection()) allPaths(c, p, out);
  }
}

}  // namespace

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

namespace {
std::string backticked(const std::vector<std::string>& items, const char* sep) {
  std::string s;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) s += (i + 1 == items.size() && std::string(sep) == ", ") ? " or " : sep;
    s += "`" + items[i] + "`";
  }
  return s;
}

}  // namespace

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
  allPaths(keys(), "", paths);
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


/// Why `key` (split at its dots into `parts`) is not a key path of the
/// schema, or "": the check of every `--set` path (and of a sweep's axes).
std::string keyPathProblem(const std::string& key, const std::vector<std::string>& parts) {
  for (const std::string& p : parts)
    if (p.empty()) return "malformed override: empty component in key path `" + printable(key) + "`";
  const Key* k = &keys();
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

std::vector<std::string> split(const std::string& path) {
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

}  // namespace cddr::scenario::tree
