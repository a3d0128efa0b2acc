#include "cddr/render/scene.hpp"

#include "scenario.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cddr::render {

using Col = runfiles::Column;
using Cab = runfiles::CableColumn;

Color tensionColor(double tension_N, double max_N) {
  // A compact "viridis-like" ramp with a red top, so the most loaded cable
  // stands out: dark blue (0) -> teal -> green-yellow -> orange -> red (max).
  static const float stops[][3] = {{0.17f, 0.20f, 0.55f}, {0.10f, 0.50f, 0.62f},
                                   {0.30f, 0.72f, 0.42f}, {0.93f, 0.75f, 0.15f},
                                   {0.84f, 0.19f, 0.15f}};
  const int n = 5;
  double u = max_N > 0 ? tension_N / max_N : 0;
  u = std::clamp(u, 0.0, 1.0) * (n - 1);
  int i = std::min(int(u), n - 2);
  float f = float(u - i);
  Color c;
  c.r = stops[i][0] + f * (stops[i + 1][0] - stops[i][0]);
  c.g = stops[i][1] + f * (stops[i + 1][1] - stops[i][1]);
  c.b = stops[i][2] + f * (stops[i + 1][2] - stops[i][2]);
  return c;
}

Viewport fitViewport(const Scene& scene, int width_px, int height_px) {
  Viewport v;
  v.width_px = width_px;
  v.height_px = height_px;
  // The overlay panel takes the right 30% of a landscape frame; a portrait or
  // square frame keeps the whole width for the robot (overlay drawn on top).
  v.area_width_px = width_px > height_px * 1.2 ? int(width_px * 0.70) : width_px;
  const double w_m = scene.view_m[2] - scene.view_m[0];
  const double h_m = scene.view_m[3] - scene.view_m[1];
  v.scale_px_per_m = std::min(v.area_width_px / w_m, height_px / h_m);
  const double cx = 0.5 * (scene.view_m[0] + scene.view_m[2]);
  const double cy = 0.5 * (scene.view_m[1] + scene.view_m[3]);
  v.offset_x_px = 0.5 * v.area_width_px - cx * v.scale_px_per_m;
  v.offset_y_px = 0.5 * height_px + cy * v.scale_px_per_m;
  return v;
}

namespace {
void addMarkers(const scenario::TrajectoryConfig& t, std::vector<Vec2>& out) {
  if (t.type == "waypoints" || t.type == "lines")
    for (const auto& p : t.points) out.push_back({p[0], p[1]});
  if (t.type == "sequence")
    for (const auto& piece : t.segments) addMarkers(piece, out);  // a piece's end is the next one's start
}
}  // namespace

std::vector<Vec2> waypointMarkers(const scenario::Scenario& sc) {
  std::vector<Vec2> out;
  addMarkers(sc.trajectory, out);
  return out;
}

std::vector<WaypointLabel> waypointLabels(const std::vector<Vec2>& w, double same_m) {
  std::vector<WaypointLabel> out;
  for (std::size_t i = 0; i < w.size(); ++i) {
    auto same = std::find_if(out.begin(), out.end(), [&](const WaypointLabel& l) {
      return std::hypot(l.at_m[0] - w[i][0], l.at_m[1] - w[i][1]) < same_m;
    });
    if (same != out.end()) same->text += ", " + std::to_string(i + 1);
    else out.push_back({w[i], std::to_string(i + 1)});
  }
  return out;
}

