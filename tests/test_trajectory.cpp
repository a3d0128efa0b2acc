// Reference trajectories: the paper's bang-bang circle and the others,
// with derivatives checked against finite differences.
#include "cddr/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace cddr {
namespace {

TEST(Circle, PaperBangBangProfileMatchesSection5) {
  CircleParams p;  // defaults are the paper's task
  auto circle = makeCircle(p);
  constexpr double kTol = 1e-12;  // closed-form evaluation, round-off only
  const double alpha = 8 * M_PI, R = 0.2165;
  // Start and end at phi = 0 on +x, at rest.
  EXPECT_NEAR(circle->at(0).X.x(), R, kTol);
  EXPECT_NEAR(circle->at(1).X.x(), R, kTol);
  EXPECT_NEAR(circle->at(1).X.y(), 0, kTol);
  EXPECT_LT(circle->at(0).Xd.norm(), kTol);
  EXPECT_LT(circle->at(1).Xd.norm(), kTol);
  // phi = alpha t^2 / 2 in the first half: at t = 0.25 s, phi = pi/4.
  const Reference r = circle->at(0.25);
  EXPECT_NEAR(r.X.x(), R * std::cos(M_PI / 4), kTol);
  EXPECT_NEAR(r.X.y(), R * std::sin(M_PI / 4), kTol);
  // Half-way: phi = pi, top speed omega = alpha / 2 = 4 pi rad/s.
  EXPECT_NEAR(circle->at(0.5).X.x(), -R, kTol);
  EXPECT_NEAR(circle->at(0.5).Xd.norm(), R * 4 * M_PI, 1e-9);
  // Tangential acceleration R alpha in magnitude (plus centripetal).
  const Reference q = circle->at(0.1);
  const double omega = alpha * 0.1;
  EXPECT_NEAR(q.Xdd.norm(), R * std::hypot(alpha, omega * omega), 1e-9);
}

class Derivatives : public ::testing::TestWithParam<CircleProfile> {};

TEST_P(Derivatives, MatchCentralDifferences) {
  // h = 1e-6 s: truncation O(h^2 X''') ~ 1e-9 for X''' ~ 1e3 m/s^3;
  // round-off eps |X| / h ~ 1e-10. Away from the profile's switch points.
  constexpr double h = 1e-6, kTol = 1e-6;
  CircleParams p;
  p.profile = GetParam();
  p.period_s = 1.3;
  p.revolutions = 1.5;
  p.center_m = Vec2(0.01, -0.02);
  auto circle = makeCircle(p);
  for (double t : {0.05, 0.3, 0.61, 0.9, 1.2}) {
    const Reference a = circle->at(t - h), b = circle->at(t), c = circle->at(t + h);
    EXPECT_LT((b.Xd - (c.X - a.X) / (2 * h)).norm(), kTol) << "velocity at t = " << t;
    EXPECT_LT((b.Xdd - (c.Xd - a.Xd) / (2 * h)).norm(), kTol * 10) << "acceleration at t = " << t;
  }
}

INSTANTIATE_TEST_SUITE_P(Profiles, Derivatives,
                         ::testing::Values(CircleProfile::BangBang, CircleProfile::Smooth, CircleProfile::Constant));

TEST(Circle, SmoothProfileStartsAndEndsWithZeroAcceleration) {
  CircleParams p;
  p.profile = CircleProfile::Smooth;
  auto circle = makeCircle(p);
  // Tangential acceleration vanishes and so does speed: Xdd -> 0 at both ends.
  EXPECT_LT(circle->at(1e-9).Xdd.norm(), 1e-6);
  EXPECT_LT(circle->at(1 - 1e-9).Xdd.norm(), 1e-6);
}

TEST(Circle, PeriodIsTheTimeOfOneRevolution) {
  // Two revolutions of period 1 s take 2 s. Under the bang-bang profile
  // (alpha = 4 Phi / T^2 = 4 pi rad/s^2 for Phi = 4 pi, T = 2 s) phi(0.5 s)
  // = alpha t^2 / 2 = pi / 2, a quarter turn; the mass is back at the start
  // only at the end (and halfway, at t = 1 s, after one revolution).
  CircleParams p;
  p.revolutions = 2;
  p.period_s = 1.0;
  auto circle = makeCircle(p);
  EXPECT_DOUBLE_EQ(circle->duration(), 2.0);
  constexpr double kTol = 1e-12;  // closed forms, round-off only
  EXPECT_LT((circle->at(0.5).X - Vec2(0.0, p.radius_m)).norm(), kTol) << circle->at(0.5).X.transpose();
  EXPECT_LT((circle->at(1.0).X - Vec2(p.radius_m, 0.0)).norm(), kTol) << circle->at(1.0).X.transpose();
  EXPECT_GT(circle->at(1.0).Xd.norm(), 1.0) << "at one revolution the motion is at full speed, not over";
  EXPECT_LT(circle->at(2.0).Xd.norm(), kTol);
  // Constant profile: one revolution per period.
  p.profile = CircleProfile::Constant;
  EXPECT_NEAR(makeCircle(p)->at(0.25).Xd.norm(), 2 * M_PI * p.radius_m / p.period_s, kTol);
}

TEST(Hold, StaysPut) {
  auto hold = makeHold(Vec2(0.1, 0.2), 2.0);
  EXPECT_EQ(hold->at(1.5).X, Vec2(0.1, 0.2));
  EXPECT_EQ(hold->at(1.5).Xdd, Vec2::Zero());
  EXPECT_DOUBLE_EQ(hold->duration(), 2.0);
}

TEST(Circle, RejectsBadParameters) {
  CircleParams p;
  p.radius_m = 0;
  EXPECT_THROW(makeCircle(p), std::invalid_argument);
  p.radius_m = 0.1;
  p.period_s = -1;
  EXPECT_THROW(makeCircle(p), std::invalid_argument);
}

}  // namespace
}  // namespace cddr
