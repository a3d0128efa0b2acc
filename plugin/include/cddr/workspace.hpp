// Wrench-feasible workspace of a planar CDDR (companion paper, Williams and
// Gallina 2001: "statics workspace"): the set of positions X at which every
// force of a given set can be produced by the cables, S(X) T = F with
// T_min <= T_i <= T_max. Decided with a TensionAllocator (the exact one is
// exact: Optimal = feasible, Infeasible = not). Data only; writing images or
// tables is the runner's job.
//
// A rigid platform (Robot::hasPlatform(), not momentless) adds the moment:
// at a pose q = (X, theta) the cables produce the wrench S(q) T = {F; M}
// (robot.hpp, "Rigid platform"; S is 3 x n), and a test wrench W is feasible
// when S(q) T = W - {m g + F_ext; 0} has a solution T_min <= T_i <= T_max
// (the 3-row allocation). The wrenches producible at q form the convex set
// S(q) [T_min, T_max]^n, so holding the vertices of a wrench set holds its
// whole convex hull: the test set {F_k; +-M} (testWrenches) stands for every
// force of the polygon of the F_k combined with every moment in [-M, M].
// Two maps follow:
//   * the wrench-feasible region at one orientation theta
//     (platformWorkspace, PlatformWorkspaceGrid::feasible), and
//   * the orientation range at each X: the largest r such that every
//     theta in [-r, r] is feasible (orientationRange), searched on a grid of
//     theta steps up to theta_max and refined by bisection.
// A pose counts only while the platform is in the frame: every attachment
// point P_i = X + R(theta) b_i strictly inside the anchor polygon (poseInside).
// With T_max = inf (and T_min >= 0) every wrench is feasible at q exactly when
// the columns of S(q) positively span R^3 (wrench closure); tests check the
// maps against that condition computed without an allocator.
#pragma once

