#include "cddr/trajectory.hpp"

#include <cmath>
#include <stdexcept>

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

}  // namespace cddr
