#include "cddr/workspace.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>
#include <memory>
#include <stdexcept>
#include <string>

namespace cddr {

std::vector<Vec2> forceDirections(int count, double magnitude_N) {
  if (count < 1) throw std::invalid_argument("workspace: force count = " + std::to_string(count) + " must be >= 1");
  std::vector<Vec2> forces;
  for (int k = 0; k < count; ++k) {
    const double angle = 2.0 * M_PI * k / count;
    forces.emplace_back(magnitude_N * std::cos(angle), magnitude_N * std::sin(angle));
  }
  return forces;
}

namespace {
int countFeasible(const Robot& robot, const TensionAllocator& allocator, const Vec2& X,
                  const std::vector<Vec2>& forces, const Vec2& load) {
  if (robot.hasPlatform() && !robot.momentless())
    throw std::logic_error("workspace: the force maps are the point mass's (or a momentless platform's); "
                           "a platform with moment arms needs the platform maps");
  const Mat2N S = robot.structureMatrix(robot.pose(X)).topRows<2>();
  int ok = 0;
  for (const Vec2& F : forces)
    if (allocator.allocate(S, F + load).status == AllocationStatus::Optimal) ++ok;
  return ok;
}
}  // namespace

Eigen::VectorXd torqueTensionCeilings(const Robot& robot, double tau_max_Nm) {
  if (!(tau_max_Nm > 0))
    throw std::invalid_argument("workspace: tau_max = " + std::to_string(tau_max_Nm) + " N m must be > 0");
  return (tau_max_Nm / robot.radii().array()).matrix();  // T_i <= tau_max / r_i (eq. 4 at rest)
}

namespace {
/// TensionAllocator with per-cable ceilings (withTensionCeilings).
class CeilingAllocator final : public TensionAllocator {
 public:
  CeilingAllocator(std::shared_ptr<const TensionAllocator> inner, Eigen::VectorXd max_tension_N)
      : m_inner(std::move(inner)), m_max(std::move(max_tension_N)) {
    if (!m_inner) throw std::invalid_argument("withTensionCeilings: no allocator");
    for (Eigen::Index i = 0; i < m_max.size(); ++i)
      if (std::isnan(m_max[i]))
        throw std::invalid_argument("withTensionCeilings: the ceiling of cable " + std::to_string(i + 1) + " is NaN");
  }
  using TensionAllocator::allocate;
  AllocationResult allocate(const Eigen::Matrix<double, 2, Eigen::Dynamic>& S, const Eigen::Vector2d& W) const override {
    const auto [lo, hi] = bounds(S.cols());
    return m_inner->allocate(S, W, lo, hi);
  }
  AllocationResult allocate(const Eigen::Matrix<double, 2, Eigen::Dynamic>& S, const Eigen::Vector2d& W,
                            const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) const override {
    return m_inner->allocate(S, W, lower, upper.cwiseMin(ceilings(S.cols())));
  }
  AllocationResult allocate(const StructureMatrix3& S, const Eigen::Vector3d& W) const override {
    const auto [lo, hi] = bounds(S.cols());
    return m_inner->allocate(S, W, lo, hi);
  }
  AllocationResult allocate(const StructureMatrix3& S, const Eigen::Vector3d& W, const Eigen::VectorXd& lower,
                            const Eigen::VectorXd& upper) const override {
    return m_inner->allocate(S, W, lower, upper.cwiseMin(ceilings(S.cols())));
  }
  const TensionLimits& limits() const override { return m_inner->limits(); }
  std::string name() const override { return m_inner->name(); }

