// The trajectory types of paths.hpp: waypoints (cubic spline, quintics),
// lines and arcs with trapezoidal or S-curve speed profiles, polylines with
// or without blends (Lissajous figures and sequences: paths_figures.cpp). Every X, Xd, Xdd is
// a closed form. Pure Eigen and standard library (no Simbody).
// Units: m, s, m/s, m/s^2, m/s^3.
#include "cddr/paths.hpp"

#include "format.hpp"
#include "path_helpers.hpp"
#include "speed_profile.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cddr {
namespace {

using detail::formatValue;
using detail::RestToRest;

using detail::fail;
using detail::finite;
using detail::formatPoint;
using detail::pieceAt;

// ================================================================ waypoints
/// One segment as a quintic in s = (t - t0) / h from the position, velocity
/// and acceleration at both ends (quintic Hermite interpolation):
///   p(s) = sum c_k s^k, c0 = p0, c1 = h v0, c2 = h^2 a0 / 2,
///   c3 = 10 D - 6 V0 - 4 V1 - 3/2 A0 + 1/2 A1,
///   c4 = -15 D + 8 V0 + 7 V1 + 3/2 A0 - A1,
///   c5 = 6 D - 3 V0 - 3 V1 - 1/2 A0 + 1/2 A1,
/// with D = p1 - p0, Vi = h vi, Ai = h^2 ai. A cubic's own end values give
/// back the cubic (c4 = c5 = 0); zero end values give the minimum-jerk
/// quintic D (10 s^3 - 15 s^4 + 6 s^5).
struct HermiteQuintic {
  double t0 = 0, h = 1;
  Vec2 c[6];

  HermiteQuintic(double t0_, double h_, const Vec2& p0, const Vec2& v0, const Vec2& a0, const Vec2& p1,
                 const Vec2& v1, const Vec2& a1)
      : t0(t0_), h(h_) {
    const Vec2 D = p1 - p0, V0 = h * v0, V1 = h * v1, A0 = h * h * a0, A1 = h * h * a1;
    c[0] = p0;
    c[1] = V0;
    c[2] = 0.5 * A0;
    c[3] = 10 * D - 6 * V0 - 4 * V1 - 1.5 * A0 + 0.5 * A1;
    c[4] = -15 * D + 8 * V0 + 7 * V1 + 1.5 * A0 - A1;
    c[5] = 6 * D - 3 * V0 - 3 * V1 - 0.5 * A0 + 0.5 * A1;
  }

