// Time series parsing, the Scene built from it, and frame timing. No GL.
#include "synthetic_run.hpp"

#include <cddr/render/render.hpp>
#include <cddr/render/scene.hpp>
#include <cddr/render/timeseries.hpp>
#include <cddr/render/overlay.hpp>
#include <cddr/robot.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>
#include <cstring>
#include <tuple>

using namespace cddr::render;

namespace {

// A 3-cable time series in the run-output contract's columns; row() sets
// t, x, t2 (cable 2's tension), beta1 and slack2 and leaves the rest zero.
const std::vector<std::string> kColumns3 = cddr::runfiles::header(3, false);

std::string joined(const std::vector<std::string>& cells) {
  std::string line;
  for (size_t c = 0; c < cells.size(); ++c) line += (c ? "," : "") + cells[c];
  return line + "\n";
}
const std::string kHeader3 = joined(kColumns3);

std::string row(double t, double x, double t2, int slack2) {
  const std::map<std::string, double> v = {{"t_s", t}, {"x_m", x}, {"t2_N", t2}, {"beta1_rad", 2 * t},
                                           {"slack2", double(slack2)}, {"alloc_ok", 1}};
  std::vector<std::string> cells;
  for (const std::string& name : kColumns3) {
    std::ostringstream s;
    s << (v.count(name) ? v.at(name) : 0.0);
    cells.push_back(s.str());
  }
  return joined(cells);
}

// Linear interpolation of exactly representable values: exact up to
// rounding of a few operations on numbers of order 1.
constexpr double kInterpTol = 1e-12;

}  // namespace

TEST(TimeSeries, FindsCablesAndInterpolatesLinearly) {
  const auto ts = TimeSeries::parse(kHeader3 + row(0, 0, 4, 0) + row(0.5, 1, 2, 1) + row(1, 3, 0, 1), "mem.csv");
  EXPECT_EQ(ts.numCables(), 3);
  EXPECT_EQ(ts.numRows(), 3u);
  EXPECT_NEAR(ts.interpolate("x_m", 0.25), 0.5, kInterpTol);
  EXPECT_NEAR(ts.interpolate("x_m", 0.75), 2.0, kInterpTol);
  EXPECT_NEAR(ts.interpolate("x_m", -1), 0.0, kInterpTol) << "clamped before the first row";
  EXPECT_NEAR(ts.interpolate("x_m", 9), 3.0, kInterpTol) << "clamped after the last row";
}

TEST(TimeSeries, ErrorsNameFileLineColumnAndValue) {
  try {
    TimeSeries::parse(kHeader3 + row(0, 0, 1, 0) + "0.1,abc" + row(0, 0, 1, 0).substr(3), "bad.csv");
    FAIL() << "expected a parse error";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad.csv"), std::string::npos) << m;
    EXPECT_NE(m.find("line 3"), std::string::npos) << m;
    EXPECT_NE(m.find("'x_m'"), std::string::npos) << m;
    EXPECT_NE(m.find("abc"), std::string::npos) << m;
  }
  try {
    TimeSeries::parse("t_s,x_m\n0,1\n1,2\n", "short.csv");
    FAIL() << "expected a missing-column error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing column 'y_m'"), std::string::npos) << e.what();
  }
  try {
    TimeSeries::load("/nonexistent/timeseries.csv");
    FAIL() << "expected a missing-file error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/timeseries.csv"), std::string::npos) << e.what();
  }
  try {
    TimeSeries::parse(kHeader3 + row(0.5, 0, 1, 0) + row(0.5, 0, 1, 0), "time.csv");
    FAIL() << "expected a time-order error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("does not increase"), std::string::npos) << e.what();
  }
}

