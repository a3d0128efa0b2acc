// Tension allocation: the paper's "virtual-Cartesian-force-input-to-real-
// actuator-torque calculation" (Sec. 4, Fig. 4).
//
// Problem (static allocation, eq. 5 and 12):
//
//     minimise   ||T||^2
//     subject to S T = W,                      (eq. 5: cable wrench = W)
//                T_min <= T_i <= T_max         (tension-only cables)
//
// S is the 2 x n structure matrix of eq. (6), W the Cartesian force in N that
// the cables must exert on the end effector, and T the cable tensions in N.
// For a rigid platform (pose x, y, theta) S is 3 x n: column i is
// (-u_i, (R b_i) x (-u_i)), the cable's force and its moment about the
// platform's reference point (b_i the attachment in the platform frame, R the
// rotation by theta), and W = (Fx, Fy, M) in N, N, N m. Both sizes are the
// same QP with the same semantics; the row count picks the overload.
// The motor torques are then tau = R T (R = diag(r_i)); that last step belongs
// to the controller, not to the allocator.
//
// Two implementations sit behind one interface:
//   * ExactAllocator: an exact active-set solver for small n (no tolerance on
//     the active set; the result satisfies the KKT conditions to round-off).
//   * IpoptAllocator: the same problem handed to Ipopt (interior point).
// They must agree; tests/test_allocator_*.cpp holds them to each other.
//
// No Ipopt header appears here: the Ipopt problem lives in src/.
#pragma once

#include <Eigen/Core>

#include <limits>
#include <memory>
#include <string>

namespace cddr {

/// Outcome of one allocation, independent of the solver behind it.
enum class AllocationStatus {
  Optimal,      ///< S T = W holds and every bound holds.
  Infeasible,   ///< No tensions in the bounds produce W; T is the closest
                ///< feasible choice (least ||S T - W||, then least ||T||).
  SolverFailed  ///< The solver stopped without an answer (iteration limit,
                ///< numerical trouble); T is the best it had, clamped to bounds.
};

std::string toString(AllocationStatus status);

/// True when per-cable bounds are usable by allocate(S, W, lower, upper):
/// same size, lower finite, upper not NaN and lower_i <= upper_i.
bool boundsUsable(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);

/// Tension bounds in N, the same for every cable.
struct TensionLimits {
  double min_N = 1.0;                                       ///< T_min >= 0
  double max_N = std::numeric_limits<double>::infinity();   ///< T_max > T_min
};

struct AllocationResult {
  Eigen::VectorXd tensions_N;    ///< T, size n
  AllocationStatus status = AllocationStatus::SolverFailed;
  double wrench_residual_N = 0;  ///< ||S T - W||
  int iterations = 0;            ///< solver iterations (active-set changes or
                                 ///< interior-point iterations)
  bool continued = false;        ///< found by continuing a nearby answer's
                                 ///< active set (allocate(S, W, near)), no solve
};

/// Interface of every tension allocator. Implementations are stateless between
/// calls (no warm start that would make results depend on call history; the
/// `near` overloads take their hint as an argument), so one object may be
/// shared by the plants and the controller.
class TensionAllocator {
 public:
  /// 3 x n: force rows and moment row, eq. (6) for a platform.
  using StructureMatrix3 = Eigen::Matrix<double, 3, Eigen::Dynamic>;

