// Shared by the test_simbody_components sources: the pendulum bob's
// numbers and statics, and an integration as TimeStepper does it.
#pragma once

#include "cddr/simbody/cable_set.hpp"
#include "cddr/simbody/pulleys.hpp"
#include "cddr/pulley_exit.hpp"
#include <gtest/gtest.h>
#include <Simbody.h>
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <iomanip>
#include <optional>
#include <sstream>
#include <string>

namespace simbody_components_test {

inline constexpr double kMass = 0.3, kRod = 0.5, kTheta = 0.4, kG = 9.81;  // kg, m, rad, m/s^2
inline constexpr double kRadius = 0.05;                                      // m
const SimTK::Vec3 kAnchor(1.0, 0.3, 0);

inline SimTK::Vec3 bobPosition() { return SimTK::Vec3(kRod * std::sin(kTheta), -kRod * std::cos(kTheta), 0); }

inline double staticTension() {
  const SimTK::Vec3 p = bobPosition();
  const SimTK::Vec3 towardAnchor = (kAnchor - p) / (kAnchor - p).norm();
  return kMass * kG * p[0] / SimTK::cross(p, towardAnchor)[2];
}

/// Integrates `state` to t_s (triggered cable events handled as TimeStepper
/// does): Runge-Kutta-Merson, accuracy 1e-9, constraint tolerance 1e-12.
inline void integrate(SimTK::MultibodySystem& system, SimTK::State& state, double t_s) {
  SimTK::RungeKuttaMersonIntegrator integ(system);
  integ.setAccuracy(1e-9);
  integ.setConstraintTolerance(1e-12);
  SimTK::TimeStepper stepper(system, integ);
  stepper.initialize(state);
  stepper.stepTo(t_s);
  state = integ.getState();
  system.realize(state, SimTK::Stage::Acceleration);
}

}  // namespace simbody_components_test