  Reference at(double t) const {
    const double s = (t - t0) / h;
    Reference r;  // Horner in s; d/dt = (1/h) d/ds
    r.X = c[5];
    r.Xd = 5 * c[5];
    r.Xdd = 20 * c[5];
    for (int k = 4; k >= 0; --k) r.X = r.X * s + c[k];
    for (int k = 4; k >= 1; --k) r.Xd = r.Xd * s + k * c[k];
    for (int k = 4; k >= 2; --k) r.Xdd = r.Xdd * s + k * (k - 1) * c[k];
    r.Xd /= h;
    r.Xdd /= h * h;
    return r;
  }
};

/// Clamped C2 cubic spline through (t_i, p_i) with zero end velocities:
/// the second derivatives M_i (accelerations at the knots, m/s^2) solve the
/// tridiagonal system (h_i = t_{i+1} - t_i, d_i = (p_{i+1} - p_i) / h_i)
///   2 h_0 M_0 + h_0 M_1                          = 6 d_0                (v_0 = 0)
///   h_{i-1} M_{i-1} + 2 (h_{i-1} + h_i) M_i + h_i M_{i+1} = 6 (d_i - d_{i-1})
///   h_{n-2} M_{n-2} + 2 h_{n-2} M_{n-1}          = -6 d_{n-2}           (v_{n-1} = 0)
/// by the Thomas algorithm (the matrix is strictly diagonally dominant).
/// Velocities at the knots: v_i = d_i - h_i (2 M_i + M_{i+1}) / 6, and 0 at the last.
void clampedSpline(const std::vector<double>& t, const std::vector<Vec2>& p, std::vector<Vec2>& v,
                   std::vector<Vec2>& M) {
  const std::size_t n = p.size();
  std::vector<double> h(n - 1), diag(n), upper(n), lower(n);
  std::vector<Vec2> d(n - 1), rhs(n);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    h[i] = t[i + 1] - t[i];
    d[i] = (p[i + 1] - p[i]) / h[i];
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double hl = i > 0 ? h[i - 1] : 0.0, hr = i + 1 < n ? h[i] : 0.0;
    lower[i] = hl;
    upper[i] = hr;
    diag[i] = 2 * (hl + hr);
    const Vec2 dl = i > 0 ? d[i - 1] : Vec2::Zero().eval(), dr = i + 1 < n ? d[i] : Vec2::Zero().eval();
    rhs[i] = 6 * (dr - dl);  // the clamped ends: zero velocity in place of d_{-1}, d_{n-1}
  }
  // Forward elimination, back substitution.
  for (std::size_t i = 1; i < n; ++i) {
    const double w = lower[i] / diag[i - 1];
    diag[i] -= w * upper[i - 1];
    rhs[i] -= w * rhs[i - 1];
  }
  M.assign(n, Vec2::Zero());
  M[n - 1] = rhs[n - 1] / diag[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) M[i] = (rhs[i] - upper[i] * M[i + 1]) / diag[i];
  v.assign(n, Vec2::Zero());
  for (std::size_t i = 0; i + 1 < n; ++i) v[i] = d[i] - h[i] * (2 * M[i] + M[i + 1]) / 6;
  v[0] = Vec2::Zero();      // clamped (the formula gives 0 up to round-off)
  v[n - 1] = Vec2::Zero();
}

class Waypoints final : public Trajectory {
 public:
  explicit Waypoints(const WaypointParams& p) : m_points(p.points_m) {
    const std::size_t n = p.points_m.size();
    if (n < 2) fail("waypoints: points_m has " + std::to_string(n) + " points, needs at least 2");
    for (std::size_t i = 0; i < n; ++i)
      if (!finite(p.points_m[i]))
        fail("waypoints: points_m[" + std::to_string(i) + "] = " + formatPoint(p.points_m[i]) + " m must be finite");
    m_times = p.times_s;
    if (m_times.empty()) {
      // Minimum-jerk quintic over d in T: peak speed 15/8 d / T, peak
      // acceleration 10/sqrt(3) d / T^2, so T = max(1.875 d / v, sqrt(5.7735 d / a)).
      const double v = p.max_speed_mps, a = p.max_acceleration_mps2;
      if (!(v > 0) || !std::isfinite(v))
        fail("waypoints: max_speed_mps = " + formatValue(v) + " m/s must be > 0 (and finite) when times_s is empty");
      if (!(a > 0) || !std::isfinite(a))
        fail("waypoints: max_acceleration_mps2 = " + formatValue(a) +
             " m/s^2 must be > 0 (and finite) when times_s is empty");
      m_times.assign(n, 0.0);
      for (std::size_t i = 1; i < n; ++i) {
        const double dist = (p.points_m[i] - p.points_m[i - 1]).norm();
        if (!(dist > 0))
          fail("waypoints: points_m[" + std::to_string(i) + "] = points_m[" + std::to_string(i - 1) + "] = " +
               formatPoint(p.points_m[i]) + " m: a segment of zero length has no time from the limits; give times_s");
        m_times[i] = m_times[i - 1] + std::max(1.875 * dist / v, std::sqrt(10.0 / std::sqrt(3.0) * dist / a));
      }
    } else {
      if (m_times.size() != n)
        fail("waypoints: times_s has " + std::to_string(m_times.size()) + " entries, needs one per point (" +
             std::to_string(n) + ")");
      for (std::size_t i = 0; i < n; ++i)
        if (!std::isfinite(m_times[i]))
          fail("waypoints: times_s[" + std::to_string(i) + "] = " + formatValue(m_times[i]) + " s must be finite");
      if (m_times[0] != 0.0) fail("waypoints: times_s[0] = " + formatValue(m_times[0]) + " s must be 0");
      for (std::size_t i = 1; i < n; ++i)
        if (!(m_times[i] > m_times[i - 1]))
          fail("waypoints: times_s[" + std::to_string(i) + "] = " + formatValue(m_times[i]) +
               " s must be greater than times_s[" + std::to_string(i - 1) + "] = " + formatValue(m_times[i - 1]) +
               " s");
    }

    // Velocities and accelerations at the points.
    std::vector<Vec2> v(n, Vec2::Zero()), acc(n, Vec2::Zero());
    switch (p.interpolation) {
      case WaypointInterpolation::Cubic:  // the spline itself (its M_i at the ends too)
        clampedSpline(m_times, m_points, v, acc);
        break;
      case WaypointInterpolation::QuinticStop:  // at rest at every point
        break;
      case WaypointInterpolation::QuinticPass:  // the spline's, at rest at the ends
        clampedSpline(m_times, m_points, v, acc);
        acc.front() = Vec2::Zero();
        acc.back() = Vec2::Zero();
        break;
    }
    for (std::size_t i = 0; i + 1 < n; ++i)
      m_segments.emplace_back(m_times[i], m_times[i + 1] - m_times[i], m_points[i], v[i], acc[i], m_points[i + 1],
                              v[i + 1], acc[i + 1]);
  }

