#include "cddr/geometry.hpp"

#include "format.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cddr {
namespace {

// z component of (b - a) x (c - a): > 0 when a, b, c turn counter-clockwise.
double cross(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

}  // namespace

std::vector<Vec2> regularPolygonAnchors(int n, double side_m) {
  if (n < 3) throw std::invalid_argument("robot: a regular polygon needs n >= 3 vertices, got " + std::to_string(n));
  if (!(side_m > 0) || !std::isfinite(side_m))
    throw std::invalid_argument("robot: side = " + detail::formatValue(side_m) + " m must be > 0");
  const double R = side_m / (2.0 * std::sin(M_PI / n));  // circumradius, m
  std::vector<Vec2> anchors;
  for (int k = 0; k < n; ++k) {
    const double angle = -M_PI / 2 - M_PI / n + 2 * M_PI * k / n;
    Vec2 a(R * std::cos(angle), R * std::sin(angle));
    for (int c = 0; c < 2; ++c)
      if (std::fabs(a[c]) < 1e-14 * R) a[c] = 0.0;  // round-off of cos/sin at +-90 deg etc.
    anchors.push_back(a);
  }
  return anchors;
}

PolygonCheck checkConvexPolygon(const std::vector<Vec2>& A) {
  PolygonCheck r;
  const int n = static_cast<int>(A.size());
  double scale = 0;  // the longest edge, m
  for (int i = 0; i < n; ++i) scale = std::max(scale, (A[(i + 1) % n] - A[i]).norm());
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    if ((A[j] - A[i]).norm() <= 1e-12 * scale) {
      r.problem = PolygonCheck::Problem::Coincident;
      r.vertex = j;
      r.other = i;
      return r;
    }
  }
  auto cross2 = [](const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); };
  double area2 = 0;  // twice the signed area
  for (int i = 0; i < n; ++i) area2 += cross2(A[i], A[(i + 1) % n]);
  int far = 0;
  for (int i = 0; i < n; ++i)
    if ((A[i] - A[0]).norm() > (A[far] - A[0]).norm()) far = i;
  bool collinear = true;
  for (int i = 0; i < n; ++i)
    if (std::fabs(cross2(A[far] - A[0], A[i] - A[0])) > 1e-12 * scale * scale) collinear = false;
  if (collinear) {
    r.problem = PolygonCheck::Problem::Collinear;
    return r;
  }
  // The turn at vertex j between the edges (i -> j) and (j -> k).
  double turning = 0;
  std::vector<int> clockwiseTurns;
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n, k = (i + 2) % n;
    const Vec2 e1 = A[j] - A[i], e2 = A[k] - A[j];
    const double c = cross2(e1, e2);
    if (c < -1e-12 * e1.norm() * e2.norm()) clockwiseTurns.push_back(j);
    turning += std::atan2(c, e1.dot(e2));
  }
  if (area2 < 0 && static_cast<int>(clockwiseTurns.size()) == n) {
    r.problem = PolygonCheck::Problem::Clockwise;
    return r;
  }
  if (!clockwiseTurns.empty()) {
    r.problem = PolygonCheck::Problem::NotConvex;
    r.vertex = clockwiseTurns.front();
    r.clockwise_overall = area2 < 0;
    return r;
  }
  if (turning > 2 * M_PI + 1e-6) {
    r.problem = PolygonCheck::Problem::SelfIntersecting;
    r.windings = static_cast<int>(std::lround(turning / (2 * M_PI)));
  }
  return r;
}

double insideDistance(const std::vector<Vec2>& A, const Vec2& X, int* nearest_edge) {
  const size_t n = A.size();
  double nearest = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < n; ++i) {
    const Vec2& a = A[i];
    const Vec2& b = A[(i + 1) % n];
    const double d = cross(a, b, X) / (b - a).norm();  // > 0 inside (CCW)
    if (d < nearest) {
      nearest = d;
      if (nearest_edge) *nearest_edge = static_cast<int>(i);
    }
  }
  return nearest;
}

}  // namespace cddr
