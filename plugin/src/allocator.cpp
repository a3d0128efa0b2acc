// Parts of the tension-allocation interface shared by every allocator.
//
// The solvers themselves live in allocator_exact.cpp (exact active-set
// solver) and allocator_ipopt.cpp (Ipopt). Limits are validated in
// makeExactAllocator(); makeIpoptAllocator() builds an exact allocator for
// its infeasible-case fallback first, so both factories reject the same
// limits with the same messages.
#include "cddr/allocator.hpp"

#include <cmath>
#include <stdexcept>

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

bool boundsUsable(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  if (lower.size() != upper.size()) return false;
  for (Eigen::Index i = 0; i < lower.size(); ++i) {
    if (!std::isfinite(lower[i]) || std::isnan(upper[i]) || !(lower[i] <= upper[i])) return false;
  }
  return true;
}

std::unique_ptr<TensionAllocator> makeAllocator(AllocatorMethod method, const TensionLimits& limits,
                                                const IpoptSettings& ipopt) {
  switch (method) {
    case AllocatorMethod::Exact: return makeExactAllocator(limits);
    case AllocatorMethod::Ipopt: break;
  }
  return makeIpoptAllocator(limits, ipopt);
}

}  // namespace cddr
