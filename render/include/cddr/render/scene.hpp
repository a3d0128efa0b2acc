// The plain-data scene of one video frame (part (a) of the frame pipeline):
// what is drawn, in world coordinates (m), with no knowledge of how. A
// Backend (backend.hpp) turns it into pixels.
//
// Drawn at time t: the base polygon through the anchors A_i (Figs. 1, 2),
// a pulley at each anchor with a radial mark at its angle beta_i (Fig. 3),
// each cable from A_i to the mass coloured by its tension t_i (slack cables
// grey, thin and dashed), the reference circle (Figs. 5, 6), the path traced
// so far, the reference point X_R(t) and the point mass X(t); a marker at
// each of the trajectory's markers (waypoints, corners, the ends of a
// program's moves; numbered by the overlay).
//
// A rigid platform (robot.platform, beyond the paper) replaces the point
// mass by its outline at the pose (x, y, theta) of the time series, with its
// attachment points P_i = X + R(theta) b_i marked and a mark along its x
// axis; cable i runs from A_i to P_i; the reference pose (X_R, theta_R) is
// drawn as a faint outline. R(theta) = [cos -sin; sin cos] (cddr/robot.hpp,
// "Rigid platform").
#pragma once

#include "cddr/render/timeseries.hpp"

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace cddr::runfiles { struct SceneFile; }