  Reference at(double t) const override {
    // Held strictly outside [0, T]; at 0 and T the segments' one-sided
    // values (the cubic's end accelerations), so a sequence sees them.
    Reference r;
    if (t < 0 || std::isnan(t)) {
      r.X = m_points.front();
      return r;
    }
    if (t > m_times.back()) {
      r.X = m_points.back();
      return r;
    }
    return m_segments[std::min(pieceAt(m_times, t), m_segments.size() - 1)].at(t);
  }
  double duration() const override { return m_times.back(); }
  std::vector<Vec2> markers() const override { return m_points; }

 private:
  std::vector<Vec2> m_points;
  std::vector<double> m_times;
  std::vector<HermiteQuintic> m_segments;
};

// =========================================================== lines and arcs
/// A line or a circular arc parametrised by its arc length s in [0, L], m:
/// P(s), P'(s) (the unit tangent) and P''(s) (the curvature vector,
/// -radial / R on an arc, 0 on a line).
struct Curve {
  bool arc = false;
  Vec2 start = Vec2::Zero();
  Vec2 end = Vec2::Zero();  // the end point as given (held after the piece)
  Vec2 dir = Vec2::Zero();  // line: unit direction
  Vec2 center = Vec2::Zero();
  double R = 0, phi0 = 0, sense = 1;  // arc: radius, m; start angle, rad; +1 ccw, -1 cw
  double length = 0;

  static Curve line(const Vec2& a, const Vec2& b) {
    Curve c;
    c.start = a;
    c.end = b;
    c.length = (b - a).norm();
    c.dir = (b - a) / c.length;
    return c;
  }
  /// Angle swept = the counter-clockwise (ccw) or clockwise turn from
  /// start to end in (0, 2 pi], 2 pi when start == end.
  static Curve circularArc(const Vec2& a, const Vec2& b, const Vec2& center, bool ccw, bool full) {
    Curve c;
    c.arc = true;
    c.start = a;
    c.end = b;
    c.center = center;
    c.R = (a - center).norm();
    c.sense = ccw ? 1.0 : -1.0;
    c.phi0 = std::atan2(a.y() - center.y(), a.x() - center.x());
    double sweep = 2 * M_PI;
    if (!full) {
      const double phi1 = std::atan2(b.y() - center.y(), b.x() - center.x());
      sweep = std::fmod(c.sense * (phi1 - c.phi0), 2 * M_PI);
      if (sweep <= 0) sweep += 2 * M_PI;
    }
    c.length = c.R * sweep;
    return c;
  }

