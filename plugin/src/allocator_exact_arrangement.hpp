// The exact allocator's candidate active sets: the clamp patterns of the
// faces of the arrangement of the bound lines or planes in nu-space
// (allocator_exact_arrangement.cpp). Internal to the plugin.
#pragma once

#include "allocator_exact_problem.hpp"

#include <string>
#include <vector>

namespace cddr::detail::exact {

/// A candidate active set: one character per cable, 'L' (at its lower
/// bound), 'F' (free) or 'U' (at its upper bound).
using Pattern = std::string;

/// 2 rows: every clamp pattern of a face of the arrangement of the lines
/// s_i.nu = lower_i and s_i.nu = upper_i, sorted and distinct.
std::vector<Pattern> arrangementPatterns(const Problem<2>& p);
/// 3 rows, rank S = 3: every clamp pattern of a face of the arrangement of
/// the planes s_i.nu = lower_i, s_i.nu = upper_i in R^3, sorted and distinct.
std::vector<Pattern> arrangementPatterns(const Problem<3>& p);

}  // namespace cddr::detail::exact