SceneContext makeSceneContext(const scenario::Scenario& sc, const TimeSeries& ts) {
  SceneContext c;
  for (const auto& a : scenario::anchorPositions(sc.robot)) c.anchors_m.push_back({a[0], a[1]});
  if (int(c.anchors_m.size()) != ts.numCables())
    throw std::runtime_error(ts.origin() + ": " + std::to_string(ts.numCables()) +
                             " cable tension columns but the scenario has " +
                             std::to_string(c.anchors_m.size()) + " anchors");
  c.pulley_radius_m = sc.robot.pulley.radius;
  c.title = sc.name;
  // Reference path (Figs. 5, 6) from the xr/yr columns, at most ~2000 points.
  const auto& xr = ts.column(Col::XR);
  const auto& yr = ts.column(Col::YR);
  std::size_t step = std::max<std::size_t>(1, xr.size() / 2000);
  for (std::size_t i = 0; i < xr.size(); i += step) c.reference_path_m.push_back({xr[i], yr[i]});
  c.reference_path_m.push_back({xr.back(), yr.back()});
  c.waypoints_m = waypointMarkers(sc);
  // Colour-map top: the largest actual or commanded tension of the run.
  double tmax = 1.0;
  for (int i = 1; i <= ts.numCables(); ++i)
    for (Cab p : {Cab::Tension, Cab::TensionCmd})
      for (double v : ts.column(p, i))
        if (std::isfinite(v)) tmax = std::max(tmax, v);
  c.tension_scale_N = tmax;
  // View: the anchors plus their pulleys, the mass path, with a margin.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  auto grow = [&](double x, double y, double r) {
    x0 = std::min(x0, x - r); y0 = std::min(y0, y - r);
    x1 = std::max(x1, x + r); y1 = std::max(y1, y + r);
  };
  for (const auto& a : c.anchors_m) grow(a[0], a[1], c.pulley_radius_m);
  const auto& x = ts.column(Col::X);
  const auto& y = ts.column(Col::Y);
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i])) grow(x[i], y[i], 0.03);
  for (const auto& p : c.waypoints_m) grow(p[0], p[1], 0.03);
  const double margin = 0.08 * std::max(x1 - x0, y1 - y0);
  c.view_m = {x0 - margin, y0 - margin, x1 + margin, y1 + margin};
  return c;
}

Scene buildScene(const SceneContext& c, const TimeSeries& ts, double t_s) {
  Scene s;
  s.time_s = t_s;
  s.title = c.title;
  s.base_polygon_m = c.anchors_m;
  s.reference_path_m = c.reference_path_m;
  s.waypoints_m = c.waypoints_m;
  s.tension_scale_N = c.tension_scale_N;
  s.view_m = c.view_m;

  std::size_t row;
  double f;
  ts.locate(t_s, row, f);
  auto lerp = [&](const std::vector<double>& col) { return col[row] + f * (col[row + 1] - col[row]); };
  const std::size_t nearest = f < 0.5 ? row : row + 1;

  s.mass_m = {lerp(ts.column(Col::X)), lerp(ts.column(Col::Y))};
  s.reference_m = {lerp(ts.column(Col::XR)), lerp(ts.column(Col::YR))};
  s.error_m = {lerp(ts.column(Col::Ex)), lerp(ts.column(Col::Ey))};

  for (int i = 1; i <= ts.numCables(); ++i) {
    const Vec2& a = c.anchors_m[i - 1];
    ScenePulley p;
    p.center_m = a;
    p.radius_m = c.pulley_radius_m;
    p.angle_rad = lerp(ts.column(Cab::Angle, i));
    s.pulleys.push_back(p);

    SceneCable cab;
    cab.anchor_m = a;
    cab.end_m = s.mass_m;
    cab.tension_N = lerp(ts.column(Cab::Tension, i));
    cab.commanded_N = lerp(ts.column(Cab::TensionCmd, i));
    // Slack: the plant's flag, or a non-positive tension (the reduced plant
    // reports negative tensions instead of going slack, Fig. 9c).
    cab.slack = ts.column(Cab::Slack, i)[nearest] > 0.5 || cab.tension_N <= 0;
    cab.color = cab.slack ? Color{0.55f, 0.55f, 0.55f, 1} : tensionColor(cab.tension_N, c.tension_scale_N);
    s.cables.push_back(cab);
  }

  const auto& x = ts.column(Col::X);
  const auto& y = ts.column(Col::Y);
  for (std::size_t i = 0; i <= row && i < x.size(); ++i) s.traced_path_m.push_back({x[i], y[i]});
  s.traced_path_m.push_back(s.mass_m);
  return s;
}

}  // namespace cddr::render