  void eval(double s, Vec2& P, Vec2& dP, Vec2& ddP) const {
    if (!arc) {
      P = start + s * dir;
      dP = dir;
      ddP = Vec2::Zero();
      return;
    }
    const double phi = phi0 + sense * s / R;
    const Vec2 radial(std::cos(phi), std::sin(phi));
    P = center + R * radial;
    dP = sense * Vec2(-radial.y(), radial.x());
    ddP = -radial / R;
  }
};

/// X = P(s(t)), Xd = P'(s) sd, Xdd = P'(s) sdd + P''(s) sd^2.
Reference alongCurve(const Curve& c, const detail::ProfileSample& q) {
  Vec2 P, dP, ddP;
  c.eval(q.s, P, dP, ddP);
  Reference r;
  r.X = P;
  r.Xd = dP * q.sd;
  r.Xdd = dP * q.sdd + ddP * (q.sd * q.sd);
  return r;
}

void checkLimits(const std::string& who, const MotionLimits& l, SpeedProfile profile) {
  if (!(l.max_speed_mps > 0) || !std::isfinite(l.max_speed_mps))
    fail(who + ": limits.max_speed_mps = " + formatValue(l.max_speed_mps) + " m/s must be > 0 and finite");
  if (!(l.max_acceleration_mps2 > 0) || !std::isfinite(l.max_acceleration_mps2))
    fail(who + ": limits.max_acceleration_mps2 = " + formatValue(l.max_acceleration_mps2) +
         " m/s^2 must be > 0 and finite");
  if (profile == SpeedProfile::SCurve && (!(l.max_jerk_mps3 > 0) || !std::isfinite(l.max_jerk_mps3)))
    fail(who + ": limits.max_jerk_mps3 = " + formatValue(l.max_jerk_mps3) +
         " m/s^3 must be > 0 and finite for the SCurve profile");
  if (profile != SpeedProfile::SCurve && profile != SpeedProfile::Trapezoidal)
    fail(who + ": profile = " + std::to_string(static_cast<int>(profile)) + " is not a SpeedProfile");
}

/// The profile of one piece, rest to rest, with the limits the piece's
/// vector motion must keep. A line: v = min(v_max, cap), a_max, j_max.
/// An arc of radius R with speed sd <= v, tangential acceleration |sdd| <= a_t
/// and |sddd| <= j_t has (t the tangent, n the inward normal)
///   Xdd  = sdd t + sd^2 / R n,                         |Xdd|^2  <= a_t^2 + v^4 / R^2,
///   Xddd = (sddd - sd^3 / R^2) t + 3 sd sdd / R n,     |Xddd|^2 <= (j_t + v^3 / R^2)^2 + (3 v a_t / R)^2.
/// Reduced limits that keep these bounds within (a_max, j_max):
///   v   = min(v_max, cap, (a_max R / sqrt 2)^(1/2), [SCurve] (j_max R^2 / 4)^(1/3))
///         (so v^2 / R <= a_max / sqrt 2 and v^3 / R^2 <= j_max / 4),
///   a_t = sqrt(a_max^2 - v^4 / R^2)  (>= a_max / sqrt 2),
///   [SCurve] a_t <= j_max R / (3 sqrt(2) v)  (so 3 v a_t / R <= j_max / sqrt 2),
///   [SCurve] j_t = sqrt(j_max^2 - (3 v a_t / R)^2) - v^3 / R^2  (>= (1/sqrt 2 - 1/4) j_max).
RestToRest pieceProfile(const Curve& c, SpeedProfile profile, const MotionLimits& l, double cap) {
  double v = std::min(l.max_speed_mps, cap), a = l.max_acceleration_mps2, j = l.max_jerk_mps3;
  const bool scurve = profile == SpeedProfile::SCurve;
  if (c.arc) {
    const double R = c.R, amax = a, jmax = j;
    v = std::min(v, std::sqrt(amax * R / std::sqrt(2.0)));
    if (scurve) v = std::min(v, std::cbrt(jmax * R * R / 4));
    const double centripetal = v * v / R;
    a = std::sqrt(std::max(0.0, amax * amax - centripetal * centripetal));
    if (scurve) {
      a = std::min(a, jmax * R / (3 * std::sqrt(2.0) * v));
      const double normal = 3 * v * a / R;
      j = std::sqrt(std::max(0.0, jmax * jmax - normal * normal)) - v * v * v / (R * R);
    }
  }
  return scurve ? RestToRest::sCurve(c.length, v, a, j) : RestToRest::trapezoidal(c.length, v, a);
}

