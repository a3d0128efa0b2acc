// The Lissajous figure and the sequence of paths.hpp. Every X, Xd, Xdd is a
// closed form. Units: m, s, m/s, m/s^2, m/s^3.
#include "cddr/paths.hpp"

#include "path_helpers.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace cddr {
namespace {

using detail::fail;
using detail::finite;
using detail::formatPoint;
using detail::formatValue;
using detail::pieceAt;

// ================================================================ Lissajous
/// X(tau) = c + (A_x sin(w_x tau + phase), A_y sin(w_y tau)), w = 2 pi f, with
/// the time tau(t) ramped in over [0, r] and out over [D - r, D]:
///   tau'(t) = S(t / r),  S(s) = 10 s^3 - 15 s^4 + 6 s^5,  tau = r (5/2 s^4 - 3 s^5 + s^6),
///   tau'' = S'(s) / r = 30 (s^2 - 2 s^3 + s^4) / r   (ramp in);
///   tau = r / 2 + (t - r), tau' = 1 between;  tau(D - u) = (D - r) - tau_in(u) (ramp out).
/// Xd = X'(tau) tau', Xdd = X''(tau) tau'^2 + X'(tau) tau''.
class Lissajous final : public Trajectory {
 public:
  explicit Lissajous(const LissajousParams& p) : m_p(p) {
    if (!finite(p.center_m)) fail("lissajous: center_m = " + formatPoint(p.center_m) + " m must be finite");
    if (!finite(p.amplitude_m)) fail("lissajous: amplitude_m = " + formatPoint(p.amplitude_m) + " m must be finite");
    if (!finite(p.frequency_hz))
      fail("lissajous: frequency_hz = " + formatPoint(p.frequency_hz) + " Hz must be finite");
    if (!std::isfinite(p.phase_rad)) fail("lissajous: phase_rad = " + formatValue(p.phase_rad) + " must be finite");
    if (!(p.ramp_s >= 0) || !std::isfinite(p.ramp_s))
      fail("lissajous: ramp_s = " + formatValue(p.ramp_s) + " s must be >= 0 and finite");
    if (!(p.duration_s > 0) || !std::isfinite(p.duration_s) || !(p.duration_s >= 2 * p.ramp_s))
      fail("lissajous: duration_s = " + formatValue(p.duration_s) + " s must be > 0 and >= 2 ramp_s = " +
           formatValue(2 * p.ramp_s) + " s (a ramp in and a ramp out)");
  }

  Reference at(double t) const override {
    const double D = m_p.duration_s;
    double tau, taud, taudd;
    time(std::clamp(t, 0.0, D), tau, taud, taudd);
    // Held strictly outside [0, D]; at 0 and D the one-sided values, so
    // that without a ramp (steps in speed) a sequence sees the speed.
    if (!(t >= 0) || t > D) taud = taudd = 0;
    const double wx = 2 * M_PI * m_p.frequency_hz.x(), wy = 2 * M_PI * m_p.frequency_hz.y();
    const double ax = m_p.amplitude_m.x(), ay = m_p.amplitude_m.y();
    const double px = wx * tau + m_p.phase_rad, py = wy * tau;
    const Vec2 X(ax * std::sin(px), ay * std::sin(py));
    const Vec2 dX(ax * wx * std::cos(px), ay * wy * std::cos(py));  // dX/dtau
    const Vec2 ddX = -Vec2(wx * wx * X.x(), wy * wy * X.y());       // d2X/dtau2
    Reference r;
    r.X = m_p.center_m + X;
    r.Xd = dX * taud;
    r.Xdd = ddX * (taud * taud) + dX * taudd;
    return r;
  }
  double duration() const override { return m_p.duration_s; }

 private:
  void ramp(double t, double& tau, double& taud, double& taudd) const {  // 0 <= t <= r
    const double r = m_p.ramp_s, s = t / r, s2 = s * s;
    tau = r * s2 * s2 * (2.5 - 3 * s + s2);
    taud = s2 * s * (10 - 15 * s + 6 * s2);
    taudd = 30 * s2 * (1 - 2 * s + s2) / r;
  }
  void time(double t, double& tau, double& taud, double& taudd) const {
    const double r = m_p.ramp_s, D = m_p.duration_s;
    if (r > 0 && t < r) return ramp(t, tau, taud, taudd);
    if (r > 0 && t > D - r) {
      ramp(D - t, tau, taud, taudd);
      tau = (D - r) - tau;
      taudd = -taudd;
      return;
    }
    tau = t - r / 2;
    taud = 1;
    taudd = 0;
  }

