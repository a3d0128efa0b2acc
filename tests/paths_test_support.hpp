// Shared by the test_paths sources.
//
// The trajectory types of paths.hpp: derivatives against central
// differences for every type, the waypoints' interpolation properties, the
// speed, acceleration and jerk limits of paths and polylines sampled every
// millisecond, the geometry of arcs, the 1-D profiles' closed forms, the
// sequences' joins and the messages of bad inputs.
#pragma once

#include "cddr/paths.hpp"

#include "../plugin/src/speed_profile.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <sstream>
#include <string>
#include <vector>


namespace cddr::paths_test {


constexpr double kEps = std::numeric_limits<double>::epsilon();
// A limit is met when the sampled value is within this relative margin:
// the profiles reach their limits exactly in exact arithmetic, so only
// round-off (~1e-15 relative) separates them from it.
constexpr double kLimitMargin = 1e-9;

inline std::string str(const Vec2& v) {
  std::ostringstream os;
  os.precision(12);
  os << "(" << v.x() << ", " << v.y() << ")";
  return os.str();
}

// ------------------------------------------------------------- derivatives
struct DerivativeStats {
  double maxVelocityError = 0;      ///< max |Xd - central difference of X|, m/s
  double maxAccelerationError = 0;  ///< max |Xdd - central difference of Xd|, m/s^2
  int checked = 0;                  ///< sample times checked
  int steps = 0;                    ///< sample times skipped: an acceleration step within +-hV
};

/// Xd and Xdd at N times spread over [-0.02 T, 1.02 T] (the held ends
/// included) against central differences of X and Xd.
///  - Velocity, hV = 1e-5 s: the central difference's truncation error is
///    <= hV^2 / 6 sup|X'''| <= hV^2 J / 6 (J an upper bound of the jerk of
///    the case); round-off: X is a few products of O(1 m) terms, wrong by
///    at most 64 eps * 1 m, so the difference is off by <= 64 eps m / hV.
///  - Acceleration, hA = 1e-6 s: the central difference of Xd is the mean of
///    Xdd over [t - hA, t + hA], off from Xdd(t) by <= hA J / 2 even across
///    a step in the jerk (S-curve switches, spline knots); round-off
///    64 eps * 2 m/s / hA (speeds here are below 2 m/s).
///  - A step in the acceleration (the trapezoid's switches, a blend arc
///    entered at speed) is not differentiable: a time t is skipped when
///    |Xdd(t + hV) - Xdd(t - hV)| exceeds what the jerk J allows (2 hV J
///    plus round-off), and counted; types with continuous Xdd must have none.
inline DerivativeStats checkDerivatives(const Trajectory& tr, double J, const std::string& name, int N = 1500) {
  constexpr double hV = 1e-5, hA = 1e-6;
  const double tolV = hV * hV * J / 6 + 64 * kEps * 1.0 / hV;
  const double tolA = hA * J / 2 + 64 * kEps * 2.0 / hA;
  const double T = tr.duration();
  DerivativeStats st;
  double tV = 0, tA = 0;
  for (int i = 0; i < N; ++i) {
    const double t = -0.02 * T + 1.04 * T * (i + 0.381966) / N;
    const Reference mV = tr.at(t - hV), pV = tr.at(t + hV), c = tr.at(t);
    if ((pV.Xdd - mV.Xdd).norm() > 2 * hV * J + 1e-9) {
      ++st.steps;
      continue;
    }
    const Reference mA = tr.at(t - hA), pA = tr.at(t + hA);
    const double eV = (c.Xd - (pV.X - mV.X) / (2 * hV)).norm();
    const double eA = (c.Xdd - (pA.Xd - mA.Xd) / (2 * hA)).norm();
    if (eV > st.maxVelocityError) st.maxVelocityError = eV, tV = t;
    if (eA > st.maxAccelerationError) st.maxAccelerationError = eA, tA = t;
    ++st.checked;
  }
  {
    const Reference m = tr.at(tV - hV), p = tr.at(tV + hV);
    EXPECT_LE(st.maxVelocityError, tolV) << name << ": at t = " << tV << " s Xd = " << str(tr.at(tV).Xd)
                                         << " m/s, expected the central difference " << str((p.X - m.X) / (2 * hV))
                                         << ", found |difference| " << st.maxVelocityError << " > tolerance " << tolV;
  }
  {
    const Reference m = tr.at(tA - hA), p = tr.at(tA + hA);
    EXPECT_LE(st.maxAccelerationError, tolA)
        << name << ": at t = " << tA << " s Xdd = " << str(tr.at(tA).Xdd) << " m/s^2, expected the central difference "
        << str((p.Xd - m.Xd) / (2 * hA)) << ", found |difference| " << st.maxAccelerationError << " > tolerance "
        << tolA;
  }
  EXPECT_GE(st.checked, N * 9 / 10) << name << ": only " << st.checked << " of " << N << " times checked";
  std::printf("[ measured ] %-34s max|Xd - FD| = %.2e m/s (tol %.1e), max|Xdd - FD| = %.2e m/s^2 (tol %.1e), "
              "%d steps skipped\n",
              name.c_str(), st.maxVelocityError, tolV, st.maxAccelerationError, tolA, st.steps);
  return st;
}

// ------------------------------------------------------------ sampled limits
struct SampledLimits {
  double speed = 0, acceleration = 0, jerk = 0;  // max |Xd|, |Xdd|, |Xdd(t + dt) - Xdd(t)| / dt
};

/// Every dt = 1 ms from 0 to past the end. The jerk is the forward
/// difference of Xdd over dt, the mean of Xddd over the interval, so it is
/// bounded by max |Xddd| even across a switch of the jerk.
inline SampledLimits sampleLimits(const Trajectory& tr, double dt = 1e-3) {
  SampledLimits m;
  const int n = static_cast<int>(std::ceil(tr.duration() / dt)) + 2;
  Reference prev = tr.at(0);
  for (int k = 0; k <= n; ++k) {
    const Reference r = tr.at(k * dt);
    m.speed = std::max(m.speed, r.Xd.norm());
    m.acceleration = std::max(m.acceleration, r.Xdd.norm());
    if (k > 0) m.jerk = std::max(m.jerk, (r.Xdd - prev.Xdd).norm() / dt);
    prev = r;
  }
  return m;
}

inline void expectWithinLimits(const Trajectory& tr, const MotionLimits& l, bool jerk, const std::string& name) {
  const SampledLimits m = sampleLimits(tr);
  const double v = l.max_speed_mps * (1 + kLimitMargin), a = l.max_acceleration_mps2 * (1 + kLimitMargin);
  const double j = l.max_jerk_mps3 * (1 + kLimitMargin);
  EXPECT_LE(m.speed, v) << name << ": expected |Xd| <= " << l.max_speed_mps << " m/s, found " << m.speed
                        << " (tolerance " << kLimitMargin << " relative)";
  EXPECT_LE(m.acceleration, a) << name << ": expected |Xdd| <= " << l.max_acceleration_mps2 << " m/s^2, found "
                               << m.acceleration << " (tolerance " << kLimitMargin << " relative)";
  if (jerk) {
    EXPECT_LE(m.jerk, j) << name << ": expected |Xddd| <= " << l.max_jerk_mps3 << " m/s^3, found " << m.jerk
                         << " (tolerance " << kLimitMargin << " relative)";
  }
  std::printf("[ measured ] %-34s max|Xd| = %.6g of %g m/s, max|Xdd| = %.6g of %g m/s^2, max jerk(FD 1 ms) = %.6g%s\n",
              name.c_str(), m.speed, l.max_speed_mps, m.acceleration, l.max_acceleration_mps2, m.jerk,
              jerk ? (" of " + std::to_string(l.max_jerk_mps3) + " m/s^3").c_str() : " m/s^3 (not limited)");
}

// ------------------------------------------------------------------ inputs
inline MotionLimits testLimits() {
  MotionLimits l;
  l.max_speed_mps = 0.8;
  l.max_acceleration_mps2 = 3.0;
  l.max_jerk_mps3 = 40.0;
  return l;
}

inline PathSegment line(const Vec2& a, const Vec2& b, double cap = std::numeric_limits<double>::infinity()) {
  PathSegment s;
  s.start_m = a;
  s.end_m = b;
  s.max_speed_mps = cap;
  return s;
}

inline PathSegment arc(const Vec2& a, const Vec2& b, const Vec2& c, bool ccw) {
  PathSegment s;
  s.start_m = a;
  s.end_m = b;
  s.arc = true;
  s.center_m = c;
  s.ccw = ccw;
  return s;
}

/// Lines and arcs of radius 0.1, 0.05 and 0.02 m, both senses, a full
/// circle and a capped line.
inline PathParams linesAndArcs(SpeedProfile profile) {
  PathParams p;
  p.profile = profile;
  p.limits = testLimits();
  p.segments = {line({0, 0}, {0.3, 0}),
                arc({0.3, 0}, {0.4, 0.1}, {0.3, 0.1}, true),         // quarter, ccw, R = 0.1
                line({0.4, 0.1}, {0.4, 0.4}, 0.25),                  // capped at 0.25 m/s
                arc({0.4, 0.4}, {0.4, 0.4}, {0.45, 0.4}, false),     // full circle, cw, R = 0.05
                arc({0.4, 0.4}, {0.36, 0.4}, {0.38, 0.4}, false),    // half, cw, R = 0.02
                line({0.36, 0.4}, {0.0, 0.1})};
  return p;
}

inline WaypointParams testWaypoints(WaypointInterpolation interp) {
  WaypointParams w;
  w.points_m = {{0, 0}, {0.2, 0.05}, {0.25, 0.3}, {0.0, 0.2}, {-0.1, 0.1}};
  w.times_s = {0, 0.6, 1.3, 1.8, 2.5};
  w.interpolation = interp;
  return w;
}

// Jerk bound of a trapezoid on an arc of radius R (its tangential jerk is 0):
// |Xddd| <= v^3 / R^2 + 3 v a / R with v <= sqrt(a R / sqrt 2) (paths.hpp).
inline double trapezoidArcJerk(double a, double R) {
  const double v = std::sqrt(a * R / std::sqrt(2.0));
  return v * v * v / (R * R) + 3 * v * a / R;
}


}  // namespace cddr::paths_test