/// Pieces one after another, each rest to rest with its own profile.
class Path final : public Trajectory {
 public:
  explicit Path(const PathParams& p) {
    checkLimits("path", p.limits, p.profile);
    if (p.segments.empty()) fail("path: segments is empty, needs at least 1");
    double t = 0;
    for (std::size_t i = 0; i < p.segments.size(); ++i) {
      const PathSegment& s = p.segments[i];
      const std::string who = "path: segment " + std::to_string(i + 1) + ": ";
      if (!finite(s.start_m)) fail(who + "start_m = " + formatPoint(s.start_m) + " m must be finite");
      if (!finite(s.end_m)) fail(who + "end_m = " + formatPoint(s.end_m) + " m must be finite");
      if (!(s.max_speed_mps > 0))
        fail(who + "max_speed_mps = " + formatValue(s.max_speed_mps) + " m/s must be > 0 (infinity: no cap)");
      if (i > 0) {
        const Vec2& prev = p.segments[i - 1].end_m;
        if ((s.start_m - prev).norm() > 1e-9)
          fail(who + "start_m = " + formatPoint(s.start_m) + " m must be where segment " + std::to_string(i) +
               " ended, end_m = " + formatPoint(prev) + " m (to 1e-9 m)");
      }
      Curve c;
      if (s.arc) {
        if (!finite(s.center_m)) fail(who + "center_m = " + formatPoint(s.center_m) + " m must be finite");
        const double r0 = (s.start_m - s.center_m).norm(), r1 = (s.end_m - s.center_m).norm();
        if (!(r0 > 0))
          fail(who + "arc start_m = center_m = " + formatPoint(s.center_m) + " m: the radius must be > 0");
        if (std::abs(r1 - r0) > 1e-9 * r0)
          fail(who + "arc end_m = " + formatPoint(s.end_m) + " m is " + formatValue(r1) + " m from center_m = " +
               formatPoint(s.center_m) + " m but start_m = " + formatPoint(s.start_m) + " m is " + formatValue(r0) +
               " m (they must agree to 1e-9 relative)");
        // start == end (to the joins' 1e-9 m): a full circle.
        c = Curve::circularArc(s.start_m, s.end_m, s.center_m, s.ccw, (s.end_m - s.start_m).norm() <= 1e-9);
      } else {
        if (s.start_m == s.end_m)
          fail(who + "line start_m = end_m = " + formatPoint(s.start_m) + " m: a line needs two distinct points");
        c = Curve::line(s.start_m, s.end_m);
      }
      m_curves.push_back(c);
      m_profiles.push_back(pieceProfile(c, p.profile, p.limits, s.max_speed_mps));
      m_start.push_back(t);
      t += m_profiles.back().duration();
    }
    m_duration = t;
    m_markers.push_back(p.segments.front().start_m);
    for (const PathSegment& s : p.segments) m_markers.push_back(s.end_m);
  }