  virtual ~TensionAllocator() = default;
  /// S: 2 x n structure matrix (eq. 6), n >= 2; W: wrench in N.
  virtual AllocationResult allocate(const Eigen::Matrix<double, 2, Eigen::Dynamic>& S,
                                    const Eigen::Vector2d& W) const = 0;
  /// The same problem with per-call, per-cable bounds lower_i <= T_i <=
  /// upper_i (N) in place of limits() (which they need not respect: the
  /// caller intersects them). Used by the dynamic allocation of the
  /// controller, where motor torque limits map to tension bounds.
  /// Requirements: sizes n (else std::invalid_argument); lower finite,
  /// upper > -inf (may be +inf), lower_i <= upper_i; otherwise status
  /// SolverFailed (T = lower where finite).
  virtual AllocationResult allocate(const Eigen::Matrix<double, 2, Eigen::Dynamic>& S,
                                    const Eigen::Vector2d& W, const Eigen::VectorXd& lower,
                                    const Eigen::VectorXd& upper) const = 0;
  /// Rigid platform: S is 3 x n (force rows, moment row), W = (Fx, Fy, M)
  /// in N, N, N m; otherwise as the 2-row versions above (statuses, the
  /// Infeasible answer, bounds, exceptions). Overloads are chosen by the
  /// fixed row count, so a Matrix<double, 2, Dynamic> still gets the 2-row
  /// versions.
  virtual AllocationResult allocate(const StructureMatrix3& S, const Eigen::Vector3d& W) const = 0;
  virtual AllocationResult allocate(const StructureMatrix3& S, const Eigen::Vector3d& W,
                                    const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) const = 0;
  /// allocate(S, W) offered `near`: the answer to a nearby problem of the
  /// same cables and limits (the controller offers the start of the
  /// integrator step that an evaluation belongs to). The answer is
  /// allocate(S, W)'s to the solver's tolerance, whatever `near` is. An
  /// allocator whose solve is costly (Ipopt) first solves S T = W with
  /// near's bound cables held at their bounds and keeps that only if it meets
  /// every KKT condition without tolerance (free tensions strictly inside
  /// the box, bound multipliers of the right sign: the unique optimum of the
  /// strictly convex QP), marked `continued`; else it solves in full. The
  /// default, for allocators as cheap as that test (exact), solves.
  /// Continued answers are the optimum to the round-off of an R x R solve
  /// (allocator_continuation.hpp), a solved one to the solver's tolerance:
  /// which of the two an answer is depends on `near`, so the answers of a
  /// run may differ by that much with and without it. (A subclass that
  /// overrides some allocate overloads hides the others from its own
  /// scope: add `using TensionAllocator::allocate;`.)
  virtual AllocationResult allocate(const Eigen::Matrix<double, 2, Eigen::Dynamic>& S, const Eigen::Vector2d& W,
                                    const AllocationResult& near) const {
    (void)near;
    return allocate(S, W);
  }
  virtual AllocationResult allocate(const StructureMatrix3& S, const Eigen::Vector3d& W,
                                    const AllocationResult& near) const {
    (void)near;
    return allocate(S, W);
  }

  /// True when the `near` overloads can save work (Ipopt); false when they
  /// only solve (exact). Callers offer a near answer only then.
  virtual bool usesNear() const { return false; }

  virtual const TensionLimits& limits() const = 0;
  virtual std::string name() const = 0;
};

/// Throws std::invalid_argument when min_N < 0, max_N <= min_N or either is NaN.
std::unique_ptr<TensionAllocator> makeExactAllocator(const TensionLimits& limits);

/// Ipopt options that a user may want to change; defaults are tuned for the
/// small, well-scaled QPs of the paper.
struct IpoptSettings {
  double tolerance = 1e-10;   ///< Ipopt "tol"
  int max_iterations = 200;   ///< Ipopt "max_iter"
  /// Start Ipopt from the exact solver's optimum (pushed onto Ipopt's central
  /// path for a small barrier parameter, with matching multipliers) instead
  /// of the clamped least-norm point. Ipopt then only has to confirm the
  /// KKT conditions to `tolerance`, which on the paper's cases it does at
  /// the seed itself (iteration 0, no factorisation) instead of in ~8
  /// iterations; it still iterates to the true optimum if that seed is
  /// wrong. The seed is a function of (S, W) and the bounds only, so results
  /// still do not depend on call history (the `near` overloads' answers
  /// depend on their argument only to the solver's tolerance, see there).
  /// On by default (the scenario key allocator.ipopt_seed_from_exact takes
  /// this default): the same answers ~60x faster. Off, Ipopt starts cold and
  /// is independent of the exact solver (the cross-check of test_allocator);
  /// a `near` answer that certifies is still continued without Ipopt.
  bool seed_from_exact = true;
};

/// Throws std::invalid_argument on bad limits or settings.
std::unique_ptr<TensionAllocator> makeIpoptAllocator(const TensionLimits& limits,
                                                     const IpoptSettings& settings = {});

/// The allocators, by method.
enum class AllocatorMethod {
  Ipopt,  ///< makeIpoptAllocator
  Exact   ///< makeExactAllocator
};

/// The allocator of `method` (`ipopt` is used by Ipopt only).
std::unique_ptr<TensionAllocator> makeAllocator(AllocatorMethod method, const TensionLimits& limits,
                                                const IpoptSettings& ipopt = {});

}  // namespace cddr
