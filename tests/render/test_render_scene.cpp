// Time series parsing, the Scene built from it, and frame timing. No GL.
#include "synthetic_run.hpp"

#include <cddr/render/render.hpp>
#include <cddr/render/scene.hpp>
#include <cddr/render/timeseries.hpp>
#include <cddr/render/overlay.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>
#include <cstring>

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
  const auto sc = cddr::scenario::loadScenario(dir + "/scenario.yaml");
  const auto ts = TimeSeries::load(dir + "/timeseries.csv");
  const auto ctx = makeSceneContext(sc, ts);
  const auto anchors = cddr::scenario::anchorPositions(sc.robot);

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
    EXPECT_EQ(s.pulleys[i].radius_m, sc.robot.pulley.radius);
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
    const auto sc = cddr::scenario::loadScenario(dir + "/scenario.yaml");
    const auto ts = TimeSeries::load(dir + "/timeseries.csv");
    const auto ctx = makeSceneContext(sc, ts);
    const Scene s = buildScene(ctx, ts, 0.2);
    if (!c.marked) {
      EXPECT_TRUE(s.waypoints_m.empty()) << sc.trajectory.type;
      continue;
    }
    ASSERT_EQ(s.waypoints_m.size(), sc.trajectory.points.size()) << sc.trajectory.type;
    for (std::size_t i = 0; i < s.waypoints_m.size(); ++i) {
      // The scenario's numbers, copied: exact.
      EXPECT_EQ(s.waypoints_m[i][0], sc.trajectory.points[i][0]) << sc.trajectory.type << " point " << i + 1;
      EXPECT_EQ(s.waypoints_m[i][1], sc.trajectory.points[i][1]) << sc.trajectory.type << " point " << i + 1;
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
  const auto sc = cddr::scenario::loadScenario(dir + "/scenario.yaml");
  const auto ts = TimeSeries::load(dir + "/timeseries.csv");
  const Scene with = buildScene(makeSceneContext(sc, ts), ts, 0.2);
  Scene without = with;
  without.waypoints_m.clear();
  // 1280x720: the scale where the overlay's sizes are specified (u = 1).
  constexpr int kW = 1280, kH = 720;
  TextRenderer text;
  auto draw = [&](const Scene& s) {
    Frame f;
    f.resize(kW, kH);
    for (std::size_t i = 0; i < f.rgba.size(); ++i) f.rgba[i] = i % 4 == 3 ? 255 : kBackgroundRGB[i % 4];
    drawOverlay(f, s, text);
    return f;
  };
  const Frame a = draw(with), b = draw(without);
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
