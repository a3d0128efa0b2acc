// Rigid-platform geometry for the 3-row allocator tests and benchmarks
// (tests/test_allocator_*.cpp, tests/benchmarks/bench_allocator.cpp).
//
// Column i of the 3 x n structure matrix is (-u_i, (R b_i) x (-u_i)): the
// unit force of cable i on the platform and its moment about the platform's
// reference point X, with u_i the unit vector from anchor A_i to the
// attachment X + R b_i (b_i in the platform frame, R the rotation by theta).
// W = (Fx, Fy, M) in N, N, N m. Lengths in m, angles in rad.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cmath>
#include <vector>

namespace cddr_test {

using StructureMatrix3 = Eigen::Matrix<double, 3, Eigen::Dynamic>;

struct Platform {
  std::vector<Eigen::Vector2d> anchors;      ///< A_i on the frame, m
  std::vector<Eigen::Vector2d> attachments;  ///< b_i in the platform frame, m
};

/// The platform's structure matrix at pose (X, theta).
inline StructureMatrix3 platformStructure(const Platform& platform, const Eigen::Vector2d& X_m,
                                          double theta_rad) {
  const int n = static_cast<int>(platform.anchors.size());
  const Eigen::Rotation2Dd rotation(theta_rad);
  StructureMatrix3 S(3, n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d r = rotation * platform.attachments[i];                 // R b_i
    const Eigen::Vector2d f = -(X_m + r - platform.anchors[i]).normalized();      // -u_i
    S.col(i) << f, r.x() * f.y() - r.y() * f.x();
  }
  return S;
}

/// A point on the perimeter of the rectangle [-w/2, w/2] x [-h/2, h/2], at
/// fraction t in [0, 1) of the way round (counter-clockwise from the
/// bottom-left corner).
inline Eigen::Vector2d onRectangle(double width_m, double height_m, double t) {
  double s = t * 2 * (width_m + height_m);
  if (s < width_m) return {-width_m / 2 + s, -height_m / 2};
  s -= width_m;
  if (s < height_m) return {width_m / 2, -height_m / 2 + s};
  s -= height_m;
  if (s < width_m) return {width_m / 2 - s, height_m / 2};
  s -= width_m;
  return {-width_m / 2, height_m / 2 - s};
}

/// n cables from a 2 m x 1.5 m frame to a 0.2 m x 0.1 m platform: anchors
/// and attachments evenly round their rectangles, starting half a step
/// past the bottom-left corner (n = 4: the middle of each side; n = 8: two
/// per side).
inline Platform evenPlatform(int n) {
  Platform platform;
  for (int i = 0; i < n; ++i) {
    platform.anchors.push_back(onRectangle(2.0, 1.5, (i + 0.5) / n));
    platform.attachments.push_back(onRectangle(0.2, 0.1, (i + 0.5) / n));
  }
  return platform;
}

struct PlatformProblem {
  StructureMatrix3 S;
  Eigen::Vector3d W;  ///< N, N, N m
};

/// `poses` problems along a closed path: X round the ellipse with
/// semi-axes 0.4 m and 0.3 m, theta = 0.2 sin(2 phi) rad, and W = S T_ref
/// for tensions T_ref,i = 25 + 15 sin(phi + i) N (so every W is reachable
/// with T in [10, 40] N; the least-norm allocation differs from T_ref).
inline std::vector<PlatformProblem> platformPath(const Platform& platform, int poses) {
  const int n = static_cast<int>(platform.anchors.size());
  std::vector<PlatformProblem> problems;
  for (int k = 0; k < poses; ++k) {
    const double phi = 2 * 3.14159265358979323846 * k / poses;
    PlatformProblem p;
    p.S = platformStructure(platform, Eigen::Vector2d(0.4 * std::cos(phi), 0.3 * std::sin(phi)),
                            0.2 * std::sin(2 * phi));
    Eigen::VectorXd T_ref(n);
    for (int i = 0; i < n; ++i) T_ref[i] = 25 + 15 * std::sin(phi + i);
    p.W = p.S * T_ref;
    problems.push_back(p);
  }
  return problems;
}

}  // namespace cddr_test
