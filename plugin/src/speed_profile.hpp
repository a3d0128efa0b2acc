// One-dimensional rest-to-rest time scalings s(t) from 0 to a distance D
// (not a public header): the trapezoidal (constant acceleration, cruise,
// constant deceleration) and the jerk-limited S-curve (seven phases of
// constant jerk +j, 0, -j, 0, -j, 0, +j). Pure standard library.
// Units: s in m, t in s, sd in m/s, sdd in m/s^2, sddd in m/s^3.
#pragma once

#include <algorithm>
#include <cmath>

namespace cddr::detail {

struct ProfileSample {
  double s = 0;     ///< distance travelled, m
  double sd = 0;    ///< speed, m/s
  double sdd = 0;   ///< acceleration, m/s^2
  double sddd = 0;  ///< jerk, m/s^3 (0 in the trapezoid's phases)
};

/// Both profiles share one shape: an acceleration half of duration
/// Ta = 2 Tj + Tc (jerk +j for Tj, constant acceleration ap for Tc, jerk -j
/// for Tj; the trapezoid has Tj = 0), a cruise at the peak speed vp for Tv,
/// and the deceleration half, the mirror image s(T - u) = D - s(u).
/// The acceleration half is symmetric about Ta / 2, so it covers vp Ta / 2
/// and D = vp (Ta + Tv).
class RestToRest {
 public:
  /// Trapezoid with speed limit v (m/s) and acceleration limit a (m/s^2):
  /// cruise when D >= v^2 / a, else a triangle with vp = sqrt(D a).
  /// Duration T = D / v + v / a (or 2 sqrt(D / a)).
  static RestToRest trapezoidal(double D, double v, double a) {
    RestToRest p;
    p.m_D = D;
    if (!(D > 0)) return p;
    p.m_ap = a;
    p.m_vp = (D >= v * v / a) ? v : std::sqrt(D * a);
    p.m_Tc = p.m_vp / a;
    p.m_Tv = std::max(0.0, D / p.m_vp - p.m_Tc);  // D = vp (Tc + Tv)
    return p;
  }

  /// S-curve with limits v (m/s), a (m/s^2), j (m/s^3), time-optimal for
  /// rest to rest. Cases:
  ///  - the speed limit is reached: ap = a when v j >= a^2 (a constant
  ///    acceleration phase of Tc = v / a - a / j), else ap = sqrt(v j) (none);
  ///    the acceleration half lasts Ta = v / ap + ap / j and covers v Ta / 2,
  ///    so this needs D >= v Ta; T = D / v + Ta (= D/v + v/a + a/j when
  ///    v j >= a^2, the closed form of the time-optimal move);
  ///  - shorter, but D >= 2 a^3 / j^2: ap = a, no cruise, and
  ///    D = vp Ta = vp^2 / a + vp a / j gives
  ///    vp = 2 D a / (a^2 / j + sqrt(a^4 / j^2 + 4 D a)) (the stable root);
  ///  - shorter still: no constant-acceleration phase either,
  ///    D = 2 vp sqrt(vp / j), vp = (D sqrt(j) / 2)^(2/3), ap = sqrt(vp j).
  static RestToRest sCurve(double D, double v, double a, double j) {
    RestToRest p;
    p.m_D = D;
    if (!(D > 0)) return p;
    p.m_j = j;
    const double apv = (v * j >= a * a) ? a : std::sqrt(v * j);
    const double Tav = v / apv + apv / j;
    if (D >= v * Tav) {
      p.m_vp = v;
      p.m_ap = apv;
    } else if (D >= 2 * a * a * a / (j * j)) {
      const double b = a * a / j;
      p.m_vp = 2 * D * a / (b + std::sqrt(b * b + 4 * D * a));
      p.m_ap = a;
    } else {
      p.m_vp = std::cbrt(D * D * j / 4);  // (D sqrt(j) / 2)^(2/3)
      p.m_ap = std::sqrt(p.m_vp * j);
    }
    p.m_Tj = p.m_ap / j;
    p.m_Tc = std::max(0.0, p.m_vp / p.m_ap - p.m_Tj);  // vp = ap (Tj + Tc)
    p.m_Tv = std::max(0.0, D / p.m_vp - (2 * p.m_Tj + p.m_Tc));
    return p;
  }

  double distance() const { return m_D; }                                 ///< m
  double duration() const { return 2 * accelerationTime() + m_Tv; }       ///< s
  double peakSpeed() const { return m_vp; }                               ///< m/s
  double peakAcceleration() const { return m_ap; }                        ///< m/s^2
  double accelerationTime() const { return 2 * m_Tj + m_Tc; }             ///< Ta, s
  double cruiseTime() const { return m_Tv; }                              ///< Tv, s
  double jerkTime() const { return m_Tj; }                                ///< Tj, s

  /// s(t) and its derivatives; 0 before t = 0, D (at rest) after T, and
  /// s(T) = D exactly.
  ProfileSample at(double t) const {
    ProfileSample r;
    if (!(m_D > 0) || t <= 0) return r;
    const double Ta = accelerationTime(), T = duration();
    if (t >= T) {
      r.s = m_D;
      return r;
    }
    if (t <= Ta) return accelerating(t);
    if (t <= Ta + m_Tv) {  // cruise from s(Ta) = vp Ta / 2
      r.s = 0.5 * m_vp * Ta + m_vp * (t - Ta);
      r.sd = m_vp;
      return r;
    }
    // Deceleration: the mirror image of the acceleration, u = T - t.
    const ProfileSample m = accelerating(T - t);
    r.s = m_D - m.s;
    r.sd = m.sd;
    r.sdd = -m.sdd;
    r.sddd = m.sddd;
    return r;
  }

 private:
  // The acceleration half, 0 <= t <= Ta: jerk +j, 0, -j over Tj, Tc, Tj.
  ProfileSample accelerating(double t) const {
    ProfileSample r;
    const double j = m_j, ap = m_ap, Tj = m_Tj, Tc = m_Tc;
    const double v1 = 0.5 * ap * Tj, s1 = ap * Tj * Tj / 6;  // end of the first phase
    if (t < Tj) {
      r.sddd = j;
      r.sdd = j * t;
      r.sd = 0.5 * j * t * t;
      r.s = j * t * t * t / 6;
      return r;
    }
    if (t < Tj + Tc) {
      const double u = t - Tj;
      r.sdd = ap;
      r.sd = v1 + ap * u;
      r.s = s1 + v1 * u + 0.5 * ap * u * u;
      return r;
    }
    const double v2 = v1 + ap * Tc, s2 = s1 + v1 * Tc + 0.5 * ap * Tc * Tc;
    const double u = t - Tj - Tc;
    r.sddd = -j;
    r.sdd = ap - j * u;
    r.sd = v2 + ap * u - 0.5 * j * u * u;
    r.s = s2 + v2 * u + 0.5 * ap * u * u - j * u * u * u / 6;
    return r;
  }

  double m_D = 0, m_vp = 0, m_ap = 0, m_j = 0;
  double m_Tj = 0, m_Tc = 0, m_Tv = 0;
};

}  // namespace cddr::detail
