// The exact allocator's enumeration (allocator_exact_enumeration.cpp), the
// fallback of allocator_exact.cpp off its fast path. Internal to the plugin.
#pragma once

#include "cddr/allocator.hpp"

#include "allocator_exact_problem.hpp"

namespace cddr::detail::exact {

/// The lexicographic answer (least ||S T - W|| over the box, then least
/// ||T||) by enumerating the active sets of the faces of the arrangement of
/// the bound lines (2 rows) or planes (3 rows, rank S = 3) in nu-space.
/// Status Optimal or Infeasible when some candidate passes the optimality
/// checks (a)-(c) of allocator_exact.cpp, SolverFailed otherwise;
/// `iterations` = prior_iterations + the number of patterns evaluated.
AllocationResult solveByEnumeration(const Problem<2>& p, int prior_iterations);
AllocationResult solveByEnumeration(const Problem<3>& p, int prior_iterations);

}  // namespace cddr::detail::exact
