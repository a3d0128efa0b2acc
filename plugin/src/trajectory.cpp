#include "cddr/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>
#include <vector>

namespace cddr {
namespace {

class Circle final : public Trajectory {
 public:
  explicit Circle(const CircleParams& p) : m_p(p) {
    if (!(p.radius_m > 0) || !std::isfinite(p.radius_m))
      throw std::invalid_argument("circle: radius must be > 0 m");
    if (!(p.period_s > 0) || !std::isfinite(p.period_s))
      throw std::invalid_argument("circle: period must be > 0 s");
    if (!(p.revolutions > 0) || !std::isfinite(p.revolutions))
      throw std::invalid_argument("circle: revolutions must be > 0");
  }

  Reference at(double t) const override {
    double phi, phid, phidd;
    angle(t, phi, phid, phidd);
    const double R = m_p.radius_m;
    const Vec2 radial(std::cos(phi), std::sin(phi));
    const Vec2 tangent(-radial.y(), radial.x());
    Reference ref;
    ref.X = m_p.center_m + R * radial;
    ref.Xd = R * phid * tangent;
    // d/dt (R phid t) = R phidd t - R phid^2 radial
    ref.Xdd = R * phidd * tangent - R * phid * phid * radial;
    return ref;
  }

  double duration() const override { return m_p.period_s * m_p.revolutions; }

 private:
  // phi(t) = phi0 + Phi s(t/T), with Phi = 2 pi k the total angle and
  // T = k period the time of the whole motion.
  void angle(double t, double& phi, double& phid, double& phidd) const {
    const double T = duration();
    const double Phi = 2.0 * M_PI * m_p.revolutions;
    phi = m_p.start_angle_rad;
    phid = phidd = 0.0;
    if (t <= 0.0) return;
    if (t >= T) { phi += Phi; return; }
    switch (m_p.profile) {
      case CircleProfile::BangBang: {
        // alpha = 4 Phi / T^2 (= 8 pi rad/s^2 for the paper's 1 s circle):
        // Phi/2 is reached at T/2 with phi = alpha t^2 / 2.
        const double alpha = 4.0 * Phi / (T * T);
        if (t <= T / 2) {
          phi += 0.5 * alpha * t * t;
          phid = alpha * t;
          phidd = alpha;
        } else {
          const double tr = T - t;  // symmetric second half
          phi += Phi - 0.5 * alpha * tr * tr;
          phid = alpha * tr;
          phidd = -alpha;
        }
        return;
      }
      case CircleProfile::Smooth: {
        const double s = t / T;
        phi += Phi * (10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5));
        phid = Phi / T * (30 * s * s - 60 * std::pow(s, 3) + 30 * std::pow(s, 4));
        phidd = Phi / (T * T) * (60 * s - 180 * s * s + 120 * std::pow(s, 3));
        return;
      }
      case CircleProfile::Constant:
        phi += Phi * t / T;
        phid = Phi / T;
        return;
    }
  }

  CircleParams m_p;
};

class Hold final : public Trajectory {
 public:
  Hold(const Vec2& point, double duration) : m_point(point), m_duration(duration) {}
  Reference at(double) const override {
    Reference r;
    r.X = m_point;
    return r;
  }
  double duration() const override { return m_duration; }

 private:
  Vec2 m_point;
  double m_duration;
};

}  // namespace

std::unique_ptr<Trajectory> makeCircle(const CircleParams& params) {
  return std::make_unique<Circle>(params);
}

std::unique_ptr<Trajectory> makeHold(const Vec2& point_m, double duration_s) {
  return std::make_unique<Hold>(point_m, duration_s);
}

namespace {

class Oriented final : public Trajectory {
 public:
  Oriented(std::shared_ptr<const Trajectory> path, const OrientationParams& p) : m_path(std::move(path)), m_p(p) {
    if (!m_path) throw std::invalid_argument("orientation: a path is required");
    if (!std::isfinite(p.theta0_rad)) throw std::invalid_argument("orientation: theta0 must be finite");
    if (!std::isfinite(p.amplitude_rad)) throw std::invalid_argument("orientation: amplitude must be finite");
    if (p.profile != OrientationProfile::FollowPath || p.amplitude_rad == 0) return;
    // s(t) = integral of |Xd_R| on nodes t_k = k h, by Simpson's rule on
    // each interval (with its midpoint).
    const double T = m_path->duration();
    const int intervals = std::max(1, static_cast<int>(std::ceil(T / kMaxStep_s)));
    m_h = T / intervals;
    m_s.assign(intervals + 1, 0.0);
    m_speed.assign(intervals + 1, 0.0);
    m_speed[0] = speed(0.0);
    for (int k = 1; k <= intervals; ++k) {
      const double t0 = (k - 1) * m_h;
      m_speed[k] = speed(k * m_h);
      m_s[k] = m_s[k - 1] + m_h / 6.0 * (m_speed[k - 1] + 4.0 * speed(t0 + 0.5 * m_h) + m_speed[k]);
    }
    m_total = m_s.back();
  }

  Reference at(double t) const override {
    Reference ref = m_path->at(t);
    ref.theta = m_p.theta0_rad;
    if (!(m_total > 0)) return ref;
    const double T = m_path->duration();
    if (t <= 0 || t >= T) {
      ref.theta += t <= 0 ? 0.0 : m_p.amplitude_rad;
      return ref;
    }
    // Cubic Hermite of s between the nodes, with the exact speeds.
    const int k = std::min(static_cast<int>(t / m_h), static_cast<int>(m_s.size()) - 2);
    const double x = (t - k * m_h) / m_h;
    const double h00 = (1 + 2 * x) * (1 - x) * (1 - x), h10 = x * (1 - x) * (1 - x);
    const double h01 = x * x * (3 - 2 * x), h11 = x * x * (x - 1);
    const double s = h00 * m_s[k] + h10 * m_h * m_speed[k] + h01 * m_s[k + 1] + h11 * m_h * m_speed[k + 1];
    const double v = ref.Xd.norm();
    const double scale = m_p.amplitude_rad / m_total;  // rad/m
    ref.theta += scale * s;
    ref.thetad = scale * v;
    ref.thetadd = scale * (v > kAtRest_mps ? ref.Xd.dot(ref.Xdd) / v : ref.Xdd.norm());
    return ref;
  }
  double duration() const override { return m_path->duration(); }
  std::vector<Vec2> markers() const override { return m_path->markers(); }

 private:
  /// The grid of s(t): Simpson's error per interval is ~h^5 |s^(4)| / 2880,
  /// below 1e-12 m for the paths cddr ships at h = 0.5 ms.
  static constexpr double kMaxStep_s = 5e-4;
  /// Below this speed the path counts as at rest for thetadd, m/s.
  static constexpr double kAtRest_mps = 1e-12;
  double speed(double t) const { return m_path->at(t).Xd.norm(); }

  std::shared_ptr<const Trajectory> m_path;
  OrientationParams m_p;
  double m_h = 0, m_total = 0;
  std::vector<double> m_s, m_speed;  ///< s(t_k), m; |Xd_R(t_k)|, m/s
};

}  // namespace

std::unique_ptr<Trajectory> withOrientation(std::shared_ptr<const Trajectory> path, const OrientationParams& params) {
  return std::make_unique<Oriented>(std::move(path), params);
}

}  // namespace cddr
