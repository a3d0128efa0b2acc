// Parts of the tension-allocation interface shared by every allocator.
//
// The solvers themselves live in allocator_exact.cpp (exact active-set
// solver) and allocator_ipopt.cpp (Ipopt). Limits are validated in
// makeExactAllocator(); makeIpoptAllocator() builds an exact allocator for
// its infeasible-case fallback first, so both factories reject the same
// limits with the same messages.
#include "cddr/allocator.hpp"

namespace cddr {

std::string toString(AllocationStatus status) {
  switch (status) {
    case AllocationStatus::Optimal:
      return "optimal";
    case AllocationStatus::Infeasible:
      return "infeasible";
    case AllocationStatus::SolverFailed:
      return "solver failed";
  }
  return "unknown allocation status";
}

}  // namespace cddr
