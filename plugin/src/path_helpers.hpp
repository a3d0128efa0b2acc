// Helpers the trajectory types of paths.hpp share (paths.cpp,
// paths_figures.cpp). Internal to plugin/src/.
#pragma once

#include "cddr/geometry.hpp"

#include "format.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace cddr::detail {

inline std::string formatPoint(const Vec2& p) {
  return "(" + formatValue(p.x()) + ", " + formatValue(p.y()) + ")";
}

inline bool finite(const Vec2& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

[[noreturn]] inline void fail(const std::string& message) { throw std::invalid_argument(message); }

/// Index k of the piece with start[k] <= t < start[k + 1] (start sorted, start[0] = 0);
/// the last piece for t beyond its start.
inline std::size_t pieceAt(const std::vector<double>& start, double t) {
  const auto it = std::upper_bound(start.begin(), start.end(), t);
  return it == start.begin() ? 0 : static_cast<std::size_t>(it - start.begin()) - 1;
}

}  // namespace cddr::detail