  Reference at(double t) const override {
    Reference r;
    if (!(t > 0)) {
      r.X = m_curves.front().start;
      return r;
    }
    if (t >= m_duration) {
      r.X = m_curves.back().end;
      return r;
    }
    const std::size_t k = pieceAt(m_start, t);
    return alongCurve(m_curves[k], m_profiles[k].at(t - m_start[k]));
  }
  double duration() const override { return m_duration; }
  std::vector<Vec2> markers() const override { return m_markers; }

 private:
  std::vector<Curve> m_curves;
  std::vector<RestToRest> m_profiles;
  std::vector<double> m_start;
  double m_duration = 0;
  std::vector<Vec2> m_markers;
};

// ---------------------------------------------------------- blended lines
/// Lines and tangent arcs traversed by one trapezoid over the whole length.
class BlendedLines final : public Trajectory {
 public:
  BlendedLines(const LinesParams& p) : m_points(p.points_m) {
    const double R = p.blend_radius_m;
    const std::size_t n = m_points.size();
    // Tangent length of the arc at each corner: d_k = R tan(theta_k / 2),
    // theta_k the turn between the incoming and outgoing directions.
    std::vector<double> d(n, 0.0), theta(n, 0.0);
    std::vector<Vec2> dirs(n - 1);
    std::vector<double> len(n - 1);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      len[i] = (m_points[i + 1] - m_points[i]).norm();
      dirs[i] = (m_points[i + 1] - m_points[i]) / len[i];
    }
    for (std::size_t k = 1; k + 1 < n; ++k) {
      const Vec2 &u = dirs[k - 1], &w = dirs[k];
      const double cross = u.x() * w.y() - u.y() * w.x(), dot = u.dot(w);
      theta[k] = std::atan2(std::abs(cross), dot);
      if (dot <= -1 + 1e-12)
        fail("lines: the corner at points_m[" + std::to_string(k) + "] = " + formatPoint(m_points[k]) +
             " m reverses the direction: no arc of blend_radius_m = " + formatValue(R) + " m blends it");
      d[k] = R * std::tan(theta[k] / 2);
    }
    for (std::size_t i = 0; i + 1 < n; ++i) {
      if (d[i] + d[i + 1] > len[i] * (1 + 1e-12)) {
        const std::size_t k = d[i + 1] > 0 ? i + 1 : i;  // the corner that does not fit after the ones before
        fail("lines: blend_radius_m = " + formatValue(R) + " m does not fit the corner at points_m[" +
             std::to_string(k) + "] = " + formatPoint(m_points[k]) + " m: the arcs need " +
             formatValue(d[i] + d[i + 1]) + " m of the segment points_m[" + std::to_string(i) + "] -> points_m[" +
             std::to_string(i + 1) + "], which is " + formatValue(len[i]) + " m long");
      }
    }
    // The pieces: line to the arc's start, the arc (turning left: ccw, center
    // on the left normal of the incoming direction), ..., the last line.
    Vec2 from = m_points[0];
    for (std::size_t k = 1; k + 1 < n; ++k) {
      if (!(d[k] > 0)) continue;  // straight on: no arc
      const Vec2 a = m_points[k] - d[k] * dirs[k - 1], b = m_points[k] + d[k] * dirs[k];
      const Vec2 &u = dirs[k - 1], &w = dirs[k];
      const bool left = u.x() * w.y() - u.y() * w.x() > 0;
      const Vec2 normal = left ? Vec2(-u.y(), u.x()) : Vec2(u.y(), -u.x());
      // (A leg used up by both arcs, to round-off, has no line.)
      if ((a - from).dot(u) > 0) addCurve(Curve::line(from, a));
      Curve arc = Curve::circularArc(a, b, a + R * normal, left, false);
      arc.length = R * theta[k];  // the exact sweep (the atan2 of b would round)
      addCurve(arc);
      from = b;
    }
    if ((m_points.back() - from).dot(dirs.back()) > 0) addCurve(Curve::line(from, m_points.back()));
    m_curves.back().end = m_points.back();
    // One trapezoid: a_t = a_max / sqrt 2 and v <= sqrt(a_max R / sqrt 2),
    // so |Xdd|^2 = a_t^2 + (v^2 / R)^2 <= a_max^2 on the arcs.
    const double amax = p.limits.max_acceleration_mps2;
    const double v = std::min(p.limits.max_speed_mps, std::sqrt(amax * R / std::sqrt(2.0)));
    m_profile = RestToRest::trapezoidal(m_cumulative.back(), v, amax / std::sqrt(2.0));
    m_cumulative.pop_back();  // start of each piece
  }

  Reference at(double t) const override {
    const detail::ProfileSample q = m_profile.at(t);
    if (!(t > 0)) return alongCurve(m_curves.front(), detail::ProfileSample{});
    if (t >= m_profile.duration()) {
      Reference r;
      r.X = m_points.back();
      return r;
    }
    const std::size_t k = pieceAt(m_cumulative, q.s);
    detail::ProfileSample local = q;
    local.s = std::min(q.s - m_cumulative[k], m_curves[k].length);
    return alongCurve(m_curves[k], local);
  }
  double duration() const override { return m_profile.duration(); }
  std::vector<Vec2> markers() const override { return m_points; }

 private:
  void addCurve(const Curve& c) {
    if (m_cumulative.empty()) m_cumulative.push_back(0.0);
    m_curves.push_back(c);
    m_cumulative.push_back(m_cumulative.back() + c.length);
  }

  std::vector<Vec2> m_points;
  std::vector<Curve> m_curves;
  std::vector<double> m_cumulative;
  RestToRest m_profile;
};

}  // namespace