TEST(Scene, MassCablesPulleysAndSlackFromTheSeries) {
  namespace t = cddr::render::test;
  const auto dir = t::makeRun(t::scratchDir("scene"), {});
  const auto sc = cddr::runfiles::loadScene(dir + "/" + cddr::runfiles::kScene);
  const auto ts = TimeSeries::load(dir + "/timeseries.csv");
  const auto ctx = makeSceneContext(sc, ts);
  const auto anchors = sc.anchors_m;

  const double t_s = 0.1234;   // between rows: interpolated
  const Scene s = buildScene(ctx, ts, t_s);
  ASSERT_EQ(s.cables.size(), 3u);
  ASSERT_EQ(s.pulleys.size(), 3u);
  // The synthetic rows are sampled at 1 kHz from smooth functions; linear
  // interpolation between rows is then exact to ~(w dt)^2 r / 8 < 1e-6 m.
  const double kSmoothInterpTol_m = 1e-6;
  EXPECT_NEAR(s.mass_m[0], ts.interpolate("x_m", t_s), kInterpTol);
  EXPECT_NEAR(s.reference_m[0], 0.2 * std::cos(2 * M_PI * t_s / 0.5), kSmoothInterpTol_m);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s.cables[i].anchor_m[0], anchors[i][0]);
    EXPECT_EQ(s.cables[i].end_m[1], s.mass_m[1]);
    EXPECT_NEAR(s.pulleys[i].angle_rad, ts.interpolate("beta" + std::to_string(i + 1) + "_rad", t_s), kInterpTol);
    EXPECT_EQ(s.pulleys[i].radius_m, sc.pulley_radius_m[i]);
  }
  EXPECT_TRUE(s.cables[1].slack) << "cable 2 is slack for t in [0.10, 0.15)";
  EXPECT_FALSE(s.cables[0].slack);
  const Color grey = s.cables[1].color, taut = s.cables[0].color;
  EXPECT_FLOAT_EQ(grey.r, grey.g) << "a slack cable is grey";
  EXPECT_GT(std::abs(taut.b - taut.r), 0.1f) << "a taut cable has a tension colour";
  // Traced path: every row up to t plus the current position.
  EXPECT_EQ(s.traced_path_m.size(), 124u + 1u);
  EXPECT_GE(s.reference_path_m.size(), ts.numRows() / 2);
}

TEST(Scene, TensionColourMapIsOrderedAndClamped) {
  const Color lo = tensionColor(0, 10), hi = tensionColor(10, 10), over = tensionColor(50, 10);
  EXPECT_GT(lo.b, lo.r) << "low tension is blue";
  EXPECT_GT(hi.r, hi.b) << "high tension is red";
  EXPECT_FLOAT_EQ(hi.r, over.r) << "values above the top are clamped";
}

TEST(Frames, CountIncludesBothEnds) {
  EXPECT_EQ(frameCount(0, 1, 60), 61);   // the 1 s paper case at 60 fps
  EXPECT_EQ(frameCount(0, 0.5, 30), 16);
  EXPECT_EQ(frameCount(0, 0.999, 60), 60);
}

namespace {
namespace t = cddr::render::test;

/// A synthetic run (its rows still go round the circle) whose scenario.yaml
/// has the given trajectory keys.
t::SyntheticRun withTrajectory(std::vector<std::string> keys) {
  t::SyntheticRun p;
  p.overrides = std::move(keys);
  return p;
}
const std::vector<Vec2> kPoints = {{0.0, 0.0}, {0.1, 0.0}, {0.1, 0.1}, {0.0, 0.0}};
const char* kPointsYaml = "trajectory.points=[[0, 0], [0.1, 0], [0.1, 0.1], [0, 0]]";

/// 1280x720: the scale where the overlay's sizes are specified (u = 1).
constexpr int kW = 1280, kH = 720;
/// The overlay of `s` alone, on a frame of the background colour.
Frame overlayOnly(const Scene& s, TextRenderer& text) {
  Frame f;
  f.resize(kW, kH);
  for (std::size_t i = 0; i < f.rgba.size(); ++i) f.rgba[i] = i % 4 == 3 ? 255 : kBackgroundRGB[i % 4];
  drawOverlay(f, s, text);
  return f;
}
}  // namespace

