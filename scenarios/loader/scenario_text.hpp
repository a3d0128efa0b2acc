// How the scenario library writes values: in the resolved scenario (YAML
// that reads back to the same double), in messages (short) and in the key
// reference. Internal to scenarios/loader/.
#pragma once

#include "scenario.hpp"

#include <string>
#include <vector>

namespace cddr::scenario::text {

/// The shortest text that reads back to exactly v; integral values with a
/// ".0" (2000.0), infinities and NaN as YAML writes them (.inf, -.inf, .nan).
std::string formatNumber(double v);
/// 6 significant digits, for messages.
std::string shortNumber(double v);
std::string shortPoint(const Point& p);
std::string formatPoint(const Point& p);
std::string formatPoints(const std::vector<Point>& ps);
/// A YAML double-quoted string.
std::string quoted(const std::string& s);
/// A name YAML reads back as the same plain string (not a bool or null).
bool isPlainWord(const std::string& s);

}  // namespace cddr::scenario::text
