// The plain-data scene of one video frame (part (a) of the frame pipeline):
// what is drawn, in world coordinates (m), with no knowledge of how. A
// Backend (backend.hpp) turns it into pixels.
//
// Drawn at time t: the base polygon through the anchors A_i (Figs. 1, 2),
// a pulley at each anchor with a radial mark at its angle beta_i (Fig. 3),
// each cable from A_i to the mass coloured by its tension t_i (slack cables
// grey, thin and dashed), the reference circle (Figs. 5, 6), the path traced
// so far, the reference point X_R(t) and the point mass X(t); for the
// `waypoints` and `lines` trajectories, a marker at each of trajectory.points
// (numbered by the overlay).
#pragma once

#include "cddr/render/timeseries.hpp"

#include <array>
#include <string>
#include <vector>

namespace cddr::scenario { struct Scenario; }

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
  double pulley_radius_m = 0.05;
  std::string title;
  std::vector<Vec2> reference_path_m;    ///< from the xr_m, yr_m columns
  std::vector<Vec2> waypoints_m;         ///< waypointMarkers(scenario)
  double tension_scale_N = 1;            ///< max actual/commanded tension of the run
  std::array<double, 4> view_m{-1, -1, 1, 1};
};

/// The points to mark on the drawings of a run: trajectory.points when
/// trajectory.type is `waypoints` or `lines`, else none. The frames and the
/// XY path plot both use it.
std::vector<Vec2> waypointMarkers(const scenario::Scenario& scenario);

/// A marker's label: the 1-based numbers of the waypoints at that point.
struct WaypointLabel {
  Vec2 at_m{};
  std::string text;   ///< "2", or "1, 4" for a path that comes back to a point
};
/// The waypoints numbered 1, 2, ... in order, those closer than `same_m` to
/// an earlier one joining its label instead of getting their own.
std::vector<WaypointLabel> waypointLabels(const std::vector<Vec2>& waypoints_m, double same_m);

/// Build the context from the scenario (anchors, pulley radius, name,
/// waypoint markers) and the series (reference path, tension scale). Throws if the anchor count differs
/// from the number of t<i>_N columns.
SceneContext makeSceneContext(const scenario::Scenario& scenario, const TimeSeries& series);

/// The scene at time t_s: continuous columns interpolated linearly between
/// rows, slack flags from the nearest row, traced path = all rows up to t_s.
Scene buildScene(const SceneContext& context, const TimeSeries& series, double t_s);

}  // namespace cddr::render