TEST(Scene, WaypointsAndLinesMarkTheirPointsOtherTypesNone) {
  struct Case { std::vector<std::string> keys; bool marked; };
  const Case cases[] = {
      {{"trajectory.type=waypoints", kPointsYaml}, true},
      {{"trajectory.type=lines", "trajectory.points=[[0, 0], [0.1, 0], [0.1, 0.1]]"}, true},
      {{}, false},   // circle
  };
  for (const auto& c : cases) {
    const auto dir = t::makeRun(t::scratchDir("scene_waypoints"), withTrajectory(c.keys));
    const auto sc = cddr::runfiles::loadScene(dir + "/" + cddr::runfiles::kScene);
    const auto ts = TimeSeries::load(dir + "/timeseries.csv");
    const auto ctx = makeSceneContext(sc, ts);
    const Scene s = buildScene(ctx, ts, 0.2);
    const std::string type = ::testing::PrintToString(c.keys);
    if (!c.marked) {
      EXPECT_TRUE(s.waypoints_m.empty()) << type;
      continue;
    }
    // The scenario's points (trajectory.points, as loaded from scenario.yaml).
    const auto points = cddr::scenario::load(dir + "/scenario.yaml").scenario.trajectory.waypoints.points_m;
    ASSERT_EQ(s.waypoints_m.size(), points.size()) << type;
    for (std::size_t i = 0; i < s.waypoints_m.size(); ++i) {
      // The scenario's numbers, copied: exact.
      EXPECT_EQ(s.waypoints_m[i][0], points[i][0]) << type << " point " << i + 1;
      EXPECT_EQ(s.waypoints_m[i][1], points[i][1]) << type << " point " << i + 1;
      EXPECT_GE(s.waypoints_m[i][0], s.view_m[0]);
      EXPECT_LE(s.waypoints_m[i][0], s.view_m[2]);
    }
    EXPECT_FALSE(s.reference_path_m.empty()) << "the reference path is still drawn whole";
  }
}

TEST(Scene, WaypointLabelsNumberFromOneAndJoinPointsThatComeBack) {
  const auto labels = waypointLabels(kPoints, 1e-9);
  ASSERT_EQ(labels.size(), 3u);
  EXPECT_EQ(labels[0].text, "1, 4");
  EXPECT_EQ(labels[1].text, "2");
  EXPECT_EQ(labels[2].text, "3");
  EXPECT_EQ(labels[2].at_m, kPoints[2]);
}

TEST(Overlay, NumbersEachWaypointBesideItsMarkerAndAddsALegendEntry) {
  const auto dir = t::makeRun(t::scratchDir("overlay_waypoints"), withTrajectory({"trajectory.type=waypoints", kPointsYaml}));
  const auto sc = cddr::runfiles::loadScene(dir + "/" + cddr::runfiles::kScene);
  const auto ts = TimeSeries::load(dir + "/timeseries.csv");
  const Scene with = buildScene(makeSceneContext(sc, ts), ts, 0.2);
  Scene without = with;
  without.waypoints_m.clear();
  TextRenderer text;
  const Frame a = overlayOnly(with, text), b = overlayOnly(without, text);
  const Viewport vp = fitViewport(with, kW, kH);
  // Label text starts 9 px right of and has its baseline 9 px above the
  // marker centre; at 15 px a digit is within 12 px up from the baseline and
  // "1, 4" within 30 px across: look in that box (plus 2 px for hinting).
  auto labelPixels = [&](const Frame& f, const Vec2& w) {
    const auto q = vp.toPixel(w);
    int n = 0;
    for (int y = int(q[1]) - 9 - 14; y <= int(q[1]) - 9 + 2; ++y)
      for (int x = int(q[0]) + 9 - 2; x <= int(q[0]) + 9 + 32; ++x) {
        const auto* p = f.pixel(x, y);
        // Text in kWaypointColor: much darker red and green than blue-ish
        // background; 40 levels from the background counts as ink.
        if (std::abs(p[0] - kBackgroundRGB[0]) > 40) ++n;
      }
    return n;
  };
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_GT(labelPixels(a, kPoints[i]), 5) << "no number beside waypoint " << i + 1;
    EXPECT_EQ(labelPixels(b, kPoints[i]), 0) << "ink beside waypoint " << i + 1 << " without waypoints";
  }
  // The legend gains one entry in the panel (x >= area width), nothing else
  // in the panel changes.
  int panel_diff = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = vp.area_width_px; x < kW; ++x)
      panel_diff += std::memcmp(a.pixel(x, y), b.pixel(x, y), 3) != 0;
  EXPECT_GT(panel_diff, 50) << "legend entry for the waypoints";
}

