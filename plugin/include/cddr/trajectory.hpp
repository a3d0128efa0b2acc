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

}  // namespace cddr
