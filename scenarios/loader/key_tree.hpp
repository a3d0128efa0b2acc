// The tree of scenario keys built from the schema's declared fields, and
// the suggestions for a key that is not in it. Internal to scenarios/loader/.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace cddr::scenario::tree {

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

/// The tree of keys, built once from the declared fields (scenario_schema.hpp).
const Key& keys();

/// "parent.name" (or "name" at the top).
std::string join(const std::string& parent, const std::string& name);
/// The names of a section's keys, in file order.
std::vector<std::string> childNames(const Key& k);
/// "a, b, c".
std::string plainList(const std::vector<std::string>& items);
std::string lower(std::string s);
/// Edit distance counting insertions, deletions, substitutions and swaps of
/// adjacent letters (optimal string alignment).
std::size_t editDistance(const std::string& a, const std::string& b);
/// " (did you mean `x`?)" for an unknown `name` under section `parent`, or "".
std::string suggestKey(const Key& parent, const std::string& parentPath, const std::string& name);
/// Why `key` (split at its dots into `parts`) is not a key path of the
/// schema, or "": the check of every `--set` path (and of a sweep's axes).
std::string keyPathProblem(const std::string& key, const std::vector<std::string>& parts);
/// `path` split at its dots.
std::vector<std::string> split(const std::string& path);

}  // namespace cddr::scenario::tree