// ------------------------------------------------------------ rigid platforms

namespace {

/// The rectangle of attachments used below, counter-clockwise from the
/// lower left, on the synthetic 4-cable run (the paper's 0.658 m square).
const std::vector<std::array<double, 2>> kRectangle = {{-0.06, -0.04}, {0.06, -0.04}, {0.06, 0.04}, {-0.06, 0.04}};

t::SyntheticRun platformRun() {
  t::SyntheticRun p;
  p.cables = 4;
  p.attachments = kRectangle;
  return p;
}

/// The simulator's own attachment points P_i (cddr::Robot, the library the
/// plants use), for the scene's scenario at pose (x, y, theta): an
/// independent computation of what the scene draws.
cddr::Robot robotOf(const cddr::runfiles::SceneFile& sc) {
  cddr::RobotParams rp;
  for (const auto& a : sc.anchors_m) rp.anchors_m.emplace_back(a[0], a[1]);
  rp.pulleys.assign(rp.anchors_m.size(), cddr::Pulley{});
  cddr::PlatformParams pf;
  pf.inertia_kgm2 = 1.0;  // any: only the attachment points are compared
  for (const auto& b : sc.attachments_m) pf.attachments_m.emplace_back(b[0], b[1]);
  rp.platform = pf;
  return cddr::Robot(rp);
}

// The scene's P_i = X + R(theta) b_i and the library's are the same
// arithmetic on the same doubles in a different order: a few ulps of
// numbers below 1 m.
constexpr double kPoseGeometryTol_m = 1e-12;

bool samePoint(const Vec2& a, const Vec2& b, double tol) {
  return std::abs(a[0] - b[0]) <= tol && std::abs(a[1] - b[1]) <= tol;
}
std::string shown(const Vec2& p) {
  std::ostringstream s;
  s.precision(15);
  s << "(" << p[0] << ", " << p[1] << ")";
  return s.str();
}

}  // namespace

TEST(PlatformOutline, AttachmentsInConvexOrderAreTheOutlineEitherWayRound) {
  const std::vector<Vec2> ccw = {{-0.1, -0.05}, {0.1, -0.05}, {0.1, 0.05}, {-0.1, 0.05}};
  EXPECT_EQ(platformOutline(ccw, 0.01), ccw);
  const std::vector<Vec2> cw = {{0.1, -0.05}, {-0.1, -0.05}, {-0.1, 0.05}, {0.1, 0.05}};
  EXPECT_EQ(platformOutline(cw, 0.01), cw) << "clockwise, starting at another corner";
  const std::vector<Vec2> triangle = {{0, 0.1}, {-0.08, -0.05}, {0.08, -0.05}};
  EXPECT_EQ(platformOutline(triangle, 0.01), triangle);
}

TEST(PlatformOutline, CrossedOrderGivesTheConvexHull) {
  // The order 1, 3, 2, 4 of the rectangle crosses itself (a bow tie): the
  // outline is the rectangle, counter-clockwise.
  const std::vector<Vec2> bowtie = {{-0.1, -0.05}, {0.1, 0.05}, {0.1, -0.05}, {-0.1, 0.05}};
  const std::vector<Vec2> hull = platformOutline(bowtie, 0.01);
  ASSERT_EQ(hull.size(), 4u);
  double area2 = 0;   // twice the signed area (shoelace)
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const auto &p = hull[i], &q = hull[(i + 1) % hull.size()];
    area2 += p[0] * q[1] - q[0] * p[1];
    EXPECT_NE(std::find(bowtie.begin(), bowtie.end(), p), bowtie.end()) << "hull vertex " << shown(p);
  }
  // The rectangle's area, 0.2 x 0.1 m, from exact binary-ish decimals:
  // rounding of four products of order 1e-2.
  EXPECT_NEAR(area2 / 2, 0.02, 1e-15) << "counter-clockwise, the whole rectangle";
  // An interior attachment is not a vertex.
  std::vector<Vec2> with_inner = bowtie;
  with_inner.push_back({0.0, 0.01});
  EXPECT_EQ(platformOutline(with_inner, 0.01).size(), 4u);
}

