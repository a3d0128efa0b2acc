// Where a cable leaves its pulley; see cddr/pulley_exit.hpp for the geometry
// and the proofs of dL/dP = u^T and du/dt.
#include "cddr/pulley_exit.hpp"

#include "format.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cddr {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::string formatPoint(const Vec2& v) {
  return "(" + detail::formatValue(v.x()) + ", " + detail::formatValue(v.y()) + ")";
}

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

// z x v: v turned by +90 degrees.
Vec2 perp(const Vec2& v) { return Vec2(-v.y(), v.x()); }

}  // namespace

ExitGeometry exitGeometry(const CableExit& exit, const Vec2& P_m) {
  const Vec2 D = P_m - exit.centre_m;
  const double d = D.norm();
  ExitGeometry g;
  if (exit.exit == Exit::Center) {
    if (!(d > 0))
      throw std::invalid_argument("pulley exit: the cable's attachment point P = " + formatPoint(P_m) +
                                  " m is at the pulley centre C: no cable direction");
    g.E_m = exit.centre_m;
    g.l_m = d;
    g.u = D / d;
    g.phi_rad = 0.0;
    g.L_m = d;
    return g;
  }

  const double r = exit.radius_m;
  if (!(r > 0) || !std::isfinite(r))
    throw std::invalid_argument("pulley exit: drum radius r = " + detail::formatValue(r) +
                                " m must be finite and > 0");
  if (!(d > r))
    throw std::invalid_argument("pulley exit: the cable's attachment point P = " + formatPoint(P_m) +
                                " m is inside or on the drum: |P - C| = " + detail::formatValue(d) +
                                " m <= r = " + detail::formatValue(r) + " m (C = " + formatPoint(exit.centre_m) +
                                " m)");
  Vec2 w = exit.reference;
  if (w.isZero(0.0)) w = -exit.centre_m;
  if (w.isZero(0.0))
    throw std::invalid_argument(
        "pulley exit: the reference direction is zero and the drum centre is at the origin: set `reference`");

  const double sigma = exit.wrap == Wrap::Ccw ? 1.0 : -1.0;
  const double l = std::sqrt((d - r) * (d + r));  // right angle at E; (d - r)(d + r) keeps d ~ r accurate
  const double d2 = d * d;
  g.l_m = l;
  g.u = (l * D + sigma * r * perp(D)) / d2;
  g.E_m = exit.centre_m + r * (r * D - sigma * l * perp(D)) / d2;
  const double psi = std::atan2(cross(w, D), w.dot(D));  // from w to D, [-pi, pi]
  const double alpha = std::atan2(l, r);                 // acos(r / d), accurate at both ends
  g.phi_rad = 1.5 * kPi + sigma * psi - alpha;
  g.L_m = l + r * g.phi_rad;
  return g;
}

Vec2 exitDirectionRate(const ExitGeometry& g, const Vec2& Pdot_mps) {
  return (Pdot_mps - g.u * g.u.dot(Pdot_mps)) / g.l_m;
}

}  // namespace cddr
