// Strict loading of scenario files, phase 4 (loader.hpp): the model built
// once from the loaded scenario (its path files read, the robot, the
// trajectory and the controller made), and the checks that the built
// objects answer (the reference against the frame and the drums).
#include "loader.hpp"
#include "scenario_yaml.hpp"

#include "path_files.hpp"
#include "scenario_text.hpp"

#include <cddr/geometry.hpp>
#include <cddr/preflight.hpp>

#include <atomic>
#include <cmath>
#include <limits>
#include <sstream>

namespace cddr::scenario {

using text::shortNumber;
using text::shortPoint;
namespace k = keys;

namespace {

std::atomic<long> g_controllers{0};

/// The reference path is checked against the frame and the drums where it
/// moves at most this far between two checked points, m (as the drum check
/// of a path drawn by hand would be).
constexpr double kReferenceSpacing_m = 1e-3;

/// The time a suggested duration leaves after the path's end for the
/// tracking error to settle, s.
constexpr double kSettle_s = 0.5;

/// The section of a key ("robot" of robot.mass).
std::string sectionOf(const std::string& key) { return tree::split(key).front(); }

/// The key that draws a trajectory's path, for messages about the path.
std::string pathKey(const TrajectorySpec& t) {
  switch (t.type) {
    case TrajectoryType::Circle: return k::trajectory::radius;
    case TrajectoryType::Hold: return k::trajectory::center;
    case TrajectoryType::Waypoints:
    case TrajectoryType::Lines: return k::trajectory::points;
    case TrajectoryType::Lissajous: return k::trajectory::amplitude;
    case TrajectoryType::File:
    case TrajectoryType::Gcode: return k::trajectory::file;
    case TrajectoryType::Sequence: return k::trajectory::segments;
  }
  return k::trajectory::type;
}

}  // namespace

long controllersBuilt() { return g_controllers.load(); }

void Loader::resolveRobot(Scenario& s) const {
  RobotParams& r = s.robot;
  r.anchors_m = s.frame.anchors_m.empty() ? regularPolygonAnchors(s.frame.cables, s.frame.side_m) : s.frame.anchors_m;
  const std::size_t n = r.anchors_m.size();
  r.pulleys.assign(n, s.pulley);
  for (std::size_t i = 0; i < n && i < s.wraps.size(); ++i) r.pulleys[i].wrap = s.wraps[i];
  r.platform.reset();
  if (!s.platform.attachments_m.empty()) r.platform = s.platform;
}

/// Reads the path files of `s` (its trajectory's, or its pieces') into their
/// parameter sets; false (with the errors reported) when one cannot be used.
bool Loader::readPathFile(Scenario& s) {
  bool ok = true;
  const std::vector<Vec2>& A = s.robot.anchors_m;
  const double margin = frameMargin(A);
  const std::string polygon = polygonName(s.frame);
  auto read = [&](TrajectorySpec& t, const std::string& key) {
    // The file's first point outside the frame, for the reference check's
    // message (which names a time, not the file's line).
    auto firstOutside = [&](const std::vector<Vec2>& points, const std::vector<int>& lines) {
      for (std::size_t i = 0; i < points.size() && i < lines.size(); ++i)
        if (pathPointOutside_.empty() && !outsideProblem(A, points[i], margin, "", polygon).empty()) {
          pathPointOutside_ = " (" + yaml::printable(t.source_file, kMaxShownPath) + ":" + std::to_string(lines[i]) +
                              " holds " + shortPoint(points[i]) + ", outside the frame)";
          return;
        }
    };
    try {
      if (t.type == TrajectoryType::File) {
        const SampledPath path = readPathCsv(t.source_file);
        t.samples = WaypointParams{};
        t.samples.points_m = path.points_m;
        t.samples.times_s = path.t_s;
        t.samples.interpolation = WaypointInterpolation::Cubic;
        firstOutside(path.points_m, path.lines);
      } else if (t.type == TrajectoryType::Gcode) {
        std::vector<int> lines;
        t.gcode.segments = readGcode(t.source_file, t.gcode_origin_m, &lines);
        std::vector<Vec2> ends;
        for (const PathSegment& seg : t.gcode.segments) ends.push_back(seg.end_m);
        firstOutside(ends, lines);
      }
    } catch (const std::runtime_error& e) {
      valueError(key, e.what(), text::quoted(t.source_file));
      ok = false;
    }
  };
  TrajectorySpec& t = s.trajectory;
  if (t.type == TrajectoryType::Sequence) {
    for (std::size_t i = 0; i < t.pieces.size(); ++i)
      read(t.pieces[i], itemPath(k::trajectory::segments, i + 1) + "." + tree::split(k::trajectory::file).back());
  } else {
    read(t, k::trajectory::file);
  }
  return ok;
}

Model Loader::build(Scenario s) {
  if (!readPathFile(s)) flush();
  Model m;
  const std::string robotSection = sectionOf(k::robot::mass), trajectorySection = sectionOf(k::trajectory::type),
                    controllerSection = sectionOf(k::controller::kp);
  try {
    m.robot = std::make_shared<const Robot>(s.robot);
  } catch (const std::invalid_argument& e) {
    error(robotSection, markOf(robotSection), e.what(), "");
    flush();
  }
  // The trajectory's own checks (a blend radius that does not fit a corner,
  // the joins of a sequence): its keys are valid one by one. A hold at the
  // top level lasts the run.
  TrajectorySpec top = s.trajectory;
  if (top.type == TrajectoryType::Hold) top.hold.duration_s = s.simulation.duration_s;
  try {
    m.trajectory = makeTrajectory(top, m.robot->hasPlatform());
  } catch (const std::invalid_argument& e) {
    const std::string key = top.type == TrajectoryType::Sequence ? k::trajectory::segments : trajectorySection;
    error(key, markOf(key), e.what(), "");
    flush();
  }
  try {
    m.controller = std::make_shared<const CartesianController>(
        m.robot, m.trajectory, makeAllocator(s.allocator.method, s.allocator.limits, s.allocator.ipopt), s.controller);
    ++g_controllers;
  } catch (const std::invalid_argument& e) {
    error(controllerSection, markOf(controllerSection), e.what(), "");
    flush();
  }
  // A path that outlasts the run is drawn only in part: say so (a hold lasts the run).
  if (top.type != TrajectoryType::Hold && m.trajectory->duration() > s.simulation.duration_s * (1 + 1e-12)) {
    const double path = m.trajectory->duration();
    s.notes.push_back(where(k::simulation::duration, markOf(k::simulation::duration)) + "the path takes " +
                      shortNumber(path) + " s but the run lasts " + shortNumber(s.simulation.duration_s) +
                      " s: it ends before the path does (`" + k::simulation::duration + ": " +
                      shortNumber(path + kSettle_s) + "` runs the whole path and " + shortNumber(kSettle_s) +
                      " s after it)");
  }
  m.scenario = std::move(s);
  checkReference(m);
  flush();
  return m;
}

/// The reference, sampled from the trajectory itself over the run and the
/// whole path, against
/// the frame (kMarginFraction of the longest edge inside every edge, as the
/// keys' own points) and, for tangent exits, the drums (each attachment
/// outside its drum, at the reference's pose).
void Loader::checkReference(const Model& m) {
  const Scenario& s = m.scenario;
  const Robot& robot = *m.robot;
  const std::vector<Vec2>& A = s.robot.anchors_m;
  const double margin = frameMargin(A);
  const std::string polygon = polygonName(s.frame);
  // The key that draws the path at time t: a sequence's piece, else the path's.
  std::vector<double> pieceEnds;
  if (s.trajectory.type == TrajectoryType::Sequence) {
    double end = 0;
    for (const TrajectorySpec& piece : s.trajectory.pieces) pieceEnds.push_back(end += makeTrajectory(piece)->duration());
  }
  auto keyAt = [&](double t) {
    if (pieceEnds.empty()) return pathKey(s.trajectory);
    std::size_t i = 0;
    while (i + 1 < pieceEnds.size() && t > pieceEnds[i]) ++i;
    return itemPath(k::trajectory::segments, i + 1);
  };
  const std::string drum = " (" + k::robot::pulley::exit + ": " +
                           choiceName(pulleyExits(), k::robot::pulley::exit, Exit::Tangent) + ", drums of radius " +
                           shortNumber(s.pulley.radius_m) + " m centred on the anchors)";
  // The whole path, even where the run stops before its end (a run may be
  // made longer; the path is the user's drawing of where the robot goes).
  const double until = std::max(s.simulation.duration_s, m.trajectory->duration());
  long visited = 0;
  visitReference(*m.trajectory, until, 1e-3, kReferenceSpacing_m,
                 [&](double t, const Reference& ref) {
                   if (++visited % 4096 == 0 && loadInterrupted())
                     throw LoadInterrupted("loading interrupted while checking the reference at t = " +
                                           shortNumber(t) + " s");
                   if (insideDistance(A, ref.X) < margin) {  // the message is built only for a point outside
                     const std::string when = "the reference at t = " + shortNumber(t) + " s, X_R =";
                     valueError(keyAt(t), outsideProblem(A, ref.X, margin, when, polygon) + pathPointOutside_,
                                shortPoint(ref.X));
                     return false;
                   }
                   if (!robot.hasTangentExits()) return true;
                   const VecQ q = robot.pose(ref.X, ref.theta);
                   for (int i = 0; i < robot.numCables(); ++i) {
                     const CableExit& e = robot.cableExit(i);
                     if (e.exit != Exit::Tangent) continue;
                     const Vec2 P = robot.attachmentPoint(q, i);
                     const double d = (P - e.centre_m).norm();
                     if (d > e.radius_m) continue;
                     std::ostringstream msg;
                     msg << "the reference path enters the drum of " << anchorName(i) << " " << shortPoint(e.centre_m)
                         << ": at t = " << shortNumber(t) << " s ";
                     if (robot.hasPlatform() && s.platform.attachments_m[i].norm() > 0)
                       msg << "with the platform at X = " << shortPoint(ref.X) << " m, cable " << i + 1
                           << "'s attachment (b = " << shortPoint(s.platform.attachments_m[i]) << " m) is";
                     else
                       msg << "the end effector at X = " << shortPoint(ref.X) << " m is";
                     msg << " " << shortNumber(d) << " m from the drum's centre; the cable can leave the drum "
                         << "tangentially only for a point outside it (keep the path further from the anchor, or use "
                            "a smaller radius)"
                         << drum;
                     valueError(keyAt(t), msg.str(), shortPoint(ref.X));
                     return false;
                   }
                   return true;
                 });
}

// ------------------------------------------------------------------- model

namespace {
std::function<bool()>& loadInterrupt() {
  static std::function<bool()> stop;
  return stop;
}
}  // namespace

void setLoadInterrupt(std::function<bool()> stop) { loadInterrupt() = std::move(stop); }
bool loadInterrupted() { return loadInterrupt() && loadInterrupt()(); }

std::unique_ptr<Plant> Model::makePlant() const {
  return cddr::makePlant(controller, scenario.plant, scenario.simulation.accuracy);
}

SimbodyIntegrator Model::integrator() const {
  return resolvedIntegrator(scenario.plant, *controller, scenario.simulation.accuracy);
}

std::string plantName(const Model& m) { return choiceName(plantModels(), k::simulation::model, m.scenario.plant.model); }

std::string integratorName(const Model& m) {
  if (m.scenario.plant.model == PlantModel::Reduced) return "dormand_prince";
  return choiceName(integrators(), k::simulation::integrator, std::optional<SimbodyIntegrator>(m.integrator()));
}

}  // namespace cddr::scenario