TEST(PlatformOutline, CollinearGivesARectangleAlongThemAndCoincidentASquareAroundTheCentre) {
  const double h = 0.01;
  // Attachments on the x axis from -0.1 to 0.1 (middle one between): the
  // rectangle [-0.1 - h, 0.1 + h] x [-h, h].
  const auto line = platformOutline({{-0.1, 0}, {0.1, 0}, {0.02, 0}}, h);
  ASSERT_EQ(line.size(), 4u);
  for (const auto& v : line) {
    EXPECT_NEAR(std::abs(v[0]), 0.1 + h, 1e-15) << shown(v);
    EXPECT_NEAR(std::abs(v[1]), h, 1e-15) << shown(v);
  }
  // All at the centre (a momentless platform), or all at one other point:
  // the square of half side h around the centre.
  for (const Vec2& at : {Vec2{0, 0}, Vec2{0.03, -0.02}}) {
    const auto square = platformOutline({at, at, at, at}, h);
    ASSERT_EQ(square.size(), 4u);
    for (const auto& v : square) {
      EXPECT_EQ(std::abs(v[0]), h) << shown(v);
      EXPECT_EQ(std::abs(v[1]), h) << shown(v);
    }
  }
}

TEST(ScenePlatform, PolygonAndCableEndsAtThePoseAgreeWithTheLibrary) {
  const auto dir = t::makeRun(t::scratchDir("scene_platform"), platformRun());
  const auto sc = cddr::runfiles::loadScene(dir + "/" + cddr::runfiles::kScene);
  const auto ts = TimeSeries::load(dir + "/timeseries.csv");
  ASSERT_TRUE(ts.platform());
  const auto ctx = makeSceneContext(sc, ts);
  const auto anchors = sc.anchors_m;
  const cddr::Robot robot = robotOf(sc);
  using Col = cddr::runfiles::Column;
  // At a row (t = 0.2 s: row 200 of the 1 kHz series) the pose is the CSV's
  // numbers as they are; between rows (0.1234 s) the interpolated ones.
  for (const double t_s : {0.2, 0.1234}) {
    const Scene s = buildScene(ctx, ts, t_s);
    ASSERT_TRUE(s.platform && s.reference_platform);
    const double x = ts.interpolate(Col::X, t_s), y = ts.interpolate(Col::Y, t_s);
    const double theta = ts.interpolate(Col::Theta, t_s);
    const double xr = ts.interpolate(Col::XR, t_s), yr = ts.interpolate(Col::YR, t_s);
    const double thetar = ts.interpolate(Col::ThetaR, t_s);
    EXPECT_NEAR(s.platform->theta_rad, theta, kInterpTol);
    EXPECT_NEAR(s.etheta_rad, ts.interpolate(Col::ETheta, t_s), kInterpTol);
    const auto q = robot.pose(cddr::Vec2(x, y), theta), q_r = robot.pose(cddr::Vec2(xr, yr), thetar);
    ASSERT_EQ(s.cables.size(), kRectangle.size());
    ASSERT_EQ(s.platform->attachments_m.size(), kRectangle.size());
    // The rectangle's attachments are in order: the outline is P_1 .. P_4,
    // and the reference outline the same points at (X_R, theta_R).
    ASSERT_EQ(s.platform->outline_m.size(), kRectangle.size());
    ASSERT_EQ(s.reference_platform->outline_m.size(), kRectangle.size());
    for (int i = 0; i < int(kRectangle.size()); ++i) {
      const cddr::Vec2 p = robot.attachmentPoint(q, i), p_r = robot.attachmentPoint(q_r, i);
      const Vec2 P{p.x(), p.y()}, P_r{p_r.x(), p_r.y()};
      EXPECT_TRUE(samePoint(s.cables[i].end_m, P, kPoseGeometryTol_m))
          << "t = " << t_s << ", cable " << i + 1 << " ends at " << shown(s.cables[i].end_m) << ", the library's P_i is "
          << shown(P) << " (tolerance " << kPoseGeometryTol_m << " m)";
      EXPECT_TRUE(samePoint(s.platform->attachments_m[i], P, kPoseGeometryTol_m)) << "t = " << t_s << ", P_" << i + 1;
      EXPECT_TRUE(samePoint(s.platform->outline_m[i], P, kPoseGeometryTol_m)) << "t = " << t_s << ", outline vertex " << i + 1;
      EXPECT_TRUE(samePoint(s.reference_platform->outline_m[i], P_r, kPoseGeometryTol_m))
          << "t = " << t_s << ", reference outline vertex " << i + 1 << " at " << shown(s.reference_platform->outline_m[i])
          << ", the library's P_i(X_R, theta_R) is " << shown(P_r);
      EXPECT_EQ(s.cables[i].anchor_m[0], anchors[i][0]);
      EXPECT_EQ(s.cables[i].anchor_m[1], anchors[i][1]);
    }
    // The theta mark: from X along the platform's x axis, to the outline's
    // far side (b_x = 0.06 m), so at angle theta.
    const Vec2 d{s.platform->axis_end_m[0] - x, s.platform->axis_end_m[1] - y};
    EXPECT_NEAR(std::atan2(d[1], d[0]), theta, 1e-12) << "the mark's direction is theta";
    EXPECT_NEAR(std::hypot(d[0], d[1]), 0.06, kPoseGeometryTol_m) << "the mark reaches the outline's +x side";
    EXPECT_TRUE(samePoint(s.platform->center_m, {x, y}, 0)) << "the centre is X";
  }
}

