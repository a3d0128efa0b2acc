// The 1-D speed profiles' closed forms and the waypoints' interpolation
// (paths.hpp), against central differences and sampled limits.

#include "paths_test_support.hpp"

namespace cddr {
namespace {

using namespace cddr::paths_test;

// ============================================================ 1-D profiles
TEST(SpeedProfile, SCurveReachesTheDistanceExactlyInEveryCase) {
  const double v = 0.8, a = 3.0, j = 40.0;  // v j = 32 >= a^2 = 9: ap = a when v is reached
  // Long (cruise), medium (a reached, v not: 2 a^3 / j^2 = 0.03375 <= D < v (v/a + a/j) = 0.2733),
  // short (neither: D < 0.03375).
  for (double D : {1.5, 0.1, 0.01}) {
    const auto p = detail::RestToRest::sCurve(D, v, a, j);
    const double T = p.duration();
    EXPECT_EQ(p.at(T).s, D) << "D = " << D << ": s(T) must be D exactly";
    EXPECT_EQ(p.at(T + 1).s, D);
    // Just before the end: at rest in the limit, s = D - j u^3 / 6.
    const double u = 1e-4;
    const auto q = p.at(T - u);
    EXPECT_NEAR(q.s, D - j * u * u * u / 6, 1e-15) << "D = " << D << " (round-off of D ~ 1 m)";
    EXPECT_NEAR(q.sd, j * u * u / 2, 1e-15);
    // Continuity: sampled every 10 us, no value jumps more than its
    // derivative's bound allows over the step.
    const double dt = 1e-5;
    auto prev = p.at(0);
    double maxV = 0, maxA = 0, maxJ = 0;
    for (double t = dt; t <= T + dt; t += dt) {
      const auto r = p.at(t);
      EXPECT_LE(std::abs(r.s - prev.s), v * dt * (1 + 1e-9)) << "D = " << D << " t = " << t;
      EXPECT_LE(std::abs(r.sd - prev.sd), a * dt * (1 + 1e-9)) << "D = " << D << " t = " << t;
      EXPECT_LE(std::abs(r.sdd - prev.sdd), j * dt * (1 + 1e-9)) << "D = " << D << " t = " << t;
      maxV = std::max(maxV, r.sd), maxA = std::max(maxA, std::abs(r.sdd)), maxJ = std::max(maxJ, std::abs(r.sddd));
      prev = r;
    }
    EXPECT_LE(maxV, v * (1 + kLimitMargin));
    EXPECT_LE(maxA, a * (1 + kLimitMargin));
    EXPECT_LE(maxJ, j);
  }
}

TEST(SpeedProfile, SCurveDurationsAreTheTimeOptimalClosedForms) {
  const double v = 0.8, a = 3.0, j = 40.0;
  constexpr double kTol = 1e-12;  // relative: closed forms, round-off only
  {  // Long: T = D / v + v / a + a / j.
    const double D = 1.5, expected = D / v + v / a + a / j;
    const double T = detail::RestToRest::sCurve(D, v, a, j).duration();
    EXPECT_NEAR(T, expected, kTol * expected) << "long move: expected " << expected << " s, found " << T;
  }
  {  // Medium: no cruise, T = 2 (vp / a + a / j) with D = vp^2 / a + vp a / j.
    const double D = 0.1;
    const auto p = detail::RestToRest::sCurve(D, v, a, j);
    const double vp = p.peakSpeed();
    EXPECT_LT(vp, v);
    EXPECT_DOUBLE_EQ(p.peakAcceleration(), a);
    EXPECT_NEAR(vp * vp / a + vp * a / j, D, kTol * D) << "the peak speed solves D = vp^2/a + vp a/j";
    EXPECT_NEAR(p.duration(), 2 * (vp / a + a / j), kTol);
  }
  {  // Short: four jerk phases of Tj, D = 2 j Tj^3, T = 4 (D / (2 j))^(1/3).
    const double D = 0.01, expected = 4 * std::cbrt(D / (2 * j));
    const auto p = detail::RestToRest::sCurve(D, v, a, j);
    EXPECT_LT(p.peakAcceleration(), a);
    EXPECT_NEAR(p.duration(), expected, kTol * expected) << "short move";
  }
  {  // Speed reached before the acceleration (v j < a^2): ap = sqrt(v j), T = D / v + 2 sqrt(v / j).
    const double vs = 0.1, D = 1.0, expected = D / vs + 2 * std::sqrt(vs / j);
    const auto p = detail::RestToRest::sCurve(D, vs, a, j);
    EXPECT_NEAR(p.peakAcceleration(), std::sqrt(vs * j), 1e-12);
    EXPECT_NEAR(p.duration(), expected, kTol * expected);
  }
}

TEST(SpeedProfile, TrapezoidDurations) {
  const double v = 0.8, a = 3.0;
  constexpr double kTol = 1e-12;  // relative, round-off only
  const double Tlong = detail::RestToRest::trapezoidal(1.0, v, a).duration();
  EXPECT_NEAR(Tlong, 1.0 / v + v / a, kTol * Tlong);
  const double Tshort = detail::RestToRest::trapezoidal(0.1, v, a).duration();  // 0.1 < v^2 / a = 0.213
  EXPECT_NEAR(Tshort, 2 * std::sqrt(0.1 / a), kTol * Tshort);
  EXPECT_EQ(detail::RestToRest::trapezoidal(0.1, v, a).at(Tshort).s, 0.1);
}

TEST(SpeedProfile, ALinePathHasTheProfilesDurationAndEndsExactlyAtItsEnd) {
  PathParams p;
  p.limits = testLimits();
  const Vec2 a(0.1, -0.2), b(1.3, 0.7);  // 1.5 m long
  p.segments = {line(a, b)};
  auto path = makePath(p);
  const MotionLimits& l = p.limits;
  const double expected = 1.5 / l.max_speed_mps + l.max_speed_mps / l.max_acceleration_mps2 +
                          l.max_acceleration_mps2 / l.max_jerk_mps3;
  EXPECT_NEAR(path->duration(), expected, 1e-12 * expected) << "d/v + v/a + a/j";
  const Reference end = path->at(path->duration());
  EXPECT_EQ(end.X, b);
  EXPECT_EQ(end.Xd, Vec2::Zero());
  // The S-curve reaches both limits on a long line.
  const SampledLimits m = sampleLimits(*path);
  EXPECT_NEAR(m.speed, l.max_speed_mps, 1e-9 * l.max_speed_mps) << "cruise at v_max";
  EXPECT_GT(m.acceleration, l.max_acceleration_mps2 * (1 - 1e-9)) << "a constant-acceleration phase at a_max";
}

// ================================================================ waypoints
class WaypointsByInterpolation : public ::testing::TestWithParam<WaypointInterpolation> {};

TEST_P(WaypointsByInterpolation, PassThroughTheirPointsAtTheirTimesAndHoldTheEnds) {
  const WaypointParams w = testWaypoints(GetParam());
  auto tr = makeWaypoints(w);
  EXPECT_DOUBLE_EQ(tr->duration(), w.times_s.back());
  EXPECT_EQ(tr->markers(), w.points_m);
  // At t_i the segment starting there gives c0 = p_i exactly; from the left,
  // the segment ending there gives sum c_k: round-off of ~10 terms of <= 1 m.
  constexpr double kTol = 1e-12;
  for (std::size_t i = 0; i < w.points_m.size(); ++i) {
    const double t = w.times_s[i];
    EXPECT_LT((tr->at(t).X - w.points_m[i]).norm(), kTol) << "point " << i << " at t = " << t << ": found "
                                                          << str(tr->at(t).X) << ", expected " << str(w.points_m[i]);
    // Left limit at t - 1e-12 s: moves by |Xd| 1e-12 s <= 1e-12 m more.
    EXPECT_LT((tr->at(t - 1e-12).X - w.points_m[i]).norm(), 2 * kTol) << "point " << i << " from the left";
  }
  // At rest before 0 and after the end, and at both ends (clamped).
  EXPECT_EQ(tr->at(-1).X, w.points_m.front());
  EXPECT_EQ(tr->at(10).X, w.points_m.back());
  EXPECT_EQ(tr->at(10).Xd, Vec2::Zero());
  EXPECT_LT(tr->at(1e-12).Xd.norm(), 1e-10) << "zero velocity at the first point (|Xdd| 1e-12 s ~ 1e-11 m/s)";
  EXPECT_LT(tr->at(w.times_s.back() - 1e-12).Xd.norm(), 1e-10) << "zero velocity at the last point";
}

TEST_P(WaypointsByInterpolation, DerivativesMatchCentralDifferences) {
  auto tr = makeWaypoints(testWaypoints(GetParam()));
  // J = 200 m/s^3: points <= 0.26 m apart over >= 0.5 s have jerks of order
  // 60 d / T^3 ~ 120 m/s^3 at most (the quintic's peak jerk); no skipped
  // step confirms the bound (every interpolation has a continuous Xdd).
  const DerivativeStats st = checkDerivatives(*tr, 200.0, "waypoints " + std::to_string(int(GetParam())));
  EXPECT_EQ(st.steps, 0) << "Xdd is continuous for every interpolation";
}

TEST_P(WaypointsByInterpolation, AccelerationIsContinuousAtTheInteriorPoints) {
  // C2: Xdd(t_i + d) - Xdd(t_i - d) <= 2 d J for d = 1e-9 s and J = 200
  // m/s^3, i.e. 4e-7 m/s^2 (plus round-off 1e-12), where a C1 spline would
  // step by O(1 m/s^2).
  const WaypointParams w = testWaypoints(GetParam());
  auto tr = makeWaypoints(w);
  const double d = 1e-9, tol = 2 * d * 200.0 + 1e-12;
  for (std::size_t i = 1; i + 1 < w.times_s.size(); ++i) {
    const double t = w.times_s[i];
    const double jump = (tr->at(t + d).Xdd - tr->at(t - d).Xdd).norm();
    EXPECT_LE(jump, tol) << "Xdd at point " << i << ": left " << str(tr->at(t - d).Xdd) << ", right "
                         << str(tr->at(t + d).Xdd) << ", expected the same to " << tol;
    const double vjump = (tr->at(t + d).Xd - tr->at(t - d).Xd).norm();
    EXPECT_LE(vjump, 2 * d * 10.0 + 1e-12) << "Xd at point " << i << " (|Xdd| < 10 m/s^2)";
  }
}

INSTANTIATE_TEST_SUITE_P(Interpolations, WaypointsByInterpolation,
                         ::testing::Values(WaypointInterpolation::Cubic, WaypointInterpolation::QuinticStop,
                                           WaypointInterpolation::QuinticPass));

TEST(Waypoints, QuinticStopIsAtRestAtEveryPoint) {
  const WaypointParams w = testWaypoints(WaypointInterpolation::QuinticStop);
  auto tr = makeWaypoints(w);
  for (std::size_t i = 0; i < w.points_m.size(); ++i) {
    const double t = w.times_s[i];
    // At t_i exactly: c1 = c2 = 0, so Xd = Xdd = 0 to round-off.
    EXPECT_LT(tr->at(t).Xd.norm(), 1e-12) << "point " << i;
    EXPECT_LT(tr->at(t).Xdd.norm(), 1e-12) << "point " << i;
    // From the left, 1e-9 s before: Xd ~ J d^2 / 2, Xdd ~ J d with J <= 200 m/s^3.
    EXPECT_LT(tr->at(t - 1e-9).Xd.norm(), 1e-12) << "point " << i << " from the left";
    EXPECT_LT(tr->at(t - 1e-9).Xdd.norm(), 200 * 1e-9) << "point " << i << " from the left";
  }
}

TEST(Waypoints, QuinticPassTakesTheSplinesVelocityAndAccelerationAtInteriorPoints) {
  auto cubic = makeWaypoints(testWaypoints(WaypointInterpolation::Cubic));
  const WaypointParams w = testWaypoints(WaypointInterpolation::QuinticPass);
  auto pass = makeWaypoints(w);
  constexpr double kTol = 1e-12;  // both evaluate the same knot values at s = 0
  for (std::size_t i = 1; i + 1 < w.times_s.size(); ++i) {
    const double t = w.times_s[i];
    EXPECT_LT((pass->at(t).Xd - cubic->at(t).Xd).norm(), kTol) << "point " << i;
    EXPECT_LT((pass->at(t).Xdd - cubic->at(t).Xdd).norm(), kTol) << "point " << i;
    EXPECT_GT(pass->at(t).Xd.norm(), 0.1) << "point " << i << ": passes through, not at rest";
  }
  // Ends at rest with zero acceleration (the cubic has its clamped-end curvature).
  EXPECT_LT(pass->at(1e-9).Xdd.norm(), 1e-6) << "J d with d = 1e-9 s";
  EXPECT_GT(cubic->at(1e-9).Xdd.norm(), 0.1) << "the clamped cubic starts with an acceleration";
}

TEST(Waypoints, CubicSplineOfTwoPointsIsTheClampedCubic) {
  // x(t) = d (3 s^2 - 2 s^3), s = t / T: the only cubic at rest at both ends.
  WaypointParams w;
  w.points_m = {{0.1, 0.2}, {0.4, -0.2}};
  w.times_s = {0, 0.8};
  auto tr = makeWaypoints(w);
  const Vec2 d = w.points_m[1] - w.points_m[0];
  for (double t : {0.1, 0.35, 0.6}) {
    const double s = t / 0.8;
    const Vec2 X = w.points_m[0] + d * (3 * s * s - 2 * s * s * s);
    EXPECT_LT((tr->at(t).X - X).norm(), 1e-15 * 16) << "t = " << t << " (round-off)";
    EXPECT_LT((tr->at(t).Xdd - d * (6 - 12 * s) / 0.64).norm(), 1e-12) << "t = " << t;
  }
}

TEST(Waypoints, TimesFromTheLimitsKeepQuinticStopWithinThem) {
  WaypointParams w = testWaypoints(WaypointInterpolation::QuinticStop);
  w.times_s.clear();
  w.max_speed_mps = 0.5;
  w.max_acceleration_mps2 = 2.0;
  auto tr = makeWaypoints(w);
  const SampledLimits m = sampleLimits(*tr);
  // Each segment reaches one of its limits exactly (its T is the larger of
  // the two minimum times), at a sample to within (1 ms)^2 curvature: 1e-3.
  const double ratio = std::max(m.speed / w.max_speed_mps, m.acceleration / w.max_acceleration_mps2);
  EXPECT_LE(m.speed, w.max_speed_mps * (1 + kLimitMargin)) << "found " << m.speed;
  EXPECT_LE(m.acceleration, w.max_acceleration_mps2 * (1 + kLimitMargin)) << "found " << m.acceleration;
  EXPECT_GT(ratio, 1 - 1e-3) << "the binding limit is reached";
  std::printf("[ measured ] waypoints from limits: max|Xd| = %.9g of 0.5, max|Xdd| = %.9g of 2\n", m.speed,
              m.acceleration);
  // The other interpolations take the same times.
  w.interpolation = WaypointInterpolation::Cubic;
  EXPECT_DOUBLE_EQ(makeWaypoints(w)->duration(), tr->duration());
}


}  // namespace
}  // namespace cddr
