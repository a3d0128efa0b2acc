#include "cddr/render/scene.hpp"

#include "scene_file.hpp"

#include <cddr/pulley_exit.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cddr::render {

using Col = runfiles::Column;
using CableCol = runfiles::CableColumn;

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

namespace {
/// (a - o) x (b - o): > 0 when o, a, b turn counter-clockwise.
double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

/// Convex hull, counter-clockwise, without collinear points (Andrew's
/// monotone chain); fewer than 3 points when the input is collinear.
std::vector<Vec2> convexHull(std::vector<Vec2> p) {
  std::sort(p.begin(), p.end());
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  std::vector<Vec2> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {   // lower chain
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {   // upper chain
    while (k >= lower && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);   // the last point is the first
  return h;
}

/// `order` is `hull` read from some vertex, forwards or backwards.
bool sameCycle(const std::vector<Vec2>& order, const std::vector<Vec2>& hull) {
  const std::size_t n = hull.size();
  if (order.size() != n) return false;
  const auto start = std::find(hull.begin(), hull.end(), order[0]);
  if (start == hull.end()) return false;
  const std::size_t s = std::size_t(start - hull.begin());
  bool forward = true, backward = true;
  for (std::size_t i = 0; i < n; ++i) {
    forward = forward && order[i] == hull[(s + i) % n];
    backward = backward && order[i] == hull[(s + n - i) % n];
  }
  return forward || backward;
}

/// Attachments closer together than this are one point (m): far below any
/// drawn size, far above the rounding of a scenario's numbers.
constexpr double kSamePoint_m = 1e-9;

/// The drawing size of a degenerate platform (all attachments on a line or
/// at one point), as a fraction of the base's larger extent: about the point
/// mass's disc (0.014 m) on the paper's 1 m triangle.
constexpr double kDegeneratePlatformFraction = 0.015;
}  // namespace

std::vector<Vec2> platformOutline(const std::vector<Vec2>& b, double half) {
  const std::vector<Vec2> hull = convexHull(b);
  if (hull.size() >= 3) return sameCycle(b, hull) ? b : hull;
  // Collinear: hull holds the segment's two ends (sorted), or one point.
  if (hull.size() == 2 && std::hypot(hull[1][0] - hull[0][0], hull[1][1] - hull[0][1]) > kSamePoint_m) {
    const Vec2 &p = hull[0], &q = hull[1];
    const double len = std::hypot(q[0] - p[0], q[1] - p[1]);
    const double dx = (q[0] - p[0]) / len * half, dy = (q[1] - p[1]) / len * half;   // along, half long
    return {{p[0] - dx + dy, p[1] - dy - dx}, {q[0] + dx + dy, q[1] + dy - dx},
            {q[0] + dx - dy, q[1] + dy + dx}, {p[0] - dx - dy, p[1] - dy + dx}};
  }
  return {{-half, -half}, {half, -half}, {half, half}, {-half, half}};
}

Vec2 platformToWorld(const Vec2& X, double theta, const Vec2& p) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {X[0] + c * p[0] - s * p[1], X[1] + s * p[0] + c * p[1]};
}

ScenePlatform placePlatform(const SceneContext& c, const Vec2& X, double theta) {
  ScenePlatform p;
  p.center_m = X;
  p.theta_rad = theta;
  for (const auto& v : c.platform_outline_b_m) p.outline_m.push_back(platformToWorld(X, theta, v));
  for (const auto& b : c.attachments_b_m) p.attachments_m.push_back(platformToWorld(X, theta, b));
  p.axis_end_m = platformToWorld(X, theta, {c.axis_mark_m, 0});
  return p;
}

SceneContext makeSceneContext(const runfiles::SceneFile& sc, const TimeSeries& ts) {
  SceneContext c;
  c.anchors_m = sc.anchors_m;
  if (int(c.anchors_m.size()) != ts.numCables())
    throw std::runtime_error(ts.origin() + ": " + std::to_string(ts.numCables()) +
                             " cable tension columns but the scene has " + std::to_string(c.anchors_m.size()) +
                             " anchors");
  c.pulley_radii_m = sc.pulley_radius_m;
  c.tangent_wraps = sc.tangent_wrap;
  c.title = sc.name;
  c.waypoints_m = sc.markers_m;
  // A platform: its attachments, and the orientation columns that go with them.
  const auto& attachments = sc.attachments_m;
  if (attachments.empty() == ts.platform())
    throw std::runtime_error(ts.origin() + (ts.platform() ? ": has the platform's orientation columns (" +
                                                                runfiles::columnName(Col::Theta) +
                                                                ", ...) but the scene has no platform"
                                                          : ": has no orientation column " + runfiles::columnName(Col::Theta) +
                                                                " but the scene has a platform"));
  double platform_radius_m = 0;   // the outline's reach from X, for the view
  if (!attachments.empty()) {
    double base_m = 0;
    for (const auto& a : c.anchors_m)
      for (const auto& b : c.anchors_m) base_m = std::max(base_m, std::hypot(a[0] - b[0], a[1] - b[1]));
    const double half_m = kDegeneratePlatformFraction * base_m;
    for (const auto& b : attachments) c.attachments_b_m.push_back({b[0], b[1]});
    c.platform_outline_b_m = platformOutline(c.attachments_b_m, half_m);
    c.axis_mark_m = half_m;
    for (const auto& v : c.platform_outline_b_m) {
      c.axis_mark_m = std::max(c.axis_mark_m, v[0]);   // to the outline's far side along +x
      platform_radius_m = std::max(platform_radius_m, std::hypot(v[0], v[1]));
    }
    for (const auto& b : c.attachments_b_m) platform_radius_m = std::max(platform_radius_m, std::hypot(b[0], b[1]));
  }
  // Reference path (Figs. 5, 6) from the xr/yr columns, at most ~2000 points.
  const auto& xr = ts.column(Col::XR);
  const auto& yr = ts.column(Col::YR);
  std::size_t step = std::max<std::size_t>(1, xr.size() / 2000);
  for (std::size_t i = 0; i < xr.size(); i += step) c.reference_path_m.push_back({xr[i], yr[i]});
  c.reference_path_m.push_back({xr.back(), yr.back()});
  // Colour-map top: the largest actual or commanded tension of the run.
  double tmax = 1.0;
  for (int i = 1; i <= ts.numCables(); ++i)
    for (CableCol p : {CableCol::Tension, CableCol::TensionCmd})
      for (double v : ts.column(p, i))
        if (std::isfinite(v)) tmax = std::max(tmax, v);
  c.tension_scale_N = tmax;
  // View: the anchors plus their pulleys, the mass path, with a margin.
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  auto grow = [&](double x, double y, double r) {
    x0 = std::min(x0, x - r); y0 = std::min(y0, y - r);
    x1 = std::max(x1, x + r); y1 = std::max(y1, y + r);
  };
  for (std::size_t i = 0; i < c.anchors_m.size(); ++i) grow(c.anchors_m[i][0], c.anchors_m[i][1], c.pulley_radii_m[i]);
  const auto& x = ts.column(Col::X);
  const auto& y = ts.column(Col::Y);
  for (std::size_t i = 0; i < x.size(); ++i)
    if (std::isfinite(x[i]) && std::isfinite(y[i])) grow(x[i], y[i], std::max(0.03, platform_radius_m));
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
  if (!c.attachments_b_m.empty()) {
    s.platform = placePlatform(c, s.mass_m, lerp(ts.column(Col::Theta)));
    s.reference_platform = placePlatform(c, s.reference_m, lerp(ts.column(Col::ThetaR)));
    s.etheta_rad = lerp(ts.column(Col::ETheta));
  }

  for (int i = 1; i <= ts.numCables(); ++i) {
    const Vec2& a = c.anchors_m[i - 1];
    ScenePulley p;
    p.center_m = a;
    p.radius_m = c.pulley_radii_m[i - 1];
    p.angle_rad = lerp(ts.column(CableCol::Angle, i));
    s.pulleys.push_back(p);

    SceneCable cab;
    cab.anchor_m = a;
    cab.end_m = s.platform ? s.platform->attachments_m[i - 1] : s.mass_m;   // P_i, or X
    if (c.tangent_wraps[i - 1] != 0) {
      // The free span starts at the tangent point E_i (cddr/pulley_exit.hpp).
      CableExit exit;
      exit.exit = Exit::Tangent;
      exit.centre_m = cddr::Vec2(a[0], a[1]);
      exit.radius_m = c.pulley_radii_m[i - 1];
      exit.wrap = c.tangent_wraps[i - 1] > 0 ? Wrap::Ccw : Wrap::Cw;
      const cddr::Vec2 P(cab.end_m[0], cab.end_m[1]);
      if ((P - exit.centre_m).norm() > exit.radius_m) {  // else (a broken state): from the centre
        const cddr::Vec2 E = exitGeometry(exit, P).E_m;
        cab.anchor_m = {E.x(), E.y()};
      }
    }
    cab.tension_N = lerp(ts.column(CableCol::Tension, i));
    cab.commanded_N = lerp(ts.column(CableCol::TensionCmd, i));
    // Slack: the plant's flag, or a non-positive tension (the reduced plant
    // reports negative tensions instead of going slack, Fig. 9c).
    cab.slack = ts.column(CableCol::Slack, i)[nearest] > 0.5 || cab.tension_N <= 0;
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
