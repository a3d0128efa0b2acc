// Reference trajectories X_R(t) with their first two derivatives (the
// feedforward of eq. 14 needs Xdd_R).
#pragma once

#include "cddr/robot.hpp"

#include <memory>
#include <string>
#include <vector>

namespace cddr {

struct Reference {
  Vec2 X = Vec2::Zero();    ///< X_R, m
  Vec2 Xd = Vec2::Zero();   ///< dX_R/dt, m/s
  Vec2 Xdd = Vec2::Zero();  ///< d2X_R/dt2, m/s^2
  // A platform's orientation reference theta_R(t) (zero for the point mass).
  double theta = 0;         ///< theta_R, rad
  double thetad = 0;        ///< rad/s
  double thetadd = 0;       ///< rad/s^2
};

class Trajectory {
 public:
  virtual ~Trajectory() = default;
  /// Valid for every t; before 0 and after duration() the end points are held.
  virtual Reference at(double t_s) const = 0;
  virtual double duration() const = 0;  ///< s
  /// Points that plots and videos mark on the path (waypoints, corners), m.
  virtual std::vector<Vec2> markers() const { return {}; }
};

/// How the polar angle phi(t) of a circle goes from phi0 to phi0 + 2 pi k.
enum class CircleProfile {
  BangBang,  ///< the paper's: constant angular acceleration alpha for the first
             ///< half, -alpha for the second; starts and ends at rest
             ///< (alpha = 4 Phi / T^2 over the whole motion, Phi = 2 pi k and
             ///< T = k period: the paper's 8 pi rad/s^2 for k = 1, period 1 s)
  Smooth,    ///< quintic s(t) = 10 t^3 - 15 t^4 + 6 t^5: zero speed and
             ///< acceleration at both ends (no acceleration jumps)
  Constant   ///< constant angular speed 2 pi / period (jumps in speed at the ends)
};

struct CircleParams {
  Vec2 center_m = Vec2::Zero();
  double radius_m = 0.2165;
  double period_s = 1.0;        ///< time for one revolution, s; the motion takes
                                ///< period_s * revolutions (its profile spans all of it)
  double revolutions = 1.0;
  double start_angle_rad = 0.0; ///< phi(0), measured from +x, counter-clockwise
  CircleProfile profile = CircleProfile::BangBang;
};

/// X_R = c + R (cos phi, sin phi) (paper, Sec. 5).
std::unique_ptr<Trajectory> makeCircle(const CircleParams& params);
/// X_R = point for the whole duration.
std::unique_ptr<Trajectory> makeHold(const Vec2& point_m, double duration_s);

/// How a platform's orientation reference theta_R(t) goes beside its path.
enum class OrientationProfile {
  Constant,    ///< theta_R = theta0
  FollowPath   ///< theta_R = theta0 + amplitude s(t) / s_total: theta turns by
               ///< `amplitude` over the motion, in step with the path's arc
               ///< length s(t) (so it starts and stops with the path, whatever
               ///< the path's speed profile)
};

struct OrientationParams {
  double theta0_rad = 0.0;
  double amplitude_rad = 0.0;   ///< FollowPath: the turn over the whole path, rad
  OrientationProfile profile = OrientationProfile::Constant;
};

/// `path` with an orientation reference: X_R and its derivatives are the
/// path's; theta_R, thetad_R = amplitude |Xd_R| / s_total and thetadd_R =
/// amplitude (Xd_R . Xdd_R) / (|Xd_R| s_total) (|Xdd_R| / s_total where the
/// path is at rest: the one-sided limit as it starts) are added. s(t) is
/// integrated once, at construction, by Simpson's rule on a grid of at most
/// 0.5 ms (interpolated between its nodes by cubic Hermite with the exact
/// |Xd_R|). A path that does not move (s_total = 0) keeps theta0. Throws
/// std::invalid_argument on a non-finite angle.
std::unique_ptr<Trajectory> withOrientation(std::shared_ptr<const Trajectory> path, const OrientationParams& params);

}  // namespace cddr
