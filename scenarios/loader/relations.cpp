// Strict loading of scenario files, phase 3 (loader.hpp): the checks that
// relate keys to each other, on values that are each valid.
#include "loader.hpp"
#include "run_files.hpp"
#include "scenario_schema.hpp"

#include "scenario_text.hpp"
#include "scenario_yaml.hpp"

#include <cddr/geometry.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

namespace cddr::scenario {

using text::formatNumber;
using text::formatPoint;
using text::formatPoints;
using text::shortNumber;
using text::shortPoint;
using yaml::shown;
namespace k = keys;

YAML::Mark Loader::markOf(const std::string& path) const {
  auto e = lookup(path);
  return e ? e->key.Mark() : YAML::Mark::null_mark();
}

YAML::Mark Loader::anchorMark(std::size_t i) const {
  auto e = lookup(k::robot::anchors);
  if (!e) return YAML::Mark::null_mark();
  if (e->value.IsSequence() && i < e->value.size() && e->value[i].Mark().line >= 0) return e->value[i].Mark();
  return e->key.Mark();
}

std::string Loader::anchorsFound(const std::vector<Vec2>& A) const {
  auto e = lookup(k::robot::anchors);
  return e ? shown(e->value) : formatPoints(A);
}

void Loader::anchorError(std::size_t i, const std::string& problem, const Vec2& p) {
  auto e = lookup(k::robot::anchors);
  const bool written = e && e->value.IsSequence() && i < e->value.size();
  error(anchorPath(i), anchorMark(i), problem, written ? shown(e->value[i]) : formatPoint(p));
}

/// The explicit anchors must be a convex polygon listed counter-clockwise
/// (the plugin's checkConvexPolygon decides; this says it in the file's terms).
bool Loader::checkAnchorPolygon(const std::vector<Vec2>& A) {
  using Problem = PolygonCheck::Problem;
  // Bounded first: beyond it the polygon's arithmetic overflows (two
  // anchors 1e300 apart "coincide").
  for (std::size_t i = 0; i < A.size(); ++i)
    if (!(A[i].cwiseAbs().maxCoeff() <= schema::kMaxCoordinate)) {
      anchorError(i, "has a coordinate beyond " + shortNumber(schema::kMaxCoordinate) +
                         " m (a frame is metres across)", A[i]);
      return false;
    }
  const PolygonCheck c = checkConvexPolygon(A);
  switch (c.problem) {
    case Problem::None: return true;
    case Problem::Coincident:
      anchorError(c.vertex, "coincides with " + anchorPath(c.other) + " " + shortPoint(A[c.other]) +
                                "; the anchors must be distinct",
                  A[c.vertex]);
      return false;
    case Problem::Collinear:
      error(k::robot::anchors, markOf(k::robot::anchors), "the anchors are collinear (their polygon has no area)",
            anchorsFound(A));
      return false;
    case Problem::Clockwise:
      error(k::robot::anchors, markOf(k::robot::anchors),
            "the anchors are listed clockwise; list them counter-clockwise (reverse the list)", anchorsFound(A));
      return false;
    case Problem::NotConvex:
      anchorError(c.vertex,
                  "the anchors do not form a convex polygon listed counter-clockwise: the "
                  "boundary turns clockwise at this anchor" +
                      std::string(c.clockwise_overall ? " (the list looks clockwise overall)" : "") +
                      "; list the vertices of a convex polygon counter-clockwise",
                  A[c.vertex]);
      return false;
    case Problem::SelfIntersecting:
      error(k::robot::anchors, markOf(k::robot::anchors),
            "the anchor polygon winds " + std::to_string(c.windings) +
                " times around (it intersects itself); list the anchors once around, "
                "counter-clockwise",
            anchorsFound(A));
      return false;
  }
  return false;
}

std::string Loader::outsideProblem(const std::vector<Vec2>& A, const Vec2& X, double margin, const std::string& what,
                                   const std::string& polygon) const {
  int edge = 0;
  const double d = insideDistance(A, X, &edge);
  if (d >= margin) return "";
  const std::size_t i = static_cast<std::size_t>(edge), j = (i + 1) % A.size();
  std::ostringstream m;
  m << what << " " << shortPoint(X) << " must lie strictly inside " << polygon << ", at least the margin "
    << shortNumber(margin) << " m from every edge; it is " << (d < 0 ? "outside, " : "") << shortNumber(std::fabs(d))
    << " m " << (d < 0 ? "beyond " : "from ") << "the edge from " << anchorName(i) << " " << shortPoint(A[i]) << " to "
    << anchorName(j) << " " << shortPoint(A[j]);
  return m.str();
}

std::string Loader::polygonName(const FrameSpec& frame) {
  return frame.anchors_m.empty() ? "the regular " + std::to_string(frame.cables) + "-gon of side " +
                                       shortNumber(frame.side_m) + " m (" + k::robot::cables + ", " + k::robot::side +
                                       ")"
                                 : "the polygon of " + k::robot::anchors;
}

double Loader::frameMargin(const std::vector<Vec2>& A) {
  double longest = 0;
  for (std::size_t i = 0; i < A.size(); ++i) longest = std::max(longest, (A[(i + 1) % A.size()] - A[i]).norm());
  return kMarginFraction * longest;
}

void Loader::checkRelations(Scenario& s) {
  FrameSpec& frame = s.frame;
  const std::string polygon = polygonName(frame);
  if (!frame.anchors_m.empty()) {
    if (has(k::robot::cables) && static_cast<std::size_t>(frame.cables) != frame.anchors_m.size())
      valueError(k::robot::cables,
                 "disagrees with " + k::robot::anchors + ", which lists " + std::to_string(frame.anchors_m.size()) +
                     " anchors (drop " + k::robot::cables + " or make them agree)",
                 std::to_string(frame.cables));
    frame.cables = static_cast<int>(frame.anchors_m.size());
    if (!checkAnchorPolygon(frame.anchors_m)) return;
  }
  const std::vector<Vec2> A =
      frame.anchors_m.empty() ? regularPolygonAnchors(frame.cables, frame.side_m) : frame.anchors_m;
  // beta = 0 at q = 0 (eq. 7): the robot's reference pose is the origin of
  // frame {0}, which the cables can hold only inside their polygon.
  if (!frame.anchors_m.empty() && !(insideDistance(A, Vec2::Zero()) > 0))
    error(k::robot::anchors, markOf(k::robot::anchors),
          "the origin of frame {0} (where the pulley angles are zero, eq. 7) must lie inside the anchors' polygon: "
          "give the anchors in a frame whose origin is inside the robot",
          anchorsFound(A));

  const TensionLimits& a = s.allocator.limits;
  if (!(a.max_N > a.min_N)) {
    const std::string both = " (min " + shortNumber(a.min_N) + " N, max " + shortNumber(a.max_N) + " N)";
    if (has(k::allocator::max_tension) || !has(k::allocator::min_tension))
      valueError(k::allocator::max_tension, "must be greater than " + k::allocator::min_tension + both,
                 formatNumber(a.max_N));
    else
      valueError(k::allocator::min_tension, "must be less than " + k::allocator::max_tension + both,
                 formatNumber(a.min_N));
  }

  // The plants sample at t_k = k / sample_hz for k = 0 .. floor(duration *
  // sample_hz + 1e-9) (and always at t = duration): the grid needs t_1.
  const double hz = s.simulation.sample_hz, duration = s.simulation.duration_s;
  if (hz * duration + 1e-9 < 1.0)
    valueError(k::output::sample_hz,
               "must be >= " + shortNumber(1.0 / duration) + " Hz (1 / " + k::simulation::duration + ", " +
                   shortNumber(duration) + " s) so that the output grid k / sample_hz holds at "
                   "least 2 samples within the run",
               formatNumber(hz));
  // The run's outputs, bounded (schema::kMaxRows, kMaxCsvBytes): rows
  // k / sample_hz up to duration and the last one at duration.
  const double rows = std::floor(hz * duration + 1e-9) + 2;
  const double columns = static_cast<double>(
      runfiles::layout(static_cast<int>(A.size()), s.robot.platform.has_value()).size());
  const double bytes = rows * columns * 14.0;
  if (rows > schema::kMaxRows)
    valueError(k::output::sample_hz,
               "gives " + shortNumber(rows) + " rows of timeseries.csv over " + k::simulation::duration + " " +
                   shortNumber(duration) + " s; at most " + shortNumber(schema::kMaxRows) +
                   " are written: lower it or the duration",
               formatNumber(hz));
  else if (bytes > schema::kMaxCsvBytes)
    valueError(k::output::sample_hz,
               "gives a timeseries.csv of about " + shortNumber(bytes / 1e9) + " GB (" + shortNumber(rows) +
                   " rows of " + shortNumber(columns) + " columns); at most " +
                   shortNumber(schema::kMaxCsvBytes / 1e9) + " GB are written: lower it or the duration",
               formatNumber(hz));

  const double margin = frameMargin(A);
  checkTrajectory(s, A, margin, polygon);
  const Vec2& X0 = s.simulation.initial_position_m;
  if (!std::isnan(X0[0]) && !std::isnan(X0[1]))
    if (const std::string p = outsideProblem(A, X0, margin, "the initial position", polygon); !p.empty())
      valueError(k::robot::initial_position, p, shortPoint(X0));
  checkPlatform(s, A, margin, polygon);
  checkPulleyExits(s, A);
}

/// The trajectory's keys against each other and the frame. The whole path
/// is checked against the frame once it is built (checkReference); what is
/// checked here is what a key says by itself: a point, the circle, the held
/// point.
void Loader::checkTrajectory(Scenario& s, const std::vector<Vec2>& A, double margin, const std::string& polygon) {
  TrajectorySpec& t = s.trajectory;
  const std::string typeName = choiceName(trajectoryTypes(), k::trajectory::type, t.type);
  auto inside = [&](const std::string& path, const Vec2& p, const std::string& what) {
    const std::string problem = outsideProblem(A, p, margin, what, polygon);
    if (!problem.empty()) valueError(path, problem, shortPoint(p));
    return problem.empty();
  };
  switch (t.type) {
    case TrajectoryType::Sequence:
      // Each piece was checked as it was read (readSegments).
      if (t.pieces.empty())
        valueError(k::trajectory::segments, "a `" + typeName + "` trajectory needs a list of at least one piece", "~");
      return;
    case TrajectoryType::Waypoints:
    case TrajectoryType::Lines: {
      const std::vector<Vec2>& points = t.type == TrajectoryType::Lines ? t.lines.points_m : t.waypoints.points_m;
      if (points.size() < 2)
        valueError(k::trajectory::points, "a `" + typeName + "` trajectory needs a list of at least 2 points", "~");
      for (std::size_t i = 0; i < points.size(); ++i) {
        const std::string item = itemPath(k::trajectory::points, i + 1);
        inside(item, points[i], "point " + std::to_string(i + 1));
        const bool timed = t.type == TrajectoryType::Waypoints && !t.waypoints.times_s.empty();
        if (!timed && i > 0 && points[i] == points[i - 1])
          valueError(k::trajectory::points,
                     item + " " + shortPoint(points[i]) + " repeats the point before it" +
                         (t.type == TrajectoryType::Waypoints
                              ? " (a segment of zero length has no time from the limits; give `" +
                                    k::trajectory::times + "`)"
                              : ""),
                     shortPoint(points[i]));
      }
      // The blends of `lines` (paths.hpp, LinesParams): the arc of radius R
      // at corner k takes d_k = R tan(theta_k / 2) of each segment beside it,
      // theta_k the turn there; the two arcs of a segment must fit in it.
      const double R = t.lines.blend_radius_m;
      if (t.type == TrajectoryType::Lines && R > 0 && points.size() >= 3 &&
          std::adjacent_find(points.begin(), points.end()) == points.end()) {
        const std::size_t n = points.size();
        std::vector<double> d(n, 0.0), len(n - 1);
        std::vector<Vec2> dirs(n - 1);
        for (std::size_t i = 0; i + 1 < n; ++i) {
          len[i] = (points[i + 1] - points[i]).norm();
          dirs[i] = (points[i + 1] - points[i]) / len[i];
        }
        bool bad = false;
        for (std::size_t c = 1; c + 1 < n && !bad; ++c) {
          const Vec2 &u = dirs[c - 1], &w = dirs[c];
          const double cross = u.x() * w.y() - u.y() * w.x(), dot = u.dot(w);
          if (dot <= -1 + 1e-12) {
            valueError(k::trajectory::blend_radius,
                       "the corner at " + itemPath(k::trajectory::points, c + 1) + " " + shortPoint(points[c]) +
                           " reverses the direction: no arc blends it (use 0 to stop there)",
                       formatNumber(R));
            bad = true;
          }
          d[c] = R * std::tan(std::atan2(std::abs(cross), dot) / 2);
        }
        for (std::size_t i = 0; i + 1 < n && !bad; ++i)
          if (d[i] + d[i + 1] > len[i] * (1 + 1e-12)) {
            const std::size_t c = d[i + 1] > 0 ? i + 1 : i;
            valueError(k::trajectory::blend_radius,
                       "does not fit the corner at " + itemPath(k::trajectory::points, c + 1) + " " +
                           shortPoint(points[c]) + ": the arcs need " + shortNumber(d[i] + d[i + 1]) +
                           " m of the segment from point " + std::to_string(i + 1) + " to point " +
                           std::to_string(i + 2) + ", which is " + shortNumber(len[i]) + " m long",
                       formatNumber(R));
            bad = true;
          }
      }
      const std::vector<double>& times = t.waypoints.times_s;
      if (t.type == TrajectoryType::Waypoints && !times.empty()) {
        const std::string name = tree::split(k::trajectory::times).back();
        if (times.size() != points.size())
          valueError(k::trajectory::times,
                     "needs one time per point: " + std::to_string(points.size()) + " points, " +
                         std::to_string(times.size()) + " times",
                     "");
        else if (times[0] != 0.0)
          valueError(k::trajectory::times, "the first time must be 0 (the start), not " + shortNumber(times[0]) + " s",
                     "");
        for (std::size_t i = 1; i < times.size(); ++i)
          if (!(times[i] > times[i - 1])) {
            valueError(k::trajectory::times,
                       "must be strictly increasing: " + itemPath(name, i + 1) + " = " + shortNumber(times[i]) +
                           " s is not after " + itemPath(name, i) + " = " + shortNumber(times[i - 1]) + " s",
                       "");
            break;
          } else if (!(times[i] - times[i - 1] >= schema::kMinTimeStep) || times[i] > schema::kMaxDuration) {
            valueError(k::trajectory::times,
                       itemPath(name, i + 1) + " = " + shortNumber(times[i]) + " s after " + itemPath(name, i) +
                           " = " + shortNumber(times[i - 1]) + " s: the times must be at most " +
                           shortNumber(schema::kMaxDuration) + " s and at least " +
                           shortNumber(schema::kMinTimeStep) + " s apart (the reference stays finite)",
                       "");
            break;
          }
      }
      if (t.type == TrajectoryType::Lines && t.lines.blend_radius_m > 0 &&
          t.lines.profile != SpeedProfile::Trapezoidal)
        valueError(k::trajectory::blend_radius,
                   "needs " + k::trajectory::speed_profile + ": " +
                       choiceName(speedProfiles(), k::trajectory::speed_profile, SpeedProfile::Trapezoidal) +
                       " (a circular blend entered at speed steps the acceleration, which the jerk limit of " +
                       choiceName(speedProfiles(), k::trajectory::speed_profile, SpeedProfile::SCurve) +
                       " forbids); use 0 to stop at every corner",
                   formatNumber(t.lines.blend_radius_m));
      return;
    }
    case TrajectoryType::File:
    case TrajectoryType::Gcode: {
      if (t.source_file.empty()) {
        valueError(k::trajectory::file, "a `" + typeName + "` trajectory needs the path of its file", "\"\"");
        return;
      }
      // Relative to the scenario file's folder; absolute from here on, so
      // that the resolved scenario (written elsewhere) still finds it. The
      // file is read once, when the model is built.
      std::filesystem::path file(t.source_file);
      if (file.is_relative() && !s.source_file.empty())
        file = std::filesystem::path(s.source_file).parent_path() / file;
      std::error_code ec;
      const auto absolute = std::filesystem::absolute(file, ec);
      if (!ec) t.source_file = absolute.lexically_normal().string();
      return;
    }
    case TrajectoryType::Lissajous: {
      const LissajousParams& l = t.lissajous;
      if (!(l.amplitude_m[0] >= 0 && l.amplitude_m[1] >= 0))
        valueError(k::trajectory::amplitude, "must be >= 0 in x and y", shortPoint(l.amplitude_m));
      if (!(l.frequency_hz[0] > 0 && l.frequency_hz[1] > 0))
        valueError(k::trajectory::frequency, "must be > 0 Hz in x and y", shortPoint(l.frequency_hz));
      if (!(l.duration_s >= 2 * l.ramp_s))
        valueError(k::trajectory::duration,
                   "must be at least twice " + k::trajectory::ramp + " = " + shortNumber(l.ramp_s) +
                       " s (the figure ramps in and out)",
                   formatNumber(l.duration_s));
      inside(k::trajectory::center, l.center_m, "the figure's centre");
      return;
    }
    case TrajectoryType::Hold: inside(k::trajectory::center, t.hold.point_m, "the held point"); return;
    case TrajectoryType::Circle: {
      const CircleParams& c = t.circle;
      if (!inside(k::trajectory::center, c.center_m, "the circle's centre")) return;
      int edge = 0;
      const double d = insideDistance(A, c.center_m, &edge);
      if (d - c.radius_m < margin) {
        const std::size_t i = static_cast<std::size_t>(edge), j = (i + 1) % A.size();
        std::ostringstream m;
        m << "the circle (centre " << shortPoint(c.center_m) << ", radius " << shortNumber(c.radius_m)
          << " m) must lie strictly inside " << polygon << ", at least the margin " << shortNumber(margin)
          << " m from every edge; the centre is " << shortNumber(d) << " m from the edge from " << anchorName(i) << " "
          << shortPoint(A[i]) << " to " << anchorName(j) << " " << shortPoint(A[j]) << ", so the radius must be <= "
          << shortNumber(d - margin) << " m";
        valueError(k::trajectory::radius, m.str(), shortNumber(c.radius_m));
      }
      return;
    }
  }
}

/// The platform's keys against each other, the anchors and the controller.
void Loader::checkPlatform(Scenario& s, const std::vector<Vec2>& A, double margin, const std::string& polygon) {
  // A piece of a sequence is read with the robot alone (no controller, no
  // orientation): the platform is its whole scenario's to check.
  if (piece_) return;
  const PlatformParams& pf = s.platform;
  const OrientationParams& o = s.trajectory.orientation;
  const bool platform = !pf.attachments_m.empty();
  const std::vector<std::pair<std::string, const std::vector<double>*>> gainAxes{
      {k::controller::kp, &s.controller.kp_axes}, {k::controller::kd, &s.controller.kd_axes}};
  if (!platform) {
    // (The resolved scenario writes these keys for every robot: only
    // values other than the defaults are a platform's.)
    if (pf.inertia_kgm2 != PlatformParams{}.inertia_kgm2)
      valueError(k::robot::platform::inertia,
                 "is a platform's: give " + k::robot::platform::attachments + " too (or drop it)",
                 formatNumber(pf.inertia_kgm2));
    const OrientationParams none;
    const std::string why = "orients a platform: the point mass has no orientation (give robot.platform)";
    if (o.profile != none.profile)
      valueError(k::trajectory::orientation::profile, why,
                 choiceName(orientationProfiles(), k::trajectory::orientation::profile, o.profile));
    if (o.theta0_rad != none.theta0_rad)
      valueError(k::trajectory::orientation::theta0_deg, why, formatNumber(text::degreesFromRadians(o.theta0_rad)));
    if (o.amplitude_rad != none.amplitude_rad)
      valueError(k::trajectory::orientation::amplitude_deg, why,
                 formatNumber(text::degreesFromRadians(o.amplitude_rad)));
    for (const auto& [key, axes] : gainAxes)
      if (!axes->empty() && axes->size() != 2)
        valueError(key,
                   "needs one gain per axis of the point mass, [x, y] (" + std::to_string(axes->size()) +
                       " given; [x, y, theta] is a platform's)",
                   "");
    return;
  }
  if (pf.attachments_m.size() != A.size())
    valueError(k::robot::platform::attachments,
               "needs one attachment per cable: " + std::to_string(A.size()) + " anchors, " +
                   std::to_string(pf.attachments_m.size()) + " attachments",
               "");
  if (!(pf.inertia_kgm2 > 0))
    valueError(k::robot::platform::inertia, "must be > 0 for a platform (kg m², about its centre of mass)",
               formatNumber(pf.inertia_kgm2));
  for (std::size_t i = 0; i < pf.attachments_m.size(); ++i) {
    const std::string path = itemPath(k::robot::platform::attachments, i + 1);
    const std::string p =
        outsideProblem(A, pf.attachments_m[i], margin, "attachment " + std::to_string(i + 1) + " at q = 0", polygon);
    if (!p.empty()) valueError(path, p, shortPoint(pf.attachments_m[i]));
  }
  for (const auto& [key, axes] : gainAxes)
    if (axes->size() != 3)
      valueError(key,
                 "a platform needs one gain per axis, [x, y, theta] (the theta gain has other units: N m/rad, "
                 "N m s/rad)",
                 axes->empty() ? formatNumber(key == k::controller::kp ? s.controller.kp : s.controller.kd)
                               : std::to_string(axes->size()) + " gains");
  bool momentless = true;
  for (const Vec2& b : pf.attachments_m) momentless = momentless && b[0] == 0 && b[1] == 0;
  const std::string at = where(k::robot::platform::attachments, YAML::Mark::null_mark());
  if (momentless)
    s.notes.push_back(at +
                      "every attachment is at the centre of mass: the cables exert no moment, so theta is "
                      "neither controlled nor observed (it keeps its start value); this platform moves as a "
                      "point mass");
  if (A.size() == 3)
    s.notes.push_back(at +
                      "a platform on 3 cables is only just constrained: its 3 tensions are fixed by the wrench "
                      "(no redundancy), so they cannot all stay positive everywhere; expect allocation failures "
                      "and slack where the wrench leaves the cone of the cables (4 or more cables give room)");
}

/// robot.pulley.exit and wrap against the anchors and the platform. A
/// tangent exit's cable leaves the drum of radius r centred on its anchor:
/// its attachment must stay outside that drum (there is no tangent from
/// inside it), and the drums must not overlap. Along the reference path the
/// model checks it (checkReference).
void Loader::checkPulleyExits(Scenario& s, const std::vector<Vec2>& A) {
  if (piece_) return;  // the robot and the whole path are the sequence's scenario's to check
  const Pulley& pc = s.pulley;
  if (!s.wraps.empty() && s.wraps.size() != A.size())
    valueError(k::robot::pulley::wrap,
               "as a list needs one wrap per anchor: " + std::to_string(A.size()) + " anchors, " +
                   std::to_string(s.wraps.size()) + " wraps (or give one name for every pulley)",
               "");
  const std::string exitName = choiceName(pulleyExits(), k::robot::pulley::exit, pc.exit);
  if (pc.exit != Exit::Tangent) {
    // (The resolved scenario writes the key for every robot: only a value
    // other than the default is a tangent exit's.)
    if (pc.wrap != Pulley{}.wrap || !s.wraps.empty())
      s.notes.push_back(where(k::robot::pulley::wrap, markOf(k::robot::pulley::wrap)) + k::robot::pulley::wrap +
                        ": not used, the cables leave their pulleys at the centre (" + k::robot::pulley::exit + ": " +
                        exitName + ")");
    return;
  }
  const double r = pc.radius_m;
  if (!(r > 0)) return;  // reported with the value
  const std::string drum = " (" + k::robot::pulley::exit + ": " + exitName + ", drums of radius " + shortNumber(r) +
                           " m centred on the anchors)";
  for (std::size_t i = 0; i < A.size(); ++i)
    for (std::size_t j = i + 1; j < A.size(); ++j)
      if (const double d = (A[i] - A[j]).norm(); !(d > 2 * r)) {
        valueError(k::robot::pulley::radius,
                   "the drums of " + anchorName(i) + " " + shortPoint(A[i]) + " and " + anchorName(j) + " " +
                       shortPoint(A[j]) + " overlap: their centres are " + shortNumber(d) +
                       " m apart, so the radius must be < " + shortNumber(d / 2) + " m" + drum,
                   formatNumber(r));
        return;
      }
  // beta = 0 at q = 0, where the attachment (the origin for the point
  // mass, b_i for a platform) must be off its drum.
  const std::vector<Vec2>& b = s.platform.attachments_m;
  const bool platform = !b.empty();
  if (platform && b.size() != A.size()) return;  // reported by checkPlatform
  for (std::size_t i = 0; i < A.size(); ++i) {
    const Vec2 P0 = platform ? b[i] : Vec2::Zero();
    if (const double d = (P0 - A[i]).norm(); !(d > r)) {
      const std::string what = platform ? "attachment " + std::to_string(i + 1) + " " + shortPoint(P0) : "the origin";
      valueError(platform ? itemPath(k::robot::platform::attachments, i + 1) : k::robot::pulley::radius,
                 "the drum of " + anchorName(i) + " " + shortPoint(A[i]) + " contains " + what +
                     " at q = 0 (where beta = 0), " + shortNumber(d) +
                     " m from its centre; the cable needs it outside the drum" + drum,
                 platform ? shortPoint(P0) : formatNumber(r));
    }
  }
}

}  // namespace cddr::scenario