namespace cddr::render {

using Vec2 = std::array<double, 2>;

struct Color {
  float r = 0, g = 0, b = 0, a = 1;   ///< each in [0, 1]
};

/// The waypoint markers' colour (the backend's rings, the overlay's numbers
/// and legend).
constexpr Color kWaypointColor{0.05f, 0.50f, 0.50f, 1};

/// Tension colour map: perceptually ordered blue -> teal -> yellow -> red
/// for t in [0, max_N]; values are clamped.
Color tensionColor(double tension_N, double max_N);

struct ScenePulley {
  Vec2 center_m{};
  double radius_m = 0.05;
  double angle_rad = 0;       ///< beta_i: the radial mark points at this angle
};

struct SceneCable {
  Vec2 anchor_m{};
  Vec2 end_m{};               ///< the mass position X
  double tension_N = 0;       ///< actual tension t_i (may be < 0, reduced plant)
  double commanded_N = 0;     ///< allocated tension
  bool slack = false;
  Color color;                ///< tensionColor(), or grey when slack
};

/// A rigid platform placed at a pose, in world coordinates.
struct ScenePlatform {
  Vec2 center_m{};                 ///< X, the centre of mass (the platform frame's origin)
  double theta_rad = 0;            ///< orientation
  std::vector<Vec2> outline_m;     ///< platformOutline() placed at (X, theta)
  std::vector<Vec2> attachments_m; ///< P_i = X + R(theta) b_i, in cable order
  Vec2 axis_end_m{};               ///< the theta mark runs from X to here, along R(theta) e_x
};

struct Scene {
  double time_s = 0;
  std::vector<Vec2> base_polygon_m;       ///< the anchors, in order
  std::vector<ScenePulley> pulleys;
  std::vector<SceneCable> cables;
  Vec2 mass_m{};
  double mass_radius_m = 0.014;           ///< drawing size only
  Vec2 reference_m{};
  std::vector<Vec2> reference_path_m;     ///< the whole reference path
  std::vector<Vec2> traced_path_m;        ///< actual path up to time_s
  /// trajectory.points of a `waypoints` or `lines` trajectory, in order
  /// (empty for the other types): a marker each, numbered from 1.
  std::vector<Vec2> waypoints_m;
  Vec2 error_m{};                          ///< e = X_R - X
  /// A platform's run: the platform at (X, theta) and the reference pose at
  /// (X_R, theta_R); the cables end at platform.attachments_m. Empty for a
  /// point mass.
  std::optional<ScenePlatform> platform, reference_platform;
  double etheta_rad = 0;                   ///< e_theta = theta_R - theta (platform only)
  double tension_scale_N = 1;             ///< colour-map top (max over the run)
  /// World rectangle to show (m): min x, min y, max x, max y.
  std::array<double, 4> view_m{-1, -1, 1, 1};
  std::string title;                      ///< scenario name, for the overlay
};

/// World -> pixel mapping: the scene's view rectangle fitted (equal scale,
/// centred) into the drawing area [0, area_width_px) x [0, height_px), pixel
/// rows top-down. The overlay panel uses the rest of the frame on the right.
struct Viewport {
  int width_px = 0, height_px = 0;
  int area_width_px = 0;        ///< width of the robot's drawing area
  double scale_px_per_m = 1;
  double offset_x_px = 0, offset_y_px = 0;
  std::array<double, 2> toPixel(const Vec2& p_m) const {
    return {offset_x_px + p_m[0] * scale_px_per_m, offset_y_px - p_m[1] * scale_px_per_m};
  }
};
Viewport fitViewport(const Scene& scene, int width_px, int height_px);

/// Everything buildScene needs that does not change from frame to frame.
struct SceneContext {
  std::vector<Vec2> anchors_m;
  std::vector<double> pulley_radii_m;    ///< r_i, one per anchor
  /// Where each cable leaves its pulley (scene.json's tangent_wrap): 0 at
  /// its anchor (the paper's centre exit); +1 / -1 a tangent exit wrapped
  /// counter-clockwise / clockwise, its free span drawn from the tangent point.
  std::vector<int> tangent_wraps;
  std::string title;
  std::vector<Vec2> reference_path_m;    ///< from the xr_m, yr_m columns
  std::vector<Vec2> waypoints_m;         ///< the trajectory's markers (scene.json)
  double tension_scale_N = 1;            ///< max actual/commanded tension of the run
  std::array<double, 4> view_m{-1, -1, 1, 1};
  /// A platform's run: the attachments b_i (platform frame, cable order),
  /// the outline and the theta mark's length, all from robot.platform.
  /// Empty attachments: the point mass.
  std::vector<Vec2> attachments_b_m;
  std::vector<Vec2> platform_outline_b_m;  ///< platformOutline(attachments_b_m, degenerate half size)
  double axis_mark_m = 0;                  ///< length of the theta mark from X
};

/// The platform's outline in its own frame, from the attachments b_i: the
/// b_i in their order when that order goes round a convex polygon (either
/// way); else their convex hull (counter-clockwise); when they are collinear,
/// a rectangle along their segment, `half_size_m` to either side; when they
/// all coincide, a square of half side `half_size_m` around the centre (the
/// frame's origin, where a momentless platform's cables meet).
std::vector<Vec2> platformOutline(const std::vector<Vec2>& b_m, double half_size_m);

/// p given in the platform frame, in the world at pose (X, theta):
/// X + R(theta) p.
Vec2 platformToWorld(const Vec2& X_m, double theta_rad, const Vec2& p_m);

/// The context's platform placed at (X, theta).
ScenePlatform placePlatform(const SceneContext& context, const Vec2& X_m, double theta_rad);

/// A marker's label: the 1-based numbers of the waypoints at that point.
struct WaypointLabel {
  Vec2 at_m{};
  std::string text;   ///< "2", or "1, 4" for a path that comes back to a point
};
/// The waypoints numbered 1, 2, ... in order, those closer than `same_m` to
/// an earlier one joining its label instead of getting their own.
std::vector<WaypointLabel> waypointLabels(const std::vector<Vec2>& waypoints_m, double same_m);

/// Build the context from the run's scene (anchors, pulleys, name, the
/// trajectory's markers, a platform's attachments) and the series
/// (reference path, tension scale). Throws if the anchor count differs from
/// the number of t<i>_N columns, or if the scene has a platform and the
/// series no orientation columns, or the other way round.
SceneContext makeSceneContext(const runfiles::SceneFile& scene, const TimeSeries& series);

/// The scene at time t_s: continuous columns interpolated linearly between
/// rows, slack flags from the nearest row, traced path = all rows up to t_s
/// (of X, a platform's centre).
Scene buildScene(const SceneContext& context, const TimeSeries& series, double t_s);

}  // namespace cddr::render
