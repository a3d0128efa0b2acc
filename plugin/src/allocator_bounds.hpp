// Shared by the allocators (not a public header).
#pragma once

#include "format.hpp"

#include <Eigen/Core>

#include <stdexcept>
#include <string>

namespace cddr::detail {

/// Throws std::invalid_argument unless lower and upper have one entry per cable.
inline void requireBoundSizes(Eigen::Index cables, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  if (lower.size() != cables || upper.size() != cables)
    throw std::invalid_argument("allocator: per-cable bounds have sizes " + std::to_string(lower.size()) +
                                " and " + std::to_string(upper.size()) + " for " + std::to_string(cables) +
                                " cables");
}

}  // namespace cddr::detail