std::unique_ptr<Trajectory> makeWaypoints(const WaypointParams& params) {
  return std::make_unique<Waypoints>(params);
}

std::unique_ptr<Trajectory> makePath(const PathParams& params) { return std::make_unique<Path>(params); }

std::unique_ptr<Trajectory> makeLines(const LinesParams& p) {
  const std::size_t n = p.points_m.size();
  if (n < 2) fail("lines: points_m has " + std::to_string(n) + " points, needs at least 2");
  for (std::size_t i = 0; i < n; ++i)
    if (!finite(p.points_m[i]))
      fail("lines: points_m[" + std::to_string(i) + "] = " + formatPoint(p.points_m[i]) + " m must be finite");
  for (std::size_t i = 1; i < n; ++i)
    if (p.points_m[i] == p.points_m[i - 1])
      fail("lines: points_m[" + std::to_string(i) + "] = points_m[" + std::to_string(i - 1) + "] = " +
           formatPoint(p.points_m[i]) + " m: consecutive points must differ");
  if (!(p.blend_radius_m >= 0) || !std::isfinite(p.blend_radius_m))
    fail("lines: blend_radius_m = " + formatValue(p.blend_radius_m) + " m must be >= 0 and finite");
  checkLimits("lines", p.limits, p.profile);
  if (p.blend_radius_m > 0) {
    if (p.profile != SpeedProfile::Trapezoidal)
      fail("lines: blend_radius_m = " + formatValue(p.blend_radius_m) +
           " m needs profile Trapezoidal (a circular blend entered at speed steps the acceleration, which no jerk "
           "limit allows)");
    return std::make_unique<BlendedLines>(p);
  }
  PathParams path;
  path.profile = p.profile;
  path.limits = p.limits;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    PathSegment s;
    s.start_m = p.points_m[i];
    s.end_m = p.points_m[i + 1];
    path.segments.push_back(s);
  }
  return std::make_unique<Path>(path);
}

}  // namespace cddr