TEST(ScenePlatform, QuarterTurnByHand) {
  // A series held at X = (0.1, -0.05) m, theta = pi/2: R(theta) b = (-b_y, b_x),
  // so P_1 = (0.1 + 0.04, -0.05 - 0.06) and so on; cos(pi/2) = 6e-17 in
  // doubles, far below the tolerance.
  const auto dir = t::makeRun(t::scratchDir("scene_platform_quarter"), platformRun());
  const auto sc = cddr::runfiles::loadScene(dir + "/" + cddr::runfiles::kScene);
  const auto names = cddr::runfiles::header(4, false, /*platform=*/true);
  std::string text = joined(names);
  for (const double t : {0.0, 1.0}) {
    std::vector<std::string> cells;
    for (const auto& n : names) {
      std::ostringstream v;
      v.precision(17);
      v << (n == "t_s" ? t : n == "x_m" ? 0.1 : n == "y_m" ? -0.05 : n == "theta_rad" ? M_PI / 2 : n == "t1_N" ? 1.0 : 0.0);
      cells.push_back(v.str());
    }
    text += joined(cells);
  }
  const auto ts = TimeSeries::parse(text, "quarter.csv");
  const Scene s = buildScene(makeSceneContext(sc, ts), ts, 0.5);
  ASSERT_TRUE(s.platform);
  for (std::size_t i = 0; i < kRectangle.size(); ++i) {
    const Vec2 expected{0.1 - kRectangle[i][1], -0.05 + kRectangle[i][0]};
    EXPECT_TRUE(samePoint(s.cables[i].end_m, expected, kPoseGeometryTol_m))
        << "cable " << i + 1 << ": found " << shown(s.cables[i].end_m) << ", expected " << shown(expected);
  }
  EXPECT_TRUE(samePoint(s.platform->axis_end_m, {0.1, -0.05 + 0.06}, kPoseGeometryTol_m))
      << "the theta mark points up: " << shown(s.platform->axis_end_m);
  // The reference pose is (0, 0, 0) in this series: the b_i themselves.
  for (std::size_t i = 0; i < kRectangle.size(); ++i)
    EXPECT_TRUE(samePoint(s.reference_platform->outline_m[i], {kRectangle[i][0], kRectangle[i][1]}, kPoseGeometryTol_m));
}

