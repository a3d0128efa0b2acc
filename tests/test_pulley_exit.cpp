// The pulley exit geometry (cddr/pulley_exit.hpp) against independent
// constructions, finite differences and the drum's own arc.
//
// Drums of radius r = 0.05 m (the paper's pulleys) and 0.12 m, points P
// from just outside the drum to ~1 m away: the sizes of the paper's robots.
#include "cddr/pulley_exit.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <random>
#include <sstream>
#include <string>

namespace cddr {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kEps = 2.220446049250313e-16;  // unit round-off of double

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

CableExit tangentExit(const Vec2& centre_m, double radius_m, Wrap wrap) {
  CableExit e;
  e.exit = Exit::Tangent;
  e.centre_m = centre_m;
  e.radius_m = radius_m;
  e.wrap = wrap;
  return e;
}

// The largest error a test saw, in its XML report (--gtest_output=xml).
void recordWorst(const char* key, double value) {
  std::ostringstream os;
  os << std::scientific << std::setprecision(2) << value;
  testing::Test::RecordProperty(key, os.str());
}

const char* name(Wrap w) { return w == Wrap::Ccw ? "ccw" : "cw"; }

// A point 1.05 r to 1 m from C, in any direction except within 0.3 rad of
// the cut (the ray from C opposite the reference, here towards -C).
Vec2 randomPointAround(const CableExit& e, std::mt19937& rng) {
  std::uniform_real_distribution<double> dist(1.05 * e.radius_m, 1.0), turn(-kPi + 0.3, kPi - 0.3);
  const Vec2 w = -e.centre_m.normalized();
  const double a = std::atan2(w.y(), w.x()) + turn(rng);
  return e.centre_m + dist(rng) * Vec2(std::cos(a), std::sin(a));
}

// The tangent point by Thales: E is on the drum and sees CP at a right
// angle, so it is where the drum meets the circle over the diameter CP. Two
// circles, centres d / 2 apart, radii r and d / 2: the common chord is at
// a = r^2 / d from C along CP, half-length h = sqrt(r^2 - a^2). Of the two
// points, the wrap keeps the one with ((E - C) x (P - E)) . z of its sign.
Vec2 thalesTangentPoint(const Vec2& C, double r, Wrap wrap, const Vec2& P) {
  const Vec2 D = P - C;
  const double d = D.norm();
  const Vec2 along = D / d, across(-along.y(), along.x());
  const double a = r * r / d, h = std::sqrt(r * r - a * a);
  const Vec2 E1 = C + a * along + h * across, E2 = C + a * along - h * across;
  const double sign = wrap == Wrap::Ccw ? 1.0 : -1.0;
  return sign * cross(E1 - C, P - E1) > 0 ? E1 : E2;
}

const CableExit kDrums[] = {
    tangentExit(Vec2(-0.5, -0.2887), 0.05, Wrap::Ccw),  // the paper's triangle, lower left
    tangentExit(Vec2(-0.5, -0.2887), 0.05, Wrap::Cw),
    tangentExit(Vec2(0.329, 0.329), 0.12, Wrap::Ccw),  // the square's upper right, a larger drum
    tangentExit(Vec2(0.329, 0.329), 0.12, Wrap::Cw),
};

TEST(PulleyExit, TheTangentPointIsWhereTheDrumMeetsTheThalesCircle) {
  // Both constructions take a few dozen operations on numbers below 1.5 m;
  // each coordinate carries a few ulps of 1 m (2.2e-16 m). 1e-14 m allows
  // 45 ulps, and the wrong side of the drum would be off by ~r.
  constexpr double kTol_m = 1e-14;
  std::mt19937 rng(7);
  double worst = 0;
  for (const CableExit& e : kDrums)
    for (int trial = 0; trial < 2000; ++trial) {
      const Vec2 P = randomPointAround(e, rng);
      const ExitGeometry g = exitGeometry(e, P);
      const Vec2 E = thalesTangentPoint(e.centre_m, e.radius_m, e.wrap, P);
      const double err = (g.E_m - E).norm();
      worst = std::max(worst, err);
      ASSERT_LT(err, kTol_m) << name(e.wrap) << ", P = " << P.transpose() << ": E found " << g.E_m.transpose()
                             << ", expected (Thales) " << E.transpose() << ", tolerance " << kTol_m << " m";
      ASSERT_LT(std::abs(g.l_m - (P - E).norm()), kTol_m) << "l = |P - E|";
      ASSERT_LT((g.u - (P - E).normalized()).norm(), kTol_m / g.l_m) << "u = (P - E) / l";
    }
  recordWorst("worst_E_error_m", worst);
}

TEST(PulleyExit, TheTangentPointIsOnTheDrumAndTheFreeSpanIsPerpendicularToTheRadius) {
  // |E - C| - r and cos(angle at E) = (P - E).(E - C) / (l r) are zero up to
  // the round-off of E (a few ulps of 1 m): 1e-14 m and 1e-14 / r.
  constexpr double kTol_m = 1e-14;
  std::mt19937 rng(11);
  double worstRadius = 0, worstCos = 0;
  for (const CableExit& e : kDrums)
    for (int trial = 0; trial < 2000; ++trial) {
      const Vec2 P = randomPointAround(e, rng);
      const ExitGeometry g = exitGeometry(e, P);
      const Vec2 n = g.E_m - e.centre_m;
      ASSERT_LT(std::abs(n.norm() - e.radius_m), kTol_m)
          << "P = " << P.transpose() << ": |E - C| = " << n.norm() << " m, expected r = " << e.radius_m;
      const double cosAtE = (P - g.E_m).dot(n) / (g.l_m * e.radius_m);
      worstRadius = std::max(worstRadius, std::abs(n.norm() - e.radius_m));
      worstCos = std::max(worstCos, std::abs(cosAtE) * e.radius_m);
      ASSERT_LT(std::abs(cosAtE), kTol_m / e.radius_m) << "P = " << P.transpose() << ": cos(CEP) = " << cosAtE;
      ASSERT_NEAR(g.u.norm(), 1.0, 4 * kEps);
      ASSERT_NEAR(g.l_m, std::sqrt((P - e.centre_m).squaredNorm() - e.radius_m * e.radius_m), kTol_m);
    }
  recordWorst("worst_radius_error_m", worstRadius);
  recordWorst("worst_cos_times_r_m", worstCos);
}

TEST(PulleyExit, CcwLeavesUpTheRightSideForAPointAboveAndCwIsItsMirrorImage) {
  // The header's picture: P above C. Ccw leaves at the right of the drum,
  // Cw at the left, with ((E - C) x u) . z = +r and -r.
  const Vec2 C(0.0, 0.0), P(0.0, 1.0);
  const double r = 0.1;
  CableExit ccwExit = tangentExit(C, r, Wrap::Ccw), cwExit = tangentExit(C, r, Wrap::Cw);
  ccwExit.reference = cwExit.reference = Vec2(0.0, 1.0);  // C is at the origin
  const ExitGeometry ccw = exitGeometry(ccwExit, P), cw = exitGeometry(cwExit, P);
  EXPECT_GT(ccw.E_m.x(), 0.09) << "ccw: E = " << ccw.E_m.transpose() << ", expected on the right (x ~ r)";
  EXPECT_LT(cw.E_m.x(), -0.09) << "cw: E = " << cw.E_m.transpose() << ", expected on the left (x ~ -r)";
  EXPECT_NEAR(cross(ccw.E_m - C, ccw.u), r, 1e-15);
  EXPECT_NEAR(cross(cw.E_m - C, cw.u), -r, 1e-15);

  // Mirror x -> -x of everything (reference included) swaps the wraps.
  std::mt19937 rng(3);
  const Vec2 mirror(-1.0, 1.0);
  for (const CableExit& e : kDrums)
    for (int trial = 0; trial < 200; ++trial) {
      const Vec2 Q = randomPointAround(e, rng);
      CableExit m = e;
      m.centre_m = e.centre_m.cwiseProduct(mirror);
      m.wrap = e.wrap == Wrap::Ccw ? Wrap::Cw : Wrap::Ccw;
      const ExitGeometry g = exitGeometry(e, Q), h = exitGeometry(m, Q.cwiseProduct(mirror));
      ASSERT_LT((h.E_m - g.E_m.cwiseProduct(mirror)).norm(), 1e-14) << "mirrored E";
      ASSERT_NEAR(h.phi_rad, g.phi_rad, 1e-13) << "the mirror keeps the wrapped angle";
      ASSERT_NEAR(h.L_m, g.L_m, 1e-14);
    }
}

TEST(PulleyExit, ThePathLengthIsTheCableFromAFixedPointOfTheDrumRoundToP) {
  // L = l + r phi, phi the arc in the wrap sense from Q = C + r (w turned by
  // sigma pi / 2) to E: measured here from the angles of Q and E on the
  // drum. Round-off of atan2 at ~1 rad: 1e-14 rad.
  constexpr double kTol_rad = 1e-14;
  std::mt19937 rng(5);
  double worst = 0;
  for (const CableExit& e : kDrums) {
    const double sigma = e.wrap == Wrap::Ccw ? 1.0 : -1.0;
    const Vec2 w = -e.centre_m.normalized();
    const double thetaQ = std::atan2(w.y(), w.x()) + sigma * kPi / 2;
    for (int trial = 0; trial < 2000; ++trial) {
      const Vec2 P = randomPointAround(e, rng);
      const ExitGeometry g = exitGeometry(e, P);
      const Vec2 n = g.E_m - e.centre_m;
      const double arc = std::remainder(sigma * (std::atan2(n.y(), n.x()) - thetaQ) - kPi, 2 * kPi) + kPi;  // [0, 2 pi)
      ASSERT_GT(g.phi_rad, 0.0);
      ASSERT_LT(g.phi_rad, 2.5 * kPi);
      worst = std::max(worst, std::abs(std::remainder(g.phi_rad - arc, 2 * kPi)));
      ASSERT_NEAR(std::remainder(g.phi_rad - arc, 2 * kPi), 0.0, kTol_rad)
          << name(e.wrap) << ", P = " << P.transpose() << ": phi = " << g.phi_rad << " rad, arc from Q = " << arc;
      ASSERT_DOUBLE_EQ(g.L_m, g.l_m + e.radius_m * g.phi_rad);
    }
  }
  recordWorst("worst_arc_error_rad", worst);
}

TEST(PulleyExit, dLdPIsUAndDuDtIsTheCrossPartOfTheVelocityOverL) {
  // Central differences with the step h = 1e-5 l: u and L vary on the
  // length scale l (the free length, down to 0.3 r here), so the truncation
  // error is ~ (h / l)^2 / 6 = 2e-11 relative, and the round-off
  // ~ eps L / h (dL/dP, L < 1.5 m, h >= 1.6e-7 m) and eps / (h / l) (du/dt),
  // at most 2e-9 and 2e-11 relative. Tolerance 1e-8 relative to |u| = 1
  // and to |du/dt| ~ |dP/dt| / l.
  constexpr double kRelativeStep = 1e-5, kTol = 1e-8;
  std::mt19937 rng(13);
  std::uniform_real_distribution<double> speed(-1.0, 1.0);
  double worstGrad = 0, worstRate = 0;
  for (const CableExit& e : kDrums)
    for (int trial = 0; trial < 500; ++trial) {
      const Vec2 P = randomPointAround(e, rng);
      const ExitGeometry g = exitGeometry(e, P);
      const double step_m = kRelativeStep * g.l_m;
      Vec2 fd;
      for (int k = 0; k < 2; ++k) {
        const Vec2 h = step_m * Vec2::Unit(k);
        fd[k] = (exitGeometry(e, P + h).L_m - exitGeometry(e, P - h).L_m) / (2 * step_m);
      }
      worstGrad = std::max(worstGrad, (fd - g.u).norm());
      ASSERT_LT((fd - g.u).norm(), kTol) << name(e.wrap) << ", P = " << P.transpose() << ": dL/dP found "
                                         << fd.transpose() << " (finite differences), expected u = "
                                         << g.u.transpose() << ", tolerance " << kTol;
      // P(t) = P + V t; the time step h / |V| moves P by h.
      const Vec2 V(speed(rng), speed(rng));
      const double dt = step_m / V.norm();
      const Vec2 fdRate = (exitGeometry(e, P + dt * V).u - exitGeometry(e, P - dt * V).u) / (2 * dt);
      const Vec2 rate = exitDirectionRate(g, V);
      const double scale = V.norm() / g.l_m;  // 1/s
      worstRate = std::max(worstRate, (fdRate - rate).norm() / scale);
      ASSERT_LT((fdRate - rate).norm(), kTol * scale)
          << name(e.wrap) << ", P = " << P.transpose() << ", V = " << V.transpose() << ": du/dt found "
          << fdRate.transpose() << " (finite differences), expected " << rate.transpose() << ", tolerance "
          << kTol * scale << " 1/s";
    }
  recordWorst("worst_dLdP_error", worstGrad);
  recordWorst("worst_dudt_relative_error", worstRate);
}

TEST(PulleyExit, TheWrappedAngleIsContinuousAlongACircleInTheWorkspace) {
  // The paper's circle (radius 0.2165 m about the centroid of the triangle
  // of side 1 m) seen from drums at the three vertices. |grad phi| = 1 / l
  // exactly (psi and alpha changes are perpendicular, 1 / d and r / (d l)),
  // so a step ds changes phi by at most ds / l_min; a 2 pi jump would be
  // 6 rad. Going once round, phi and L come back to where they started.
  constexpr int kSteps = 4000;
  const double radius = 0.2165;
  const double ds = 2 * kPi * radius / kSteps;
  const std::vector<Vec2> anchors = regularPolygonAnchors(3, 1.0);
  double worstStepRatio = 0, worstLap = 0, worstIntegral = 0;
  for (const Vec2& A : anchors)
    for (Wrap wrap : {Wrap::Ccw, Wrap::Cw}) {
      const CableExit e = tangentExit(A, 0.05, wrap);
      ExitGeometry prev = exitGeometry(e, Vec2(radius, 0.0));
      const ExitGeometry first = prev;
      double lengthFromU = first.L_m;  // L integrated along the path with dL = u . dP (midpoint rule)
      for (int k = 1; k <= kSteps; ++k) {
        const double a0 = 2 * kPi * (k - 1) / kSteps, a1 = 2 * kPi * k / kSteps, am = 0.5 * (a0 + a1);
        const Vec2 P0 = radius * Vec2(std::cos(a0), std::sin(a0)), P1 = radius * Vec2(std::cos(a1), std::sin(a1));
        const ExitGeometry g = exitGeometry(e, P1);
        const ExitGeometry mid = exitGeometry(e, radius * Vec2(std::cos(am), std::sin(am)));
        lengthFromU += mid.u.dot(P1 - P0);
        worstStepRatio = std::max(worstStepRatio, std::abs(g.phi_rad - prev.phi_rad) * std::min(g.l_m, prev.l_m) / ds);
        ASSERT_LE(std::abs(g.phi_rad - prev.phi_rad), 1.01 * ds / std::min(g.l_m, prev.l_m))
            << name(wrap) << ", anchor " << A.transpose() << ", step " << k << ": phi went from " << prev.phi_rad
            << " to " << g.phi_rad << " rad";
        prev = g;
      }
      worstLap = std::max(worstLap, std::abs(prev.phi_rad - first.phi_rad));
      worstIntegral = std::max(worstIntegral, std::abs(lengthFromU - prev.L_m));
      EXPECT_NEAR(prev.phi_rad, first.phi_rad, 1e-12) << "phi after one lap";
      // The midpoint rule over a closed loop of a smooth periodic integrand
      // is exact but for round-off (its error falls faster than any power
      // of ds); 4000 terms of ~3e-4 m add ~4000 eps 1 m ~ 1e-12 m.
      EXPECT_NEAR(lengthFromU, prev.L_m, 1e-12) << "the integral of u . dP round the lap is the change of L (0)";
    }
  recordWorst("worst_dphi_over_ds_by_l", worstStepRatio);
  recordWorst("worst_lap_error_rad", worstLap);
  recordWorst("worst_integral_error_m", worstIntegral);
}

TEST(PulleyExit, CirclingTheDrumItselfCrossesTheCutOnce) {
  // A point going once round the drum meets the ray opposite the reference:
  // phi jumps there by 2 pi (the cable would have wrapped a full turn more),
  // and nowhere else.
  const CableExit e = tangentExit(Vec2(-0.5, -0.2887), 0.05, Wrap::Ccw);
  constexpr int kSteps = 3600;
  int jumps = 0;
  double prev = exitGeometry(e, e.centre_m + Vec2(0.3, 0.0)).phi_rad;
  for (int k = 1; k <= kSteps; ++k) {
    const double a = 2 * kPi * k / kSteps;
    const double phi = exitGeometry(e, e.centre_m + 0.3 * Vec2(std::cos(a), std::sin(a))).phi_rad;
    if (std::abs(phi - prev) > kPi) {
      ++jumps;
      EXPECT_NEAR(std::abs(phi - prev), 2 * kPi, 0.01) << "the jump at the cut";
    }
    prev = phi;
  }
  EXPECT_EQ(jumps, 1);
}

TEST(PulleyExit, TheCentreExitIsTheDistanceToTheCentre) {
  CableExit e;  // Exit::Center by default
  e.centre_m = Vec2(0.5, -0.25);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> c(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec2 P(c(rng), c(rng));
    const ExitGeometry g = exitGeometry(e, P);
    const Vec2 D = P - e.centre_m;
    EXPECT_EQ(g.L_m, D.norm()) << "bit for bit |P - C|, the paper's eq. (7)";
    EXPECT_EQ(g.l_m, D.norm());
    EXPECT_EQ(g.u, D / D.norm());
    EXPECT_EQ(g.E_m, e.centre_m);
    EXPECT_EQ(g.phi_rad, 0.0);
  }
  // Inside the "drum" is fine: the radius is not used.
  e.radius_m = 0.05;
  EXPECT_EQ(exitGeometry(e, e.centre_m + Vec2(0.0, 0.015625)).L_m, 0.015625);  // 2^-6 m, exact
}

TEST(PulleyExit, TheZeroReferencePointsTowardsTheOrigin) {
  const CableExit implicit = tangentExit(Vec2(0.4, 0.3), 0.05, Wrap::Cw);
  CableExit explicitRef = implicit;
  explicitRef.reference = Vec2(-4.0, -3.0);  // any length
  const Vec2 P(-0.1, 0.05);
  EXPECT_EQ(exitGeometry(implicit, P).phi_rad, exitGeometry(explicitRef, P).phi_rad);
}

std::string errorOf(const CableExit& e, const Vec2& P) {
  try {
    exitGeometry(e, P);
  } catch (const std::invalid_argument& ex) {
    return ex.what();
  }
  return "(no error)";
}

TEST(PulleyExit, APointInsideOrOnTheDrumIsRefusedWithTheDistances) {
  const CableExit e = tangentExit(Vec2(0.0, 1.0), 0.5, Wrap::Ccw);
  std::string msg = errorOf(e, Vec2(0.3, 1.0));
  EXPECT_NE(msg.find("inside or on the drum: |P - C| = 0.3 m <= r = 0.5 m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("P = (0.3, 1) m"), std::string::npos) << msg;
  EXPECT_NE(msg.find("C = (0, 1) m"), std::string::npos) << msg;
  msg = errorOf(e, Vec2(0.5, 1.0));  // on the drum: d = r exactly, l = 0
  EXPECT_NE(msg.find("|P - C| = 0.5 m <= r = 0.5 m"), std::string::npos) << msg;
  EXPECT_NO_THROW(exitGeometry(e, Vec2(0.5 + 1e-9, 1.0))) << "just outside is a valid (short) free span";

  CableExit centre;
  centre.centre_m = Vec2(0.2, 0.1);
  msg = errorOf(centre, Vec2(0.2, 0.1));
  EXPECT_NE(msg.find("at the pulley centre"), std::string::npos) << msg;

  CableExit bad = tangentExit(Vec2(0.0, 0.0), 0.05, Wrap::Cw);
  msg = errorOf(bad, Vec2(1.0, 0.0));
  EXPECT_NE(msg.find("reference direction is zero"), std::string::npos) << msg;
  bad.radius_m = 0.0;
  msg = errorOf(bad, Vec2(1.0, 0.0));
  EXPECT_NE(msg.find("drum radius r = 0 m"), std::string::npos) << msg;
}

}  // namespace
}  // namespace cddr
