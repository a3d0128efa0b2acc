// Reference paths beyond the paper's circle: waypoints, polylines with
// speed profiles, lines-and-arcs paths (what G-code describes), Lissajous
// figures and sequences of any of these. Each supplies X_R, Xd_R and Xdd_R
// analytically (the feedforward of eq. 14 needs Xdd_R); none differentiates
// numerically. Units: m, s, m/s, m/s^2, m/s^3.
#pragma once

#include "cddr/trajectory.hpp"

#include <limits>
#include <memory>
#include <vector>

namespace cddr {

// ---------------------------------------------------------------- waypoints
enum class WaypointInterpolation {
  Cubic,        ///< C2 cubic spline through every point; zero velocity at the
                ///< first and last point (clamped ends); X, Xd, Xdd continuous
                ///< between them (Xdd steps from 0 to the spline's end
                ///< curvature at the first and last point)
  QuinticStop,  ///< minimum-jerk quintic per segment: at rest (zero velocity and
                ///< acceleration) at every point
  QuinticPass   ///< quintic per segment through the points with continuous
                ///< velocity and acceleration (the cubic spline's at the points),
                ///< at rest at the first and last point
};

struct WaypointParams {
  std::vector<Vec2> points_m;   ///< >= 2 points
  /// Arrival time at each point, s: strictly increasing, first 0, one per
  /// point. Empty: computed from the limits below, per segment of length d
  /// T = max(1.875 d / v_max, sqrt((10 / sqrt 3) d / a_max)) (the minimum-jerk
  /// quintic's peak speed 15/8 d / T and acceleration 10/sqrt(3) d / T^2,
  /// 10 / sqrt 3 = 5.7735...), so QuinticStop keeps both limits exactly;
  /// the other interpolations take the same times.
  std::vector<double> times_s;
  WaypointInterpolation interpolation = WaypointInterpolation::Cubic;
  double max_speed_mps = 0.5;          ///< > 0 when times_s is empty
  double max_acceleration_mps2 = 5.0;  ///< > 0 when times_s is empty
};

/// Throws std::invalid_argument naming the field and value: fewer than 2
/// points, non-finite values, times not strictly increasing or of the wrong
/// size or not starting at 0, missing limits when times are empty.
std::unique_ptr<Trajectory> makeWaypoints(const WaypointParams& params);

// --------------------------------------------------------- speed profiles
/// The speed along a path from rest to rest.
enum class SpeedProfile {
  Trapezoidal,  ///< constant acceleration, cruise, constant deceleration
  SCurve        ///< jerk-limited: seven phases of constant jerk (+j, 0, -j, 0, -j, 0, +j)
};

/// The defaults suit a bench-top robot of about a metre (the scenario's).
struct MotionLimits {
  double max_speed_mps = 0.5;          ///< > 0
  double max_acceleration_mps2 = 5.0;  ///< > 0
  double max_jerk_mps3 = 100.0;        ///< > 0 for SCurve (unused by Trapezoidal)
};

// ------------------------------------------------------- lines and arcs
/// One piece of a path: a straight line from start to end, or a circular
/// arc about center from start to end (start and end at the same distance
/// from center, to 1e-9 relative), counter-clockwise when ccw (G3) else
/// clockwise (G2); start == end (to 1e-9 m) on an arc is a full circle.
struct PathSegment {
  Vec2 start_m = Vec2::Zero();
  Vec2 end_m = Vec2::Zero();
  bool arc = false;
  Vec2 center_m = Vec2::Zero();
  bool ccw = true;
  /// Speed cap of this piece, m/s (a G-code feed rate); infinity: the
  /// path's max_speed only.
  double max_speed_mps = std::numeric_limits<double>::infinity();
};

struct PathParams {
  std::vector<PathSegment> segments;  ///< >= 1, each starting where the last ended (1e-9 m)
  SpeedProfile profile = SpeedProfile::SCurve;
  MotionLimits limits;
};

/// Traverses the segments one after another, each from rest to rest with
/// its own profile along its arc length. On an arc of radius R the vector
/// speed, acceleration (tangential and centripetal) and jerk are what must
/// stay within the limits, so the arc's profile uses reduced limits that
/// guarantee |Xd| <= v_max, |Xdd| <= a_max and |Xddd| <= j_max (SCurve) at
/// every instant. Throws std::invalid_argument naming the segment (1-based)
/// and the field.
std::unique_ptr<Trajectory> makePath(const PathParams& params);

struct LinesParams {
  std::vector<Vec2> points_m;  ///< polyline, >= 2 points, consecutive points distinct
  SpeedProfile profile = SpeedProfile::SCurve;
  MotionLimits limits;
  /// > 0: each corner is replaced by the tangent arc of this radius and the
  /// whole path is traversed without stopping, as one Trapezoidal profile
  /// (tangential acceleration a_max / sqrt 2, speed at most
  /// sqrt(a_max R / sqrt 2), so that |Xdd| <= a_max on the arcs). Needs
  /// profile Trapezoidal: a circular blend entered at speed steps the
  /// acceleration, which no jerk limit allows. 0: stop at every corner.
  double blend_radius_m = 0;
};

/// Throws std::invalid_argument naming the field and value (a blend radius
/// that does not fit a corner names the corner).
std::unique_ptr<Trajectory> makeLines(const LinesParams& params);

// ------------------------------------------------------------- Lissajous
/// X_R = center + (A_x sin(2 pi f_x tau + phase), A_y sin(2 pi f_y tau)) with
/// the time tau(t) ramped in smoothly over the first ramp_s (tau' goes 0 -> 1
/// as the quintic 10 s^3 - 15 s^4 + 6 s^5 of s = t / ramp_s) and out, the
/// mirror image, over the last ramp_s, so the path starts and ends at rest
/// (and can be followed in a sequence); tau = t - ramp_s / 2 between.
/// f_x = 2 f_y with phase 0 is a figure eight.
struct LissajousParams {
  Vec2 center_m = Vec2::Zero();
  Vec2 amplitude_m = Vec2(0.15, 0.1);
  Vec2 frequency_hz = Vec2(1.0, 0.5);
  double phase_rad = 0.0;
  double duration_s = 4.0;  ///< > 0 and >= 2 ramp_s (a ramp in and a ramp out)
  double ramp_s = 0.5;      ///< >= 0
};

std::unique_ptr<Trajectory> makeLissajous(const LissajousParams& params);

// ------------------------------------------------------------- sequences
/// The pieces one after another: piece k starts at the sum of the
/// durations before it. Throws std::invalid_argument when a piece does not
/// start where the one before ended (position, 1e-9 m) or with its
/// velocity (1e-9 m/s), naming the join (1-based) and both values. The join
/// compares the piece before at its duration() with the piece after at 0:
/// the types here give their one-sided values there (held only strictly
/// outside [0, duration()]), so a Lissajous without a ramp is refused
/// after a rest.
std::unique_ptr<Trajectory> makeSequence(std::vector<std::shared_ptr<const Trajectory>> pieces);

}  // namespace cddr