  LissajousParams m_p;
};

// ================================================================ sequences
class Sequence final : public Trajectory {
 public:
  explicit Sequence(std::vector<std::shared_ptr<const Trajectory>> pieces) : m_pieces(std::move(pieces)) {
    if (m_pieces.empty()) fail("sequence: pieces is empty, needs at least 1");
    double t = 0;
    for (std::size_t k = 0; k < m_pieces.size(); ++k) {
      if (!m_pieces[k]) fail("sequence: pieces[" + std::to_string(k) + "] is null");
      const double T = m_pieces[k]->duration();
      if (!(T >= 0) || !std::isfinite(T))
        fail("sequence: piece " + std::to_string(k + 1) + " has duration " + formatValue(T) +
             " s, must be >= 0 and finite");
      if (k > 0) {
        // Both the values at the join and the one-sided limits beside it
        // (a piece may report a special value at its very end: a constant-
        // speed circle reports v = 0 at t = 0 and moves at once after).
        const Trajectory& before = *m_pieces[k - 1];
        const Trajectory& after = *m_pieces[k];
        const Reference end = before.at(before.duration()), start = after.at(0);
        const Reference endLimit = oneSided(before, before.duration(), -1), startLimit = oneSided(after, 0.0, +1);
        const std::string join = "sequence: join " + std::to_string(k) + " (piece " + std::to_string(k) +
                                 " -> piece " + std::to_string(k + 1) + "): ";
        for (const auto& [s, e] : {std::pair{start, end}, std::pair{startLimit, endLimit}}) {
          if ((s.X - e.X).norm() > 1e-9)
            fail(join + "piece " + std::to_string(k + 1) + " starts at X = " + formatPoint(s.X) + " m but piece " +
                 std::to_string(k) + " ends at X = " + formatPoint(e.X) + " m, " + formatValue((s.X - e.X).norm()) +
                 " m apart (to 1e-9 m)");
          if ((s.Xd - e.Xd).norm() > 1e-9)
            fail(join + "piece " + std::to_string(k + 1) + " starts with Xd = " + formatPoint(s.Xd) +
                 " m/s but piece " + std::to_string(k) + " ends with Xd = " + formatPoint(e.Xd) + " m/s, " +
                 formatValue((s.Xd - e.Xd).norm()) + " m/s apart (to 1e-9 m/s)");
        }
      }
      m_start.push_back(t);
      t += T;
    }
    m_duration = t;
  }

  Reference at(double t) const override {
    if (!(t > 0)) return m_pieces.front()->at(t);
    if (t >= m_duration) return m_pieces.back()->at(t - m_start.back());
    const std::size_t k = pieceAt(m_start, t);
    return m_pieces[k]->at(t - m_start[k]);
  }
  double duration() const override { return m_duration; }
  std::vector<Vec2> markers() const override {
    std::vector<Vec2> all;
    for (const auto& piece : m_pieces) {
      const std::vector<Vec2> m = piece->markers();
      all.insert(all.end(), m.begin(), m.end());
    }
    return all;
  }

 private:
  /// The limit of X and Xd at t from one side (`side` +1: from after t,
  /// -1: from before), extrapolated to first order from dt = 1e-6 s away
  /// (a quarter of the piece when shorter): the error is of order
  /// Xdd dt^2 / 2 in X (5e-10 m at 1e3 m/s^2) and jerk dt^2 / 2 in Xd.
  static Reference oneSided(const Trajectory& piece, double t, int side) {
    const double T = piece.duration();
    const double dt = std::min(1e-6, T / 4);
    if (!(dt > 0)) return piece.at(t);
    Reference r = piece.at(t + side * dt);
    r.X -= side * dt * r.Xd;
    r.Xd -= side * dt * r.Xdd;
    return r;
  }

  std::vector<std::shared_ptr<const Trajectory>> m_pieces;
  std::vector<double> m_start;
  double m_duration = 0;
};


}  // namespace

std::unique_ptr<Trajectory> makeLissajous(const LissajousParams& params) {
  return std::make_unique<Lissajous>(params);
}

std::unique_ptr<Trajectory> makeSequence(std::vector<std::shared_ptr<const Trajectory>> pieces) {
  return std::make_unique<Sequence>(std::move(pieces));
}


}  // namespace cddr
