// A reference trajectory as a value: which kind of path, and the library's
// own parameters of that kind (trajectory.hpp, paths.hpp), so that a caller
// (the scenario loader, a test, a script) can hold "this trajectory" and
// build it with one call. Units as in the parameter structs: m, s, rad.
#pragma once

#include "cddr/paths.hpp"
#include "cddr/trajectory.hpp"

#include <memory>
#include <string>
#include <vector>

namespace cddr {

enum class TrajectoryType {
  Circle,     ///< makeCircle(circle)
  Hold,       ///< makeHold(hold.point_m, hold.duration_s)
  Waypoints,  ///< makeWaypoints(waypoints)
  Lines,      ///< makeLines(lines)
  Lissajous,  ///< makeLissajous(lissajous)
  File,       ///< makeWaypoints(samples): a sampled path (t, x, y rows) through a C2 cubic
              ///< spline; its samples are not markers()
  Gcode,      ///< makePath(gcode): the moves of a G-code program
  Sequence    ///< makeSequence of the pieces, one after another
};

/// X_R = point_m for duration_s (a hold inside a sequence lasts that long;
/// like every trajectory it holds its end point for ever after).
struct HoldParams {
  Vec2 point_m = Vec2::Zero();
  double duration_s = 4.0;  ///< s, >= 0
};

/// One trajectory: `type` says which of the parameter sets below is built;
/// the others are kept as they are (a caller may switch `type`).
struct TrajectorySpec {
  TrajectoryType type = TrajectoryType::Circle;
  CircleParams circle;
  HoldParams hold;
  WaypointParams waypoints;
  LinesParams lines;
  LissajousParams lissajous;
  /// File: the samples as waypoints at their times (interpolation Cubic).
  WaypointParams samples;
  /// Gcode: the program's moves in the robot's frame, and the profile and
  /// limits they are traversed with.
  PathParams gcode;
  /// Gcode: where the program's origin (0, 0) lies in the robot's frame, m
  /// (the moves in `gcode` are already placed there).
  Vec2 gcode_origin_m = Vec2::Zero();
  /// File and Gcode: the file the points were read from, for the record
  /// (the library reads no files; the scenario loader fills `samples` and
  /// `gcode` from it).
  std::string source_file;
  /// Sequence: the pieces (none of them a sequence).
  std::vector<TrajectorySpec> pieces;
  /// A platform's orientation reference beside the path (makeTrajectory's
  /// `oriented`), of the whole trajectory.
  OrientationParams orientation;
};

/// The trajectory of `spec`; with `oriented`, withOrientation(path,
/// spec.orientation) (a platform's theta_R). Throws std::invalid_argument
/// from the parameter sets' own checks (naming the field and value).
std::shared_ptr<const Trajectory> makeTrajectory(const TrajectorySpec& spec, bool oriented = false);

}  // namespace cddr
