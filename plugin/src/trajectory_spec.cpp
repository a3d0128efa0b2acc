#include "cddr/trajectory_spec.hpp"

#include <utility>

namespace cddr {
namespace {

/// A sampled path: the spline through its samples, with no markers (its
/// samples are dense readings of a path, not points a user placed).
class Sampled final : public Trajectory {
 public:
  explicit Sampled(std::shared_ptr<const Trajectory> path) : m_path(std::move(path)) {}
  Reference at(double t_s) const override { return m_path->at(t_s); }
  double duration() const override { return m_path->duration(); }

 private:
  std::shared_ptr<const Trajectory> m_path;
};

}  // namespace

std::shared_ptr<const Trajectory> makeTrajectory(const TrajectorySpec& spec, bool oriented) {
  std::shared_ptr<const Trajectory> path;
  switch (spec.type) {
    case TrajectoryType::Circle: path = makeCircle(spec.circle); break;
    case TrajectoryType::Hold: path = makeHold(spec.hold.point_m, spec.hold.duration_s); break;
    case TrajectoryType::Waypoints: path = makeWaypoints(spec.waypoints); break;
    case TrajectoryType::Lines: path = makeLines(spec.lines); break;
    case TrajectoryType::Lissajous: path = makeLissajous(spec.lissajous); break;
    case TrajectoryType::File: path = std::make_shared<Sampled>(makeWaypoints(spec.samples)); break;
    case TrajectoryType::Gcode: path = makePath(spec.gcode); break;
    case TrajectoryType::Sequence: {
      std::vector<std::shared_ptr<const Trajectory>> pieces;
      for (const TrajectorySpec& piece : spec.pieces) pieces.push_back(makeTrajectory(piece));
      path = makeSequence(std::move(pieces));
      break;
    }
  }
  return oriented ? std::shared_ptr<const Trajectory>(withOrientation(path, spec.orientation)) : path;
}

}  // namespace cddr
