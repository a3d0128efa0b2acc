// Shared by the allocators (not a public header).
#pragma once

#include "cddr/allocator.hpp"
#include "format.hpp"

#include <Eigen/Core>

#include <limits>

#include <stdexcept>
#include <string>
#include <utility>

namespace cddr::detail {

/// R x n structure matrix: R = 2 (point, eq. 6) or 3 (platform), and the
/// R-vectors and R x R matrices that go with it.
template <int R>
using StructureMatrixR = Eigen::Matrix<double, R, Eigen::Dynamic>;
template <int R>
using VecR = Eigen::Matrix<double, R, 1>;
template <int R>
using MatR = Eigen::Matrix<double, R, R>;

/// Throws std::invalid_argument unless lower and upper have one entry per cable.
inline void requireBoundSizes(Eigen::Index cables, const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  if (lower.size() != cables || upper.size() != cables)
    throw std::invalid_argument("allocator: per-cable bounds have sizes " + std::to_string(lower.size()) +
                                " and " + std::to_string(upper.size()) + " for " + std::to_string(cables) +
                                " cables");
}

/// The answer to input that cannot be solved (non-finite S or W, unusable
/// bounds): status SolverFailed, the given tensions, a NaN residual.
inline AllocationResult solverFailed(Eigen::VectorXd tensions_N) {
  AllocationResult result;
  result.status = AllocationStatus::SolverFailed;
  result.tensions_N = std::move(tensions_N);
  result.wrench_residual_N = std::numeric_limits<double>::quiet_NaN();
  return result;
}

/// The four allocate() overloads of TensionAllocator (2 or 3 rows, with the
/// allocator's limits or per-call bounds), each forwarded to the one
/// implementation templated on the row count R: Derived provides
///   template <int R> AllocationResult allocateWithLimits(const Eigen::Matrix<double, R, Eigen::Dynamic>& S,
///                                                        const Eigen::Matrix<double, R, 1>& W) const;
///   template <int R> AllocationResult allocateInBox(S, W, lower, upper) const;
template <class Derived>
class RowTemplatedAllocator : public TensionAllocator {
 public:
  using TensionAllocator::allocate;  // the `near` overloads, unless Derived overrides them
  AllocationResult allocate(const Eigen::Matrix<double, 2, Eigen::Dynamic>& S,
                            const Eigen::Vector2d& W) const final {
    return self().template allocateWithLimits<2>(S, W);
  }
  AllocationResult allocate(const Eigen::Matrix<double, 2, Eigen::Dynamic>& S, const Eigen::Vector2d& W,
                            const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) const final {
    return self().template allocateInBox<2>(S, W, lower, upper);
  }
  AllocationResult allocate(const StructureMatrix3& S, const Eigen::Vector3d& W) const final {
    return self().template allocateWithLimits<3>(S, W);
  }
  AllocationResult allocate(const StructureMatrix3& S, const Eigen::Vector3d& W, const Eigen::VectorXd& lower,
                            const Eigen::VectorXd& upper) const final {
    return self().template allocateInBox<3>(S, W, lower, upper);
  }

 private:
  const Derived& self() const { return static_cast<const Derived&>(*this); }
};

}  // namespace cddr::detail