 private:
  const Eigen::VectorXd& ceilings(Eigen::Index n) const {
    if (n != m_max.size())
      throw std::invalid_argument("withTensionCeilings: " + std::to_string(n) + " cables, but " +
                                  std::to_string(m_max.size()) + " ceilings");
    return m_max;
  }
  std::pair<Eigen::VectorXd, Eigen::VectorXd> bounds(Eigen::Index n) const {
    const TensionLimits& l = m_inner->limits();
    return {Eigen::VectorXd::Constant(n, l.min_N), ceilings(n).cwiseMin(l.max_N)};
  }
  std::shared_ptr<const TensionAllocator> m_inner;
  Eigen::VectorXd m_max;
};
}  // namespace

std::unique_ptr<TensionAllocator> withTensionCeilings(std::shared_ptr<const TensionAllocator> inner,
                                                      Eigen::VectorXd max_tension_N) {
  return std::make_unique<CeilingAllocator>(std::move(inner), std::move(max_tension_N));
}

Vec2 staticLoad(const Robot& robot) { return -robot.knownWrench().head<2>(); }

bool wrenchFeasible(const Robot& robot, const TensionAllocator& allocator, const Vec2& X,
                    const std::vector<Vec2>& forces_N, const Vec2& static_load_N) {
  return countFeasible(robot, allocator, X, forces_N, static_load_N) == static_cast<int>(forces_N.size());
}

namespace {
/// The grid over the anchors' bounding box (row-major, x fastest), with
/// every flag and count zero.
WorkspaceGrid emptyGrid(const Robot& robot, int nx, int ny) {
  if (nx < 2 || ny < 2)
    throw std::invalid_argument("workspace: grid " + std::to_string(nx) + " x " + std::to_string(ny) +
                                " needs at least 2 x 2 points");
  WorkspaceGrid grid;
  grid.nx = nx;
  grid.ny = ny;
  const auto& A = robot.params().anchors_m;
  grid.min_m = grid.max_m = A[0];
  for (const Vec2& a : A) {
    grid.min_m = grid.min_m.cwiseMin(a);
    grid.max_m = grid.max_m.cwiseMax(a);
  }
  const Vec2 step((grid.max_m.x() - grid.min_m.x()) / (grid.nx - 1),
                  (grid.max_m.y() - grid.min_m.y()) / (grid.ny - 1));
  const int total = grid.nx * grid.ny;
  grid.points_m.resize(total);
  grid.inside.assign(total, 0);
  grid.feasible.assign(total, 0);
  grid.forces_feasible.assign(total, 0);
  for (int j = 0; j < grid.ny; ++j)
    for (int i = 0; i < grid.nx; ++i) grid.points_m[grid.index(i, j)] = grid.min_m + Vec2(i * step.x(), j * step.y());
  return grid;
}
}  // namespace

WorkspaceGrid wrenchFeasibleWorkspace(const Robot& robot, const TensionAllocator& allocator,
                                      const WorkspaceGridParams& params) {
  WorkspaceGrid grid = emptyGrid(robot, params.nx, params.ny);
  if (params.forces_N.empty()) throw std::invalid_argument("workspace: the force set is empty");
  const int nf = static_cast<int>(params.forces_N.size());
  for (size_t k = 0; k < grid.points_m.size(); ++k) {
    const Vec2& X = grid.points_m[k];
    if (!robot.isInside(X, params.margin_m)) continue;
    grid.inside[k] = 1;
    ++grid.num_inside;
    grid.forces_feasible[k] = countFeasible(robot, allocator, X, params.forces_N, params.static_load_N);
    if (grid.forces_feasible[k] == nf) {
      grid.feasible[k] = 1;
      ++grid.num_feasible;
    }
  }
  return grid;
}

// ------------------------------------------------------------ rigid platform

std::vector<Wrench> testWrenches(const std::vector<Vec2>& forces_N, double moment_Nm) {
  if (forces_N.empty()) throw std::invalid_argument("workspace: the force set is empty");
  if (!(moment_Nm >= 0) || !std::isfinite(moment_Nm))
    throw std::invalid_argument("workspace: test moment = " + std::to_string(moment_Nm) +
                                " N m must be finite and >= 0");
  std::vector<Wrench> wrenches;
  for (const Vec2& F : forces_N) {
    if (moment_Nm == 0) {
      wrenches.emplace_back(F.x(), F.y(), 0.0);
      continue;
    }
    wrenches.emplace_back(F.x(), F.y(), moment_Nm);
    wrenches.emplace_back(F.x(), F.y(), -moment_Nm);
  }
  return wrenches;
}

Wrench staticWrench(const Robot& robot) {
  const Vec2 F = robot.knownWrench().head<2>();
  return Wrench(0.0 - F.x(), 0.0 - F.y(), 0.0);  // 0.0 - 0.0 = +0: no "-0" in the outputs
}

bool poseInside(const Robot& robot, const Vec2& X, double theta_rad, double margin_m) {
  if (!robot.hasPlatform()) return robot.isInside(X, margin_m);
  const VecQ q = robot.pose(X, theta_rad);
  for (int i = 0; i < robot.numCables(); ++i)
    if (!robot.isInside(robot.attachmentPoint(q, i), margin_m)) return false;
  return true;
}

namespace {
using StructureMatrix3 = TensionAllocator::StructureMatrix3;

StructureMatrix3 platformStructure(const Robot& robot, const Vec2& X, double theta_rad) {
  if (!robot.hasPlatform()) throw std::logic_error("workspace: the platform maps need a robot with a platform");
  return robot.structureMatrix(robot.pose(X, theta_rad));  // 3 x n, eq. (6) generalised
}

bool producible(const TensionAllocator& allocator, const StructureMatrix3& S, const Wrench& W) {
  return allocator.allocate(S, W).status == AllocationStatus::Optimal;
}
}  // namespace

int platformWrenchesFeasible(const Robot& robot, const TensionAllocator& allocator, const Vec2& X, double theta_rad,
                             const std::vector<Wrench>& wrenches, const Wrench& static_load) {
  const StructureMatrix3 S = platformStructure(robot, X, theta_rad);
  int ok = 0;
  for (const Wrench& W : wrenches)
    if (producible(allocator, S, W + static_load)) ++ok;
  return ok;
}

bool platformPoseFeasible(const Robot& robot, const TensionAllocator& allocator, const Vec2& X, double theta_rad,
                          const std::vector<Wrench>& wrenches, const Wrench& static_load, double margin_m) {
  if (!poseInside(robot, X, theta_rad, margin_m)) return false;
  const StructureMatrix3 S = platformStructure(robot, X, theta_rad);
  for (const Wrench& W : wrenches)
    if (!producible(allocator, S, W + static_load)) return false;
  return true;
}

namespace {
void requireSearch(const OrientationSearch& s) {
  auto deg = [](double rad) { return std::to_string(rad * 180 / M_PI); };
  if (!(s.theta_max_rad > 0) || !(s.theta_max_rad <= M_PI))
    throw std::invalid_argument("workspace: orientation search theta_max = " + deg(s.theta_max_rad) +
                                " deg must be in (0, 180]");
  if (!(s.step_rad > 0) || !(s.step_rad <= s.theta_max_rad))
    throw std::invalid_argument("workspace: orientation search step = " + deg(s.step_rad) +
                                " deg must be in (0, theta_max = " + deg(s.theta_max_rad) + "]");
  if (s.bisections < 0 || s.bisections > 40)
    throw std::invalid_argument("workspace: orientation search bisections = " + std::to_string(s.bisections) +
                                " must be in [0, 40]");
}

/// One side of orientationRange (sign = +1 or -1), given that theta = 0 is
/// feasible: march k step outwards to the first infeasible theta, then
/// bisect between it and the last feasible one.
double rangeOneSide(const std::function<bool(double)>& feasible, double sign, const OrientationSearch& s) {
  double good = 0.0;
  for (int k = 1;; ++k) {
    const double t = std::min(k * s.step_rad, s.theta_max_rad);
    if (!feasible(sign * t)) {
      double bad = t;
      for (int b = 0; b < s.bisections; ++b) {
        const double mid = 0.5 * (good + bad);
        (feasible(sign * mid) ? good : bad) = mid;
      }
      return good;
    }
    good = t;
    if (t >= s.theta_max_rad) return s.theta_max_rad;
  }
}
}  // namespace

OrientationRange orientationRange(const Robot& robot, const TensionAllocator& allocator, const Vec2& X,
                                  const std::vector<Wrench>& wrenches, const Wrench& static_load,
                                  const OrientationSearch& search, double margin_m) {
  requireSearch(search);
  const auto feasible = [&](double theta) {
    return platformPoseFeasible(robot, allocator, X, theta, wrenches, static_load, margin_m);
  };
  OrientationRange r;
  r.feasible_at_zero = feasible(0.0);
  if (!r.feasible_at_zero) return r;
  r.positive_rad = rangeOneSide(feasible, +1.0, search);
  r.negative_rad = rangeOneSide(feasible, -1.0, search);
  return r;
}

PlatformWorkspaceGrid platformWorkspace(const Robot& robot, const TensionAllocator& allocator,
                                        const PlatformWorkspaceParams& params) {
  PlatformWorkspaceGrid out;
  out.at_theta = emptyGrid(robot, params.nx, params.ny);
  if (params.wrenches.empty()) throw std::invalid_argument("workspace: the wrench set is empty");
  if (params.orientation_range) requireSearch(params.search);
  if (!robot.hasPlatform()) throw std::logic_error("workspace: the platform maps need a robot with a platform");
  WorkspaceGrid& g = out.at_theta;
  const int total = static_cast<int>(g.points_m.size());
  const int nw = static_cast<int>(params.wrenches.size());
  out.pose_inside.assign(total, 0);
  if (params.orientation_range) out.range.assign(total, OrientationRange{});
  for (int k = 0; k < total; ++k) {
    const Vec2& X = g.points_m[k];
    if (!robot.isInside(X, params.margin_m)) continue;
    g.inside[k] = 1;
    ++g.num_inside;
    if (poseInside(robot, X, params.theta_rad, params.margin_m)) {
      out.pose_inside[k] = 1;
      ++out.num_pose_inside;
      g.forces_feasible[k] =
          platformWrenchesFeasible(robot, allocator, X, params.theta_rad, params.wrenches, params.static_load);
      if (g.forces_feasible[k] == nw) {
        g.feasible[k] = 1;
        ++g.num_feasible;
      }
    }
    if (params.orientation_range) {
      out.range[k] = orientationRange(robot, allocator, X, params.wrenches, params.static_load, params.search,
                                      params.margin_m);
      if (out.range[k].feasible_at_zero) ++out.num_range_defined;
    }
  }
  return out;
}

}  // namespace cddr
