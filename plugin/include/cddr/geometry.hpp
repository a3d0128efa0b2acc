// Plane geometry of the anchors, shared by the robot model and the scenario
// loader: the regular polygon, the convexity test, the inside distance.
// Depends on Eigen only.
#pragma once

#include <Eigen/Core>

#include <vector>

namespace cddr {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;
using VecN = Eigen::VectorXd;
using Mat2N = Eigen::Matrix<double, 2, Eigen::Dynamic>;  ///< 2 x n
using MatN2 = Eigen::Matrix<double, Eigen::Dynamic, 2>;  ///< n x 2

/// Signed distance of X from the edge lines of the convex polygon A (vertices
/// counter-clockwise), m: the smallest of the signed distances to the edge
/// lines, > 0 inside. Outside it is minus the largest distance beyond an edge
/// line, which is at most the distance to the polygon (equal beside an edge,
/// smaller beyond a vertex).
/// `nearest_edge` (optional) receives the edge of that distance, 0-based: the
/// edge from vertex i to vertex i + 1.
double insideDistance(const std::vector<Vec2>& polygon_ccw, const Vec2& X, int* nearest_edge = nullptr);

/// Regular polygon of side L (m), centroid at the origin, vertices
/// counter-clockwise from the lower left, first edge horizontal: vertex k
/// (0-based) at angle -pi/2 - pi/n + 2 pi k / n on the circumradius
/// L / (2 sin(pi / n)); coordinates within 1e-14 R of zero are zero (the
/// round-off of cos and sin at +-90 degrees). Throws std::invalid_argument
/// for n < 3 or a side that is not > 0.
std::vector<Vec2> regularPolygonAnchors(int n, double side_m);

/// Whether a list of anchors is a convex polygon listed counter-clockwise,
/// and if not, the first thing wrong with it. Three consecutive collinear
/// vertices are allowed (a pulley in the middle of a side). Lengths within
/// 1e-12 of the longest edge, and turns within 1e-12 of the edges' lengths,
/// count as zero.
struct PolygonCheck {
  enum class Problem {
    None,
    Coincident,        ///< vertex `vertex` coincides with vertex `other` (the one before it)
    Collinear,         ///< every vertex on one line: no area
    Clockwise,         ///< a convex polygon, listed clockwise
    NotConvex,         ///< the boundary turns clockwise at vertex `vertex`
    SelfIntersecting,  ///< it winds `windings` times around
  };
  Problem problem = Problem::None;
  int vertex = -1, other = -1;     ///< 0-based
  bool clockwise_overall = false;  ///< NotConvex: the signed area is negative
  int windings = 1;                ///< SelfIntersecting
  bool ok() const { return problem == Problem::None; }
};
PolygonCheck checkConvexPolygon(const std::vector<Vec2>& vertices);

}  // namespace cddr