TEST(ScenePlatform, TheViewHoldsThePlatformAlongItsPath) {
  const auto dir = t::makeRun(t::scratchDir("scene_platform_view"), platformRun());
  const auto sc = cddr::runfiles::loadScene(dir + "/" + cddr::runfiles::kScene);
  const auto ts = TimeSeries::load(dir + "/timeseries.csv");
  const auto ctx = makeSceneContext(sc, ts);
  for (double t_s = 0; t_s <= 0.5; t_s += 0.05) {
    const Scene s = buildScene(ctx, ts, t_s);
    ASSERT_TRUE(s.platform);
    for (const auto& v : s.platform->outline_m) {
      EXPECT_GE(v[0], ctx.view_m[0]); EXPECT_LE(v[0], ctx.view_m[2]);
      EXPECT_GE(v[1], ctx.view_m[1]); EXPECT_LE(v[1], ctx.view_m[3]);
    }
  }
}

TEST(ScenePlatform, ScenarioAndColumnsMustAgree) {
  t::SyntheticRun point_mass;
  point_mass.cables = 4;   // as many cables as the platform's run: only the platform differs
  const auto pm = t::makeRun(t::scratchDir("scene_agree_point"), point_mass);
  const auto pf = t::makeRun(t::scratchDir("scene_agree_platform"), platformRun());
  const auto sc_pm = cddr::runfiles::loadScene(pm + "/" + cddr::runfiles::kScene);
  const auto sc_pf = cddr::runfiles::loadScene(pf + "/" + cddr::runfiles::kScene);
  const auto ts_pm = TimeSeries::load(pm + "/timeseries.csv");
  const auto ts_pf = TimeSeries::load(pf + "/timeseries.csv");
  for (const auto& [sc, ts, expect] :
       {std::tuple{&sc_pf, &ts_pm, "has no orientation column theta_rad but the scene has a platform"},
        std::tuple{&sc_pm, &ts_pf, "has the platform's orientation columns (theta_rad, ...) but the scene has no"}}) {
    try {
      makeSceneContext(*sc, *ts);
      FAIL() << "expected a refusal: " << expect;
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(expect), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("timeseries.csv"), std::string::npos) << "names the file: " << e.what();
    }
  }
}

TEST(ScenePlatform, TangentExitsDrawTheFreeSpanFromTheTangentPoint) {
  // robot.pulley.exit tangent: each cable is drawn from the point E_i where
  // it leaves its drum (centre A_i, radius r). Checked by construction, not
  // by the library: E_i is on the drum, the span E_i -> P_i is perpendicular
  // to the radius there, and it leaves on the side the wrap names
  // (((E - C) x (P - E)) . z > 0 for ccw).
  const auto dir = t::makeRun(t::scratchDir("scene_tangent"), platformRun());
  const std::vector<std::string> wraps = {"ccw", "cw", "ccw", "cw"};
  const auto sc = cddr::scenario::describe(cddr::scenario::load(
      dir + "/scenario.yaml", {"robot.pulley.exit=tangent", "robot.pulley.wrap=[ccw, cw, ccw, cw]"}));
  const auto ts = TimeSeries::load(dir + "/timeseries.csv");
  const auto anchors = sc.anchors_m;
  const double r = sc.pulley_radius_m[0];
  constexpr double kTol_m = 1e-12;  // a few operations on lengths of order 1 m
  for (const double t_s : {0.0, 0.1234, 0.3}) {
    const Scene s = buildScene(makeSceneContext(sc, ts), ts, t_s);
    ASSERT_EQ(s.cables.size(), anchors.size());
    for (std::size_t i = 0; i < anchors.size(); ++i) {
      const Vec2 C{anchors[i][0], anchors[i][1]}, E = s.cables[i].anchor_m, P = s.cables[i].end_m;
      const double ex = E[0] - C[0], ey = E[1] - C[1], sx = P[0] - E[0], sy = P[1] - E[1];
      EXPECT_NEAR(std::hypot(ex, ey), r, kTol_m) << "t = " << t_s << ", cable " << i + 1 << ": E at " << shown(E)
                                                 << " is not on the drum of radius " << r << " m round " << shown(C);
      EXPECT_NEAR((ex * sx + ey * sy) / std::hypot(sx, sy), 0, kTol_m)
          << "t = " << t_s << ", cable " << i + 1 << ": the span is not tangent at E";
      const double side = ex * sy - ey * sx;
      EXPECT_GT(wraps[i] == "ccw" ? side : -side, 0) << "t = " << t_s << ", cable " << i + 1 << " leaves on the wrong side for "
                                                      << wraps[i];
    }
  }
  // Centre exits (the scenario as written): every cable from its anchor.
  const auto centre = cddr::runfiles::loadScene(dir + "/" + cddr::runfiles::kScene);
  const Scene s = buildScene(makeSceneContext(centre, ts), ts, 0.3);
  for (std::size_t i = 0; i < anchors.size(); ++i)
    EXPECT_EQ(s.cables[i].anchor_m, (Vec2{anchors[i][0], anchors[i][1]})) << "cable " << i + 1;
}

