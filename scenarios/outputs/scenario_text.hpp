// How the scenario library writes values: in the resolved scenario (YAML
// that reads back to the same double), in messages (short) and in the key
// reference. Shared by the loader, the run-output contract and the report.
#pragma once

#include "cddr/geometry.hpp"

#include <string>
#include <vector>

namespace cddr::scenario::text {

/// The shortest text that reads back to exactly v; integral values with a
/// ".0" (2000.0), infinities and NaN as YAML writes them (.inf, -.inf, .nan).
std::string formatNumber(double v);
/// 6 significant digits, for messages.
std::string shortNumber(double v);
std::string shortPoint(const Vec2& p);
std::string formatPoint(const Vec2& p);
std::string formatPoints(const std::vector<Vec2>& ps);
/// Degrees (as the file writes angles) to radians (as the library holds
/// them): deg * pi / 180.
double radiansFromDegrees(double deg);
/// The shortest decimal number of degrees that radiansFromDegrees turns back
/// into exactly `rad` (so a written scenario reloads to the same radians).
double degreesFromRadians(double rad);
/// A YAML double-quoted string.
std::string quoted(const std::string& s);
/// A name YAML reads back as the same plain string (not a bool or null).
bool isPlainWord(const std::string& s);

}  // namespace cddr::scenario::text
