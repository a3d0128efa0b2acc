// Time series parsing, the Scene built from it, and frame timing. No GL.
#include "synthetic_run.hpp"

#include <cddr/render/render.hpp>
#include <cddr/render/scene.hpp>
#include <cddr/render/timeseries.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <sstream>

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