TEST(ScenePlatform, PointMassSceneHasNoPlatformAndItsCablesEndAtX) {
  const auto dir = t::makeRun(t::scratchDir("scene_point_mass"), {});
  const auto sc = cddr::runfiles::loadScene(dir + "/" + cddr::runfiles::kScene);
  const auto ts = TimeSeries::load(dir + "/timeseries.csv");
  EXPECT_FALSE(ts.platform());
  const auto ctx = makeSceneContext(sc, ts);
  EXPECT_TRUE(ctx.attachments_b_m.empty());
  const Scene s = buildScene(ctx, ts, 0.2);
  EXPECT_FALSE(s.platform);
  EXPECT_FALSE(s.reference_platform);
  for (const auto& c : s.cables) EXPECT_EQ(c.end_m, s.mass_m);
}

TEST(Overlay, PlatformShowsThetaAndItsErrorBesideThePositionError) {
  const auto dir = t::makeRun(t::scratchDir("overlay_platform"), platformRun());
  const auto sc = cddr::runfiles::loadScene(dir + "/" + cddr::runfiles::kScene);
  const auto ts = TimeSeries::load(dir + "/timeseries.csv");
  const Scene with = buildScene(makeSceneContext(sc, ts), ts, 0.2);
  Scene without = with;
  without.platform.reset();
  without.reference_platform.reset();
  TextRenderer text;
  const Frame a = overlayOnly(with, text), b = overlayOnly(without, text);
  // The theta line sits 24 px under the e_x, e_y line: the panel's text
  // starts 24 px right of the drawing area, the e_x line's baseline is at
  // 40 + 44 + 48 + 28 = 160 px (title, time, |e|); rows 170 .. 186 hold the
  // theta line's glyphs (16 px font, baseline 184) and nothing without it.
  const Viewport vp = fitViewport(with, kW, kH);
  int ink_with = 0, ink_without = 0;
  for (int y = 170; y <= 186; ++y)
    for (int x = vp.area_width_px + 24; x < vp.area_width_px + 300; ++x) {
      ink_with += a.pixel(x, y)[0] < 150;
      ink_without += b.pixel(x, y)[0] < 150;
    }
  EXPECT_GT(ink_with, 100) << "the theta line's glyphs";
  EXPECT_EQ(ink_without, 0) << "a point mass's panel has no theta line";
  // The numbers shown are the columns' (theta_rad, etheta_rad) at t, in
  // degrees; the CSV holds 10 significant digits, so 1e-6 deg is loose.
  const double theta_deg = with.platform->theta_rad * 180 / M_PI, etheta_deg = with.etheta_rad * 180 / M_PI;
  EXPECT_NEAR(theta_deg, 0.1 * std::sin(2 * M_PI * 0.2 / 0.5) * 180 / M_PI - 0.01 * std::cos(2 * M_PI * 0.2 / 0.5) * 180 / M_PI,
              1e-6)
      << "theta shown from the theta_rad column (CSV written with 10 digits)";
  EXPECT_NEAR(etheta_deg, 0.01 * std::cos(2 * M_PI * 0.2 / 0.5) * 180 / M_PI, 1e-6);
}
