// Paths of lines and arcs, blended polylines, Lissajous figures, sequences
// and the messages of bad inputs (paths.hpp).

#include "paths_test_support.hpp"

namespace cddr {
namespace {

using namespace cddr::paths_test;

// ==================================================================== paths
class PathsByProfile : public ::testing::TestWithParam<SpeedProfile> {};

std::string profileName(SpeedProfile p) { return p == SpeedProfile::SCurve ? "SCurve" : "Trapezoidal"; }

TEST_P(PathsByProfile, LinesAndArcsStayWithinTheLimits) {
  const PathParams p = linesAndArcs(GetParam());
  auto path = makePath(p);
  expectWithinLimits(*path, p.limits, GetParam() == SpeedProfile::SCurve, "path " + profileName(GetParam()));
}

TEST_P(PathsByProfile, DerivativesMatchCentralDifferences) {
  const PathParams p = linesAndArcs(GetParam());
  auto path = makePath(p);
  // S-curve: |Xddd| <= j_max (checked above); trapezoid: no jerk on lines,
  // on arcs at most the bound for the smallest radius, 0.02 m.
  const double J = GetParam() == SpeedProfile::SCurve ? p.limits.max_jerk_mps3
                                                      : trapezoidArcJerk(p.limits.max_acceleration_mps2, 0.02);
  const DerivativeStats st = checkDerivatives(*path, J, "path " + profileName(GetParam()));
  if (GetParam() == SpeedProfile::SCurve) {
    EXPECT_EQ(st.steps, 0) << "an S-curve has a continuous acceleration";
  } else {
    // A trapezoid steps its acceleration at most 4 times per segment; each
    // step is within +-hV of at most one of the spread sample times.
    EXPECT_LE(st.steps, 4 * static_cast<int>(p.segments.size()));
  }
}

TEST_P(PathsByProfile, EachSegmentGoesFromRestToRestAsItWouldAlone) {
  const PathParams p = linesAndArcs(GetParam());
  auto path = makePath(p);
  const std::vector<Vec2> markers = path->markers();
  ASSERT_EQ(markers.size(), p.segments.size() + 1);
  double t0 = 0;
  for (std::size_t k = 0; k < p.segments.size(); ++k) {
    PathParams one = p;
    one.segments = {p.segments[k]};
    auto alone = makePath(one);
    EXPECT_EQ(markers[k + 1], p.segments[k].end_m);
    // The combined path at t0 + tau is the segment alone at tau (the same
    // formulas; round-off of t0 + tau - t0 ~ 1e-16 s times speeds < 1 m/s).
    for (double f : {0.0, 0.13, 0.5, 0.77, 1.0}) {
      const double tau = f * alone->duration();
      const Reference a = path->at(t0 + tau), b = alone->at(tau);
      EXPECT_LT((a.X - b.X).norm(), 1e-12) << "segment " << k + 1 << " at " << f << " of it";
      EXPECT_LT((a.Xd - b.Xd).norm(), 1e-12) << "segment " << k + 1 << " at " << f << " of it";
    }
    t0 += alone->duration();
    // At rest at the segment's end, on it to the arc's 1e-9 relative.
    const Reference end = path->at(t0);
    EXPECT_LT((end.X - p.segments[k].end_m).norm(), 1e-12) << "segment " << k + 1 << " end";
    EXPECT_LT(end.Xd.norm(), 1e-12) << "segment " << k + 1 << " ends at rest";
  }
  EXPECT_NEAR(path->duration(), t0, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Profiles, PathsByProfile,
                         ::testing::Values(SpeedProfile::Trapezoidal, SpeedProfile::SCurve));

TEST(Path, ArcsReproduceTheirCircles) {
  struct Case {
    PathSegment seg;
    double R, sweep;  // m, rad
  };
  const Case cases[] = {{arc({0.5, 0.1}, {0.5, 0.1}, {0.3, 0.1}, true), 0.2, 2 * M_PI},  // full circle ccw
                        {arc({0.0, 0.3}, {0.3, 0.0}, {0.0, 0.0}, false), 0.3, M_PI / 2},  // quarter cw
                        {arc({0.0, 0.3}, {0.3, 0.0}, {0.0, 0.0}, true), 0.3, 1.5 * M_PI}, // three quarters ccw
                        {arc({0.01, 0}, {-0.01, 0}, {0, 0}, true), 0.01, M_PI}};        // small half circle
  for (SpeedProfile profile : {SpeedProfile::Trapezoidal, SpeedProfile::SCurve}) {
    for (const Case& c : cases) {
      PathParams p;
      p.profile = profile;
      p.limits = testLimits();
      p.segments = {c.seg};
      auto path = makePath(p);
      const double sweep = c.sweep;
      double maxOff = 0, minSense = 1e9, travelled = 0;
      Vec2 prev = path->at(0).X;
      for (double t = 0; t <= path->duration() + 1e-3; t += 1e-3) {
        const Reference r = path->at(t);
        maxOff = std::max(maxOff, std::abs((r.X - c.seg.center_m).norm() - c.R));
        const Vec2 rel = r.X - c.seg.center_m;
        const double cross = rel.x() * r.Xd.y() - rel.y() * r.Xd.x();
        if (r.Xd.norm() > 1e-6) minSense = std::min(minSense, (c.seg.ccw ? 1 : -1) * cross);
        travelled += (r.X - prev).norm();
        prev = r.X;
      }
      const std::string name = profileName(profile) + " arc R = " + std::to_string(c.R);
      // |X - c| - R: R (cos^2 + sin^2)^(1/2) - R, round-off ~ eps R.
      EXPECT_LT(maxOff, 1e-9) << name << ": expected on the circle, found " << maxOff << " m off (tolerance 1e-9 m)";
      EXPECT_GT(minSense, 0) << name << ": turns the wrong way";
      // Chord sum over 1 ms samples: the arc length R sweep, less the
      // chords' sagitta error ~ L (v dt)^2 / (24 R^2) < 1e-5 relative here.
      EXPECT_NEAR(travelled, c.R * sweep, 1e-5 * c.R * sweep) << name << ": the arc length";
      EXPECT_LT((path->at(path->duration()).X - c.seg.end_m).norm(), 1e-12) << name << ": ends at its end";
      std::printf("[ measured ] %-34s max | |X - c| - R | = %.2e m\n", name.c_str(), maxOff);
      // The reduced limits keep the vector speed, acceleration and jerk in.
      expectWithinLimits(*path, p.limits, profile == SpeedProfile::SCurve, name);
    }
  }
}

TEST(Path, AFullCircleToleratesRoundOffInItsEnd) {
  // start == end to 1e-9 m is a full circle, not an arc of ~1e-12 rad.
  PathParams p;
  p.limits = testLimits();
  const double R = 0.2;
  p.segments = {arc({R, 0}, {R * std::cos(1e-12), R * std::sin(1e-12)}, {0, 0}, true)};
  auto path = makePath(p);
  EXPECT_GT(path->duration(), 1.0) << "2 pi R = 1.26 m at <= 0.8 m/s";
  EXPECT_LT(std::abs(path->at(path->duration() / 2).X.x() + R), 1e-12) << "half-way at the opposite point";
}

TEST(Path, CentralDifferenceAcrossATrapezoidsStepIsTheMeanAcceleration) {
  // A line along x: Xdd = a_max until t1 = v / a, then 0. The central
  // difference of Xd over [t1 + h/3 - h, t1 + h/3 + h] is the mean of Xdd,
  // a_max / 3, which places the switch at v / a (round-off of Xd / h:
  // 1e-16 m/s / 1e-6 s).
  PathParams p;
  p.profile = SpeedProfile::Trapezoidal;
  p.limits = testLimits();
  p.segments = {line({0, 0}, {1, 0})};
  auto path = makePath(p);
  const double v = p.limits.max_speed_mps, a = p.limits.max_acceleration_mps2, t1 = v / a, h = 1e-6;
  const double t = t1 + h / 3;
  const double fd = (path->at(t + h).Xd.x() - path->at(t - h).Xd.x()) / (2 * h);
  EXPECT_NEAR(fd, a / 3, 1e-9) << "expected a_max / 3 = " << a / 3 << ", found " << fd;
  EXPECT_DOUBLE_EQ(path->at(t1 - h).Xdd.x(), a);
  EXPECT_EQ(path->at(t1 + h).Xdd.x(), 0.0);
}

TEST(Path, ASegmentsSpeedCapIsKept) {
  PathParams p;
  p.limits = testLimits();
  p.segments = {line({0, 0}, {1, 0}, 0.2)};
  for (SpeedProfile profile : {SpeedProfile::Trapezoidal, SpeedProfile::SCurve}) {
    p.profile = profile;
    const SampledLimits m = sampleLimits(*makePath(p));
    EXPECT_NEAR(m.speed, 0.2, 0.2 * 1e-9) << profileName(profile) << ": cruises at the cap";
  }
}

// ==================================================================== lines
class LinesByProfile : public ::testing::TestWithParam<SpeedProfile> {};

const std::vector<Vec2> kPolyline = {{0, 0}, {0.4, 0}, {0.4, 0.3}, {0.1, 0.5}, {0.2, 0.1}};

TEST_P(LinesByProfile, StopAtEveryCornerWithoutABlend) {
  LinesParams l;
  l.points_m = kPolyline;
  l.profile = GetParam();
  l.limits = testLimits();
  auto lines = makeLines(l);
  EXPECT_EQ(lines->markers(), kPolyline);
  double t = 0;
  for (std::size_t k = 0; k + 1 < kPolyline.size(); ++k) {
    PathParams one;
    one.profile = l.profile;
    one.limits = l.limits;
    one.segments = {line(kPolyline[k], kPolyline[k + 1])};
    t += makePath(one)->duration();
    const Reference r = lines->at(t);
    EXPECT_LT((r.X - kPolyline[k + 1]).norm(), 1e-12) << "corner " << k + 1;
    EXPECT_LT(r.Xd.norm(), 1e-12) << "at rest at corner " << k + 1;
  }
  EXPECT_NEAR(lines->duration(), t, 1e-12);
  const std::string name = "lines " + profileName(GetParam());
  expectWithinLimits(*lines, l.limits, GetParam() == SpeedProfile::SCurve, name);
  const DerivativeStats st =
      checkDerivatives(*lines, GetParam() == SpeedProfile::SCurve ? l.limits.max_jerk_mps3 : 1.0, name);
  if (GetParam() == SpeedProfile::SCurve) EXPECT_EQ(st.steps, 0);
  else EXPECT_LE(st.steps, 4 * static_cast<int>(kPolyline.size() - 1));
}

INSTANTIATE_TEST_SUITE_P(Profiles, LinesByProfile,
                         ::testing::Values(SpeedProfile::Trapezoidal, SpeedProfile::SCurve));

TEST(Lines, ABlendedPolylineDoesNotStopAndKeepsTheLimits) {
  LinesParams l;
  l.points_m = kPolyline;
  l.profile = SpeedProfile::Trapezoidal;
  l.limits = testLimits();
  l.blend_radius_m = 0.05;
  auto lines = makeLines(l);
  EXPECT_EQ(lines->markers(), kPolyline);
  expectWithinLimits(*lines, l.limits, false, "lines blended");
  // Jerk on the arcs <= the trapezoid-on-an-arc bound for R = 0.05 m.
  const DerivativeStats st =
      checkDerivatives(*lines, trapezoidArcJerk(l.limits.max_acceleration_mps2, 0.05), "lines blended");
  // Steps: the trapezoid's 2 inner switches and the 2 ends, and entry and exit of 3 arcs.
  EXPECT_LE(st.steps, 4 + 6);
  // Never at rest between the ends: the speed stays above what 1 ms of
  // tangential acceleration from rest gives, away from the first and last 1%.
  const double T = lines->duration();
  double minSpeed = 1e9;
  for (double t = 0.01 * T; t <= 0.99 * T; t += 1e-3) minSpeed = std::min(minSpeed, lines->at(t).Xd.norm());
  EXPECT_GT(minSpeed, 0.01) << "the blended path does not stop at the corners";
  // Each corner is cut by the arc: the closest approach to a corner of turn
  // theta is R (1 / cos(theta / 2) - 1), reached at the arc's midpoint;
  // 0.1 ms samples at <= 0.8 m/s find it to 8e-5 m.
  for (std::size_t k = 1; k + 1 < kPolyline.size(); ++k) {
    const Vec2 u = (kPolyline[k] - kPolyline[k - 1]).normalized(), w = (kPolyline[k + 1] - kPolyline[k]).normalized();
    const double theta = std::acos(std::clamp(u.dot(w), -1.0, 1.0));
    const double expected = l.blend_radius_m * (1 / std::cos(theta / 2) - 1);
    double closest = 1e9;
    for (double t = 0; t <= T; t += 1e-4) closest = std::min(closest, (lines->at(t).X - kPolyline[k]).norm());
    EXPECT_GE(closest, expected - 1e-12) << "corner " << k;
    EXPECT_LE(closest, expected + 8e-5) << "corner " << k;
  }
}

TEST(Lines, ABlendedRightAngleTakesTheTrapezoidOverItsLength) {
  // Two 0.5 m legs, R = 0.1: length 1 - 2 R + pi R / 2; v = min(v_max,
  // sqrt(a R / sqrt 2)) = 0.4606 m/s, a_t = a / sqrt 2; T = L / v + v / a_t.
  LinesParams l;
  l.points_m = {{0, 0}, {0.5, 0}, {0.5, 0.5}};
  l.profile = SpeedProfile::Trapezoidal;
  l.limits = testLimits();
  l.blend_radius_m = 0.1;
  auto lines = makeLines(l);
  const double a = l.limits.max_acceleration_mps2, R = 0.1, L = 1 - 2 * R + M_PI * R / 2;
  const double v = std::min(l.limits.max_speed_mps, std::sqrt(a * R / std::sqrt(2.0))), at = a / std::sqrt(2.0);
  EXPECT_NEAR(lines->duration(), L / v + v / at, 1e-12);
  EXPECT_EQ(lines->at(lines->duration()).X, l.points_m.back());
  // Half-way along, the middle of the arc: (0.5 - R + R cos 45deg, R - R sin 45deg).
  const Vec2 mid(0.5 - R + R * std::sqrt(0.5), R - R * std::sqrt(0.5));
  EXPECT_LT((lines->at(lines->duration() / 2).X - mid).norm(), 1e-12) << "symmetric profile, symmetric path";
}

TEST(Lines, ABlendedPolylineWithoutTurnsIsOneTrapezoid) {
  // Collinear points: no arcs; T = L / v + v / a_t with the header's
  // v = min(v_max, sqrt(a R / sqrt 2)) and a_t = a / sqrt 2.
  LinesParams l;
  l.points_m = {{0, 0}, {0.3, 0.1}, {0.9, 0.3}};
  l.profile = SpeedProfile::Trapezoidal;
  l.limits = testLimits();
  l.blend_radius_m = 0.2;
  auto lines = makeLines(l);
  const double a = l.limits.max_acceleration_mps2, L = std::hypot(0.9, 0.3);
  const double v = std::min(l.limits.max_speed_mps, std::sqrt(a * 0.2 / std::sqrt(2.0))), at = a / std::sqrt(2.0);
  EXPECT_NEAR(lines->duration(), L / v + v / at, 1e-12);
  EXPECT_GT(lines->at(lines->duration() * 0.33).Xd.norm(), v * (1 - 1e-12)) << "cruising through the middle point";
}

// ================================================================ Lissajous
TEST(Lissajous, RampsInAndOutAndFollowsTheFigureBetween) {
  LissajousParams p;
  p.center_m = Vec2(0.05, -0.02);
  p.phase_rad = 0.3;
  auto tr = makeLissajous(p);
  EXPECT_DOUBLE_EQ(tr->duration(), p.duration_s);
  const double r = p.ramp_s;
  auto figure = [&](double tau) {
    return Vec2(p.center_m.x() + p.amplitude_m.x() * std::sin(2 * M_PI * p.frequency_hz.x() * tau + p.phase_rad),
                p.center_m.y() + p.amplitude_m.y() * std::sin(2 * M_PI * p.frequency_hz.y() * tau));
  };
  // Between the ramps tau = t - r / 2 (each ramp loses r / 2 of time).
  for (double t : {0.6, 1.7, 3.4}) EXPECT_LT((tr->at(t).X - figure(t - r / 2)).norm(), 1e-12) << "t = " << t;
  // At rest at both ends, tau(D) = D - r.
  EXPECT_LT((tr->at(0).X - figure(0)).norm(), 1e-15);
  EXPECT_LT((tr->at(p.duration_s).X - figure(p.duration_s - r)).norm(), 1e-12);
  EXPECT_EQ(tr->at(0).Xd, Vec2::Zero());
  EXPECT_LT(tr->at(1e-6).Xd.norm(), 1e-12) << "tau' ~ 10 (t / r)^3: 1e-16 at 1 us";
  EXPECT_LT(tr->at(p.duration_s - 1e-6).Xd.norm(), 1e-12);
  EXPECT_LT(tr->at(1e-6).Xdd.norm(), 1e-8) << "tau'' ~ 30 (t / r)^2 / r";
  const DerivativeStats st = checkDerivatives(*tr, 300.0, "lissajous");
  // J = 300 m/s^3: A w^3 = 0.15 (2 pi)^3 = 37 plus the ramp's 3 X'' tau' tau''
  // <= 3 * 5.9 * 3.75 = 66 and X' tau''' <= 0.94 * 23, so below 130.
  EXPECT_EQ(st.steps, 0);
}

TEST(Lissajous, WithoutARampItMovesFromTheStart) {
  LissajousParams p;
  p.ramp_s = 0;
  auto tr = makeLissajous(p);
  const double w = 2 * M_PI * p.frequency_hz.x();
  EXPECT_NEAR(tr->at(1e-9).Xd.x(), p.amplitude_m.x() * w, 1e-6) << "full speed at once";
  EXPECT_GT(tr->at(p.duration_s).Xd.norm(), 0.1) << "at the end: the speed just before it";
  EXPECT_EQ(tr->at(p.duration_s + 1e-9).Xd, Vec2::Zero()) << "held after the end";
}

// ================================================================ sequences
TEST(Sequence, PiecesFollowEachOtherAndMarkersConcatenate) {
  LinesParams l;
  l.points_m = {{0, 0}, {0.2, 0}, {0.2, 0.1}};
  l.limits = testLimits();
  std::shared_ptr<const Trajectory> a = makeLines(l);
  WaypointParams w;
  w.points_m = {{0.2, 0.1}, {0.15, 0.2}, {0.1, 0.1}};
  w.times_s = {0, 0.5, 1.1};
  w.interpolation = WaypointInterpolation::QuinticPass;
  std::shared_ptr<const Trajectory> b = makeWaypoints(w);
  LissajousParams lp;
  lp.center_m = Vec2(0.1, 0.1);  // phase 0: starts at the center
  lp.duration_s = 2.0;
  std::shared_ptr<const Trajectory> c = makeLissajous(lp);
  auto seq = makeSequence({a, b, c});
  const double Ta = a->duration(), Tb = b->duration();
  EXPECT_NEAR(seq->duration(), Ta + Tb + c->duration(), 1e-12);
  for (double t : {0.1, Ta * 0.7, Ta + 0.3, Ta + Tb + 0.2, Ta + Tb + 1.9}) {
    const Reference s = seq->at(t);
    const Reference p = t < Ta ? a->at(t) : t < Ta + Tb ? b->at(t - Ta) : c->at(t - Ta - Tb);
    EXPECT_LT((s.X - p.X).norm(), 1e-12) << "t = " << t;
    EXPECT_LT((s.Xdd - p.Xdd).norm(), 1e-9) << "t = " << t << " (round-off of t - start ~ 1e-16 s times jerk)";
  }
  std::vector<Vec2> markers = l.points_m;
  markers.insert(markers.end(), w.points_m.begin(), w.points_m.end());
  EXPECT_EQ(seq->markers(), markers);
  EXPECT_EQ(seq->at(-1).X, l.points_m.front());
  EXPECT_EQ(seq->at(100).X, c->at(100).X);
  // All pieces are C2 here, so the sequence's Xdd is continuous except at
  // the joins, where the quintic and the S-curve are both at rest with zero
  // acceleration, and where the Lissajous ramp starts from zero.
  const DerivativeStats st = checkDerivatives(*seq, 300.0, "sequence");
  EXPECT_EQ(st.steps, 0);
}

// ================================================================ bad input
void expectInvalid(const std::function<void()>& f, const std::vector<std::string>& parts, const std::string& what) {
  try {
    f();
    ADD_FAILURE() << what << ": expected std::invalid_argument, nothing was thrown";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    for (const std::string& part : parts)
      EXPECT_NE(msg.find(part), std::string::npos)
          << what << ": expected the message to contain \"" << part << "\", found \"" << msg << "\"";
  }
}

TEST(BadInput, WaypointsNameTheFieldAndValue) {
  auto with = [](auto change) {
    return [change] {
      WaypointParams w = testWaypoints(WaypointInterpolation::Cubic);
      change(w);
      makeWaypoints(w);
    };
  };
  expectInvalid(with([](WaypointParams& w) { w.points_m.resize(1); w.times_s.resize(1); }), {"points_m", "1 points"},
                "one point");
  expectInvalid(with([](WaypointParams& w) { w.points_m[1].x() = NAN; }), {"points_m[1]", "finite"}, "NaN point");
  expectInvalid(with([](WaypointParams& w) { w.times_s.pop_back(); }), {"times_s", "4 entries"}, "times size");
  expectInvalid(with([](WaypointParams& w) { w.times_s[0] = 0.1; }), {"times_s[0] = 0.1 s must be 0"}, "first time");
  expectInvalid(with([](WaypointParams& w) { w.times_s[1] = 0.7; w.times_s[2] = 0.5; }),
                {"waypoints: times_s[2] = 0.5 s must be greater than times_s[1] = 0.7 s"}, "decreasing times");
  expectInvalid(with([](WaypointParams& w) { w.times_s.clear(); w.max_speed_mps = 0; }), {"max_speed_mps = 0"},
                "no speed limit");
  expectInvalid(with([](WaypointParams& w) { w.times_s.clear(); w.max_acceleration_mps2 = 0; }),
                {"max_acceleration_mps2 = 0"}, "no acceleration limit");
  expectInvalid(with([](WaypointParams& w) {
                  w.times_s.clear();
                  w.max_speed_mps = w.max_acceleration_mps2 = 1;
                  w.points_m[2] = w.points_m[1];
                }),
                {"points_m[2] = points_m[1]"}, "repeated point without times");
}

TEST(BadInput, PathsNameTheSegmentAndField) {
  auto with = [](auto change) {
    return [change] {
      PathParams p = linesAndArcs(SpeedProfile::SCurve);
      change(p);
      makePath(p);
    };
  };
  expectInvalid(with([](PathParams& p) { p.segments.clear(); }), {"segments"}, "no segments");
  expectInvalid(with([](PathParams& p) { p.limits.max_speed_mps = 0; }), {"limits.max_speed_mps = 0"}, "speed");
  expectInvalid(with([](PathParams& p) { p.limits.max_acceleration_mps2 = -1; }),
                {"limits.max_acceleration_mps2 = -1"}, "acceleration");
  expectInvalid(with([](PathParams& p) { p.limits.max_jerk_mps3 = 0; }), {"limits.max_jerk_mps3 = 0", "SCurve"},
                "jerk");
  EXPECT_NO_THROW(with([](PathParams& p) {
    p.profile = SpeedProfile::Trapezoidal;
    p.limits.max_jerk_mps3 = 0;
  })()) << "the trapezoid does not use the jerk limit";
  expectInvalid(with([](PathParams& p) { p.segments[2].start_m = Vec2(0.4, 0.11); }),
                {"segment 3", "start_m = (0.4, 0.11)", "segment 2", "(0.4, 0.1)"}, "gap");
  expectInvalid(with([](PathParams& p) { p.segments[1].end_m = Vec2(0.4, 0.1001); }), {"segment 2", "end_m", "center_m"},
                "radius mismatch");
  expectInvalid(with([](PathParams& p) { p.segments[0].end_m = p.segments[0].start_m; }), {"segment 1", "line"},
                "zero line");
  expectInvalid(with([](PathParams& p) { p.segments[2].max_speed_mps = 0; }), {"segment 3: max_speed_mps = 0"}, "cap");
  expectInvalid(with([](PathParams& p) { p.segments[1].center_m = p.segments[1].start_m; }), {"segment 2", "radius"},
                "zero radius");
}

TEST(BadInput, LinesNameTheFieldAndCorner) {
  auto with = [](auto change) {
    return [change] {
      LinesParams l;
      l.points_m = kPolyline;
      l.limits = testLimits();
      l.profile = SpeedProfile::Trapezoidal;
      change(l);
      makeLines(l);
    };
  };
  expectInvalid(with([](LinesParams& l) { l.points_m.resize(1); }), {"points_m", "1 points"}, "one point");
  expectInvalid(with([](LinesParams& l) { l.points_m[2] = l.points_m[1]; }), {"points_m[2] = points_m[1]"}, "repeat");
  expectInvalid(with([](LinesParams& l) { l.blend_radius_m = -0.1; }), {"blend_radius_m = -0.1"}, "negative blend");
  expectInvalid(with([](LinesParams& l) {
                  l.blend_radius_m = 0.05;
                  l.profile = SpeedProfile::SCurve;
                }),
                {"blend_radius_m = 0.05", "Trapezoidal"}, "blend with an S-curve");
  // Tangent lengths R tan(theta / 2): corner 1 (90 deg) R, corner 2
  // (56.3 deg) 0.535 R, corner 3 (137.7 deg) 2.59 R. The segment 1 -> 2
  // (0.3 m) holds 1.535 R, up to R = 0.195 m; the segment 2 -> 3 (0.361 m)
  // holds 3.12 R, up to R = 0.116 m. The first segment too short names the
  // corner at its end.
  expectInvalid(with([](LinesParams& l) { l.blend_radius_m = 0.15; }),
                {"blend_radius_m = 0.15", "points_m[3] = (0.1, 0.5)", "0.360555 m long"}, "blend too big at 3");
  expectInvalid(with([](LinesParams& l) { l.blend_radius_m = 0.2; }),
                {"blend_radius_m = 0.2", "points_m[2] = (0.4, 0.3)", "0.3 m long"}, "blend too big at 2");
  EXPECT_NO_THROW(with([](LinesParams& l) { l.blend_radius_m = 0.11; })()) << "fits every corner";
  expectInvalid(with([](LinesParams& l) {
                  l.points_m = {{0, 0}, {0.3, 0}, {0.1, 0}};
                  l.blend_radius_m = 0.01;
                }),
                {"points_m[1] = (0.3, 0)", "reverses"}, "reversal");
  expectInvalid(with([](LinesParams& l) { l.limits.max_speed_mps = NAN; }), {"limits.max_speed_mps = nan"}, "NaN");
}

TEST(BadInput, LissajousAndSequences) {
  LissajousParams p;
  p.ramp_s = -1;
  expectInvalid([&] { makeLissajous(p); }, {"ramp_s = -1"}, "negative ramp");
  p.ramp_s = 0.5;
  p.duration_s = 0.8;
  expectInvalid([&] { makeLissajous(p); }, {"duration_s = 0.8", "2 ramp_s = 1"}, "too short");
  p.duration_s = 4;
  p.amplitude_m.y() = INFINITY;
  expectInvalid([&] { makeLissajous(p); }, {"amplitude_m"}, "infinite amplitude");

  expectInvalid([] { makeSequence({}); }, {"pieces"}, "empty");
  std::shared_ptr<const Trajectory> hold = makeHold(Vec2(0.1, 0), 1.0);
  expectInvalid([&] { makeSequence({hold, nullptr}); }, {"pieces[1]", "null"}, "null piece");
  LissajousParams q;  // starts at (0, 0)
  std::shared_ptr<const Trajectory> fig = makeLissajous(q);
  expectInvalid([&] { makeSequence({hold, fig}); }, {"join 1", "X = (0, 0)", "X = (0.1, 0)"}, "position jump");
  q.ramp_s = 0;  // starts at speed
  std::shared_ptr<const Trajectory> moving = makeLissajous(q);
  std::shared_ptr<const Trajectory> origin = makeHold(Vec2::Zero(), 1.0);
  expectInvalid([&] { makeSequence({origin, hold, moving}); }, {"join 1"}, "position, first join");
  expectInvalid([&] { makeSequence({origin, moving}); }, {"join 1", "Xd = (0.942478"}, "velocity jump");
}


}  // namespace
}  // namespace cddr
