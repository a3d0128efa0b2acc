// The scenario loader's YAML helpers, for the other strict loaders of
// scenarios/loader/ (the sweep file): the same reading (one document, the
// yaml-cpp 0.7 stuck-parser guard), the same value texts in messages and the
// same number syntax, so every file of the project reports alike. Internal
// to scenarios/loader/ (defined in scenario.cpp).
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <string>

namespace cddr::scenario::yaml {

/// A YAML text read safely: the first document (undefined when none), how
/// many there were (counted to 3), or the problem and where it is.
struct YamlDocument {
  YAML::Node root;
  int documents = 0;
  std::string problem;  ///< non-empty: the text is not YAML
  YAML::Mark mark = YAML::Mark::null_mark();
};
YamlDocument read(const std::string& text);

/// Text made printable (control bytes escaped) and cut to `max` characters.
std::string printable(const std::string& s, std::size_t max = 80);
/// A value as messages show it: the scalar as written, else short flow YAML.
std::string shown(const YAML::Node& n);
/// "a number", "a list of 3", "a map", ... for "expected X, found Y".
std::string kind(const YAML::Node& n);
/// A scalar as a double with the scenario's number syntax (.inf, .nan
/// included); false when it is not a number.
bool number(const YAML::Node& n, double& out);
/// Optimal-string-alignment distance, for "did you mean" suggestions.
std::size_t editDistance(const std::string& a, const std::string& b);

}  // namespace cddr::scenario::yaml
