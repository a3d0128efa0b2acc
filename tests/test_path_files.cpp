// The path files a scenario names (scenarios/loader/path_files.cpp): the CSV
// of t, x, y and the G-code subset, their line-numbered errors, and the
// geometry a G-code program gives through makePath.
#include "path_files.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace cddr::scenario {
namespace {

using ::testing::HasSubstr;

std::string csvError(const std::string& text) {
  try {
    parsePathCsv(text, "p.csv");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an error for:\n" << text;
  return "";
}

std::string gcodeError(const std::string& text) {
  try {
    parseGcode(text, "d.gcode", Vec2::Zero());
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an error for:\n" << text;
  return "";
}

TEST(PathCsv, ReadsRowsAfterAHeaderAndComments) {
  const SampledPath p = parsePathCsv("# a path\nt,x,y\n0, 0, 0\n\n0.5, 0.1, -0.2\n1.0,0.2,0\n", "p.csv");
  ASSERT_EQ(p.t_s.size(), 3u);
  EXPECT_EQ(p.t_s[1], 0.5);
  EXPECT_EQ(p.points_m[1], Vec2(0.1, -0.2));
}

TEST(PathCsv, BadRowsAreNamedWithTheirLine) {
  EXPECT_THAT(csvError("t,x,y\n0,0,0\n0.5,0.1,0\n0.4,0.2,0\n"), HasSubstr("p.csv:4: time 0.4 s is not after"));
  EXPECT_THAT(csvError("t,x,y\n0,0,0\n1,nan,0\n"), HasSubstr("p.csv:3: x = nan is not finite"));
  EXPECT_THAT(csvError("0,0,0\n1,0.1\n"), HasSubstr("p.csv:2: expected 3 fields"));
  EXPECT_THAT(csvError("0,0,0\n1,0.1,abc\n"), HasSubstr("p.csv:2: y is not a number: `abc`"));
  EXPECT_THAT(csvError("t,x,y\n0,0,0\n"), HasSubstr("at least 2 rows"));
  EXPECT_THAT(csvError("0.1,0,0\n1,0,0\n"), HasSubstr("p.csv:1: the first time must be 0 s"));
}

TEST(Gcode, LinesArcsUnitsAndModes) {
  const auto segs = parseGcode(
      "G21 G90 (millimetres)\nG0 X10 Y0\nG1 X10 Y20 F600 ; up\nG91\nG1 X5\nG90 G3 X25 Y20 I5 J0\nG20 G1 X1 Y1\nM30\n",
      "d.gcode", Vec2(0.1, 0.0));
  ASSERT_EQ(segs.size(), 5u);
  EXPECT_EQ(segs[0].start_m, Vec2(0.1, 0.0));  // the program's origin is at the offset
  EXPECT_NEAR((segs[0].end_m - Vec2(0.11, 0.0)).norm(), 0, 1e-15);
  EXPECT_TRUE(std::isinf(segs[0].max_speed_mps)) << "G0 moves at the path's own speed limit";
  EXPECT_NEAR(segs[1].max_speed_mps, 600 * 1e-3 / 60, 1e-15) << "F600 mm/min = 0.01 m/s";
  EXPECT_NEAR((segs[2].end_m - Vec2(0.115, 0.02)).norm(), 0, 1e-15) << "G91: X5 is relative";
  EXPECT_TRUE(segs[3].arc);
  EXPECT_TRUE(segs[3].ccw);
  EXPECT_NEAR((segs[3].center_m - Vec2(0.12, 0.02)).norm(), 0, 1e-15);
  EXPECT_NEAR((segs[4].end_m - Vec2(0.1254, 0.0254)).norm(), 0, 1e-15) << "G20: inches";
}

TEST(Gcode, UnsupportedWordsAndBadMovesAreNamedWithTheirLine) {
  EXPECT_THAT(gcodeError("G1 X1 F100\nG17\n"), HasSubstr("d.gcode:2: unsupported word G17"));
  EXPECT_THAT(gcodeError("G1 X1 F100\nT1 M6\n"), HasSubstr("d.gcode:2: unsupported word T1"));
  EXPECT_THAT(gcodeError("G1 X1 Z2 F100\n"), HasSubstr("d.gcode:1: Z moves are not supported"));
  EXPECT_THAT(gcodeError("G1 X1\n"), HasSubstr("d.gcode:1: G1 needs a feed rate F"));
  EXPECT_THAT(gcodeError("G0 X10\nG2 X30 Y0 I5 J0 F100\n"), HasSubstr("d.gcode:2: the arc's end is"));
  EXPECT_THAT(gcodeError("G2 X10 Y0 R5 F100\n"), HasSubstr("d.gcode:1: unsupported word R5"));
  EXPECT_THAT(gcodeError("G1 X1 F100\nM2\nG1 X2\n"), HasSubstr("d.gcode:3: a word after the program's end"));
  EXPECT_THAT(gcodeError("(nothing)\n"), HasSubstr("d.gcode: the program has no moves"));
}

TEST(Gcode, AnArcProgramReproducesItsCircle) {
  // The D of scenarios/paths/letter_d.gcode, traversed by makePath: every
  // 1 ms sample on the bowl lies on its circle (centre (0, 0), radius
  // 80 mm) to 1e-9 m (the first move, from the program's origin, and the
  // lines all have x <= 0).
  const auto segs = parseGcode(
      "G0 X-50 Y-80\nG1 X-50 Y80 F6000\nG1 X0 Y80\nG2 X0 Y-80 I0 J-80\nG1 X-50 Y-80\n", "d.gcode", Vec2::Zero());
  PathParams pp;
  pp.segments = segs;
  pp.profile = SpeedProfile::SCurve;
  pp.limits = MotionLimits{0.3, 3.0, 60.0};
  const auto path = makePath(pp);
  double worst = 0;
  long onArc = 0;
  for (double t = 0; t <= path->duration(); t += 1e-3) {
    const Vec2 X = path->at(t).X;
    if (X.x() > 1e-12) {  // the bowl is the only part with x > 0
      worst = std::max(worst, std::abs(X.norm() - 0.08));
      ++onArc;
    }
  }
  EXPECT_GT(onArc, 100);
  EXPECT_LT(worst, 1e-9) << "largest distance from the bowl's circle, m (tolerance 1e-9)";
  // The limits at every 1 ms sample: |Xd| <= v_max, |Xdd| <= a_max, and the
  // jerk, as the difference of Xdd over 1 ms (an average of the jerk, so
  // bounded by j_max too), within limit x (1 + 1e-9).
  double v = 0, a = 0, j = 0;
  Vec2 lastXdd = path->at(0).Xdd;
  for (double t = 1e-3; t <= path->duration(); t += 1e-3) {
    const Reference r = path->at(t);
    v = std::max(v, r.Xd.norm());
    a = std::max(a, r.Xdd.norm());
    j = std::max(j, (r.Xdd - lastXdd).norm() / 1e-3);
    lastXdd = r.Xdd;
  }
  EXPECT_LE(v, 0.3 * (1 + 1e-9)) << "peak speed, m/s";
  EXPECT_LE(a, 3.0 * (1 + 1e-9)) << "peak acceleration, m/s^2";
  EXPECT_LE(j, 60.0 * (1 + 1e-9)) << "peak jerk (1 ms differences), m/s^3";
  EXPECT_GT(j, 0.9 * 60.0) << "the profile uses its jerk limit";
}

}  // namespace
}  // namespace cddr::scenario