#include "cddr/allocator.hpp"
#include "cddr/robot.hpp"

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace cddr {

/// A platform's wrench {Fx, Fy, M}: N, N, N m (the rows of S, eq. 6 generalised).
using Wrench = Eigen::Vector3d;

/// `count` forces of magnitude `magnitude_N`, directions 2 pi k / count from +x
/// (count = 4: +-x, +-y; count = 8 adds the diagonals).
std::vector<Vec2> forceDirections(int count, double magnitude_N);

struct WorkspaceGridParams {
  int nx = 101;                ///< grid points along x (>= 2), over the anchors' bounding box
  int ny = 101;                ///< grid points along y (>= 2)
  double margin_m = 1e-9;      ///< points closer than this to an edge count as outside
  std::vector<Vec2> forces_N;  ///< the force set F that the cables must produce (N)
  /// The constant load the cables must hold on top of each force, N: for a
  /// robot with weight and an environment force, -m g - F_ext. Every test
  /// wrench is forces_N[k] + static_load_N.
  Vec2 static_load_N = Vec2::Zero();
};

struct WorkspaceGrid {
  Vec2 min_m = Vec2::Zero();   ///< lower-left grid point
  Vec2 max_m = Vec2::Zero();   ///< upper-right grid point
  int nx = 0, ny = 0;
  /// Row-major, index j * nx + i for x = min.x + i dx, y = min.y + j dy.
  std::vector<Vec2> points_m;
  std::vector<char> inside;        ///< strictly inside the anchor polygon (margin)
  std::vector<char> feasible;      ///< inside and every force Optimal
  std::vector<int> forces_feasible;///< how many of the forces are Optimal (0 outside)
  int num_inside = 0;
  int num_feasible = 0;
  /// num_feasible / num_inside (0 when no point is inside).
  double feasibleFraction() const { return num_inside > 0 ? double(num_feasible) / num_inside : 0.0; }
  int index(int i, int j) const { return j * nx + i; }
};

/// True when every force in `forces_N`, plus `static_load_N`, is produced at
/// X within the allocator's limits. For the point mass and a momentless
/// platform; throws std::logic_error for a platform with moment arms (the
/// platform maps below are its).
bool wrenchFeasible(const Robot& robot, const TensionAllocator& allocator, const Vec2& X,
                    const std::vector<Vec2>& forces_N, const Vec2& static_load_N = Vec2::Zero());

/// The largest tension each cable can hold at rest under a motor torque
/// limit tau_max (N m): eq. (4) with beta_dot = beta_ddot = 0 leaves
/// tau_i = r_i T_i, so T_i <= tau_max / r_i (N; +inf for tau_max = +inf).
/// Throws std::invalid_argument for a tau_max that is NaN or <= 0.
Eigen::VectorXd torqueTensionCeilings(const Robot& robot, double tau_max_Nm);

/// `inner` with cable i also bounded above by max_tension_N[i] (N): every
/// allocate() solves inside [T_min, min(T_max, max_tension_N[i])], so the
/// maps below, given it, honour per-cable ceilings such as a torque limit's
/// (torqueTensionCeilings). A ceiling below T_min leaves no tension for that
/// cable: every wrench is then not Optimal. The problem's cable count must
/// be max_tension_N.size() (else std::invalid_argument).
std::unique_ptr<TensionAllocator> withTensionCeilings(std::shared_ptr<const TensionAllocator> inner,
                                                      Eigen::VectorXd max_tension_N);

/// The static load of a robot: what the cables must add to hold its weight
/// and the environment's force, -(m g + F_ext) (the force rows of
/// -Robot::knownWrench()), N.
Vec2 staticLoad(const Robot& robot);

/// Throws std::invalid_argument on nx, ny < 2 or an empty force set.
WorkspaceGrid wrenchFeasibleWorkspace(const Robot& robot, const TensionAllocator& allocator,
                                      const WorkspaceGridParams& params);

// ------------------------------------------------------------ rigid platform

/// Every force of `forces_N` with each moment of {+M, -M}, M = `moment_Nm`
/// (2 K wrenches), or with no moment when M = 0 (K wrenches). Throws
/// std::invalid_argument on an empty force set or M < 0 or not finite.
std::vector<Wrench> testWrenches(const std::vector<Vec2>& forces_N, double moment_Nm);

/// What the cables must add to hold a platform: {-(m g + F_ext); 0} =
/// -Robot::knownWrench() (the weight acts at the centre of mass: no moment).
Wrench staticWrench(const Robot& robot);

/// True when every attachment point P_i = X + R(theta) b_i of the pose lies
/// strictly inside the anchor polygon with at least `margin_m` to each edge
/// (for the point mass: X itself).
bool poseInside(const Robot& robot, const Vec2& X, double theta_rad, double margin_m = 0.0);

/// How many of `wrenches` (each plus `static_load`) the 3-row allocation at
/// q = (X, theta) produces within the allocator's limits (status Optimal;
/// Infeasible and SolverFailed count as not produced. With unbounded
/// tensions the exact allocator stops with SolverFailed when the tensions
/// needed pass ~1e6 N, within ~1e-6 rad of a closure boundary).
/// Does not look at poseInside. Throws std::logic_error for a robot without
/// a platform.
int platformWrenchesFeasible(const Robot& robot, const TensionAllocator& allocator, const Vec2& X, double theta_rad,
                             const std::vector<Wrench>& wrenches, const Wrench& static_load);

/// True when the pose is inside (poseInside with `margin_m`) and every
/// wrench, plus `static_load`, is produced at (X, theta); stops at the
/// first one that is not.
bool platformPoseFeasible(const Robot& robot, const TensionAllocator& allocator, const Vec2& X, double theta_rad,
                          const std::vector<Wrench>& wrenches, const Wrench& static_load, double margin_m = 0.0);

/// The theta search of orientationRange.
struct OrientationSearch {
  double theta_max_rad = M_PI / 2;   ///< the search covers [-theta_max, theta_max], (0, pi]
  double step_rad = M_PI / 180;      ///< grid step of theta, (0, theta_max]
  /// Halvings of the step in which the grid's first infeasible theta is
  /// refined (the boundary is then known to step / 2^bisections: 0.0078
  /// degrees for 1 degree and 7).
  int bisections = 7;
};

/// The orientations feasible at X around theta = 0 (platformPoseFeasible at
/// each theta): the connected range containing 0.
struct OrientationRange {
  bool feasible_at_zero = false;
  /// The largest t found with every theta in [0, t] feasible: the last
  /// feasible theta before the first infeasible one, on the grid
  /// k step (k = 1, 2, ..., up to theta_max), refined by bisection between
  /// the last feasible and the first infeasible grid theta; theta_max when
  /// the whole grid is feasible. -1 when theta = 0 is not feasible. An
  /// infeasible pocket narrower than the step between two feasible grid
  /// thetas is not seen.
  double positive_rad = -1;
  double negative_rad = -1;  ///< the same for [-t, 0] (a magnitude, >= 0, or -1)
  /// The largest r with [-r, r] feasible: min(positive, negative); -1 when
  /// theta = 0 is not.
  double symmetric_rad() const { return positive_rad < negative_rad ? positive_rad : negative_rad; }
};

/// Throws std::invalid_argument on a bad search (naming the field and value).
OrientationRange orientationRange(const Robot& robot, const TensionAllocator& allocator, const Vec2& X,
                                  const std::vector<Wrench>& wrenches, const Wrench& static_load,
                                  const OrientationSearch& search, double margin_m = 0.0);

struct PlatformWorkspaceParams {
  int nx = 101;                      ///< grid points along x (>= 2), over the anchors' bounding box
  int ny = 101;                      ///< grid points along y (>= 2)
  double margin_m = 1e-9;            ///< edge margin of X and of every attachment point
  std::vector<Wrench> wrenches;      ///< the test wrench set (testWrenches)
  Wrench static_load = Wrench::Zero();  ///< added to every test wrench (staticWrench)
  double theta_rad = 0.0;            ///< orientation of the feasible map
  bool orientation_range = true;     ///< also map orientationRange at every inside X
  OrientationSearch search;
};

struct PlatformWorkspaceGrid {
  /// The feasible map at params.theta_rad, in the point-mass layout: inside
  /// = X inside the anchor polygon; feasible = the pose is inside and every
  /// wrench is feasible; forces_feasible = how many wrenches are feasible
  /// (0 where the pose is not inside); the fraction is feasible / inside.
  WorkspaceGrid at_theta;
  std::vector<char> pose_inside;     ///< every attachment point inside at params.theta_rad
  int num_pose_inside = 0;
  /// Per grid point (empty without params.orientation_range): the range
  /// at X (positive_rad = negative_rad = -1 outside the polygon).
  std::vector<OrientationRange> range;
  /// Inside points where theta = 0 is feasible (the range is defined).
  int num_range_defined = 0;
};

/// Throws std::invalid_argument on nx, ny < 2, an empty wrench set or a bad
/// search, std::logic_error for a robot without a platform.
PlatformWorkspaceGrid platformWorkspace(const Robot& robot, const TensionAllocator& allocator,
                                        const PlatformWorkspaceParams& params);

}  // namespace cddr
