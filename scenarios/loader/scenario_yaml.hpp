// The scenario loader's YAML helpers, for every strict loader of
// scenarios/loader/ (the scenario and the sweep file): the same reading (one
// document, the yaml-cpp 0.7 stuck-parser guard), the same value texts in
// messages and the same number syntax, so every file of the project
// reports alike. Internal to scenarios/loader/ (yaml_text.cpp).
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

/// Text as it may appear in a one-line message: valid UTF-8 with no control
/// characters (escaped as \n, \t, \r or \xNN, like every byte that is not
/// part of well-formed UTF-8), at most `max` bytes (cut at a character, with
/// "...").
std::string printable(const std::string& s, std::size_t max = 80);
/// A value as messages show it: the scalar as written, else short flow YAML.
std::string shown(const YAML::Node& n);
/// "a number", "a list of 3", "a map", ... for "expected X, found Y".
std::string kind(const YAML::Node& n);

enum class NumStatus { kOk, kNotNumber, kRange };
/// A scalar as a double with the scenario's number syntax (decimal or
/// exponent notation, .inf, -.inf, .nan).
NumStatus toDouble(const YAML::Node& n, double& out);
/// The same; false when it is not a number.
bool number(const YAML::Node& n, double& out);

/// Whether `s` is well-formed UTF-8.
bool utf8(const std::string& s);
/// Whether s[i] starts a control character: C0, DEL or a C1 control.
bool controlAt(const std::string& s, std::size_t i);

/// Why `name` (a scenario's or a sweep's `name`) cannot be one folder name,
/// out/<name> ("" if it can): one path component (no separator, not `.` or
/// `..`), printable UTF-8, not read as an option, short enough.
std::string folderNameProblem(const std::string& name);

}  // namespace cddr::scenario::yaml
