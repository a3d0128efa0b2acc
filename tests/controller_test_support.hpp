// Shared by the test_controller sources.
//
// The controller beyond the paper: dynamic (slack-free) tension allocation,
// computed torque, motor torque limits, encoder quantisation and noise.
// Every run is the paper's 3-cable case (Sec. 5): L_B = 1 m, m = 1 kg,
// J = 0.0008 kg m^2, c = 0.01 N m s, r = 0.05 m, K_P = 2000, K_D = 10, the
// bang-bang circle of radius 0.2165 m in 1 s, T_min = 1 N.
#pragma once

#include "cddr/controller.hpp"
#include "cddr/reduced_plant.hpp"
#include "cddr/simbody_plant.hpp"

#include "../plugin/src/dense_qp.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>


namespace cddr::controller_test {


inline std::shared_ptr<const Robot> triangle(Vec2 external = Vec2::Zero()) {
  RobotParams p;
  p.anchors_m = regularPolygonAnchors(3, 1.0);
  p.pulleys.assign(3, Pulley{0.05, 0.0008, 0.01});
  p.external_force_N = external;
  return std::make_shared<const Robot>(p);
}

inline std::shared_ptr<const CartesianController> paperController(ControllerParams cp = {},
                                                           std::shared_ptr<const Robot> robot = triangle()) {
  return std::make_shared<CartesianController>(robot, makeCircle(CircleParams{}),
                                               makeExactAllocator(TensionLimits{1.0, 1e9}), cp);
}

struct Metrics {
  double peak_error_m = 0, rms_error_m = 0;
  double min_tension_N = 1e300;      ///< the plant's tensions (eq. 4 or Simbody multipliers)
  double min_cmd_tension_N = 1e300;  ///< the allocator's T
  double max_cmd_tension_N = -1e300;
  double max_abs_tau_Nm = 0, min_tau_Nm = 1e300, max_tau_Nm = -1e300;
  int saturated_samples = 0;
  int limited_samples = 0;           ///< dynamic: acceleration cut back to what the limits allow
  int not_optimal_samples = 0;       ///< allocation status other than Optimal
  int slack_events = 0;
  bool completed = false;
};

inline Metrics run(const Plant& plant, double sample_hz = 1000) {
  SimulationOptions opt;
  opt.sample_hz = sample_hz;
  opt.accuracy = 1e-9;
  const SimulationResult r = plant.simulate(opt);
  Metrics m;
  m.completed = r.completed;
  double sum2 = 0;
  for (const PlantSample& s : r.samples) {
    const double e = (s.ref.X - s.X).norm();  // true error: X_R at the sample's own time
    m.peak_error_m = std::max(m.peak_error_m, e);
    sum2 += e * e;
    m.min_tension_N = std::min(m.min_tension_N, s.tension_N.minCoeff());
    m.min_cmd_tension_N = std::min(m.min_cmd_tension_N, s.control.tension_cmd_N.minCoeff());
    m.max_cmd_tension_N = std::max(m.max_cmd_tension_N, s.control.tension_cmd_N.maxCoeff());
    m.max_abs_tau_Nm = std::max(m.max_abs_tau_Nm, s.control.tau_Nm.cwiseAbs().maxCoeff());
    m.min_tau_Nm = std::min(m.min_tau_Nm, s.control.tau_Nm.minCoeff());
    m.max_tau_Nm = std::max(m.max_tau_Nm, s.control.tau_Nm.maxCoeff());
    if (s.control.saturated) ++m.saturated_samples;
    if (s.control.acceleration_shortfall_mps2 > 0) ++m.limited_samples;
    if (s.control.status != AllocationStatus::Optimal) ++m.not_optimal_samples;
  }
  m.rms_error_m = std::sqrt(sum2 / std::max<size_t>(1, r.samples.size()));
  for (const CableEvent& ev : r.events)
    if (ev.kind == CableEventKind::Slack) ++m.slack_events;
  return m;
}

inline void print(const char* label, const Metrics& m) {
  std::printf("[ metrics  ] %-34s peak %.6f m  rms %.6f m  min T %.4f N  min T_cmd %.4f N  tau [%.4f, %.4f] N m  "
              "saturated %d  limited %d  not optimal %d  slack events %d\n",
              label, m.peak_error_m, m.rms_error_m, m.min_tension_N, m.min_cmd_tension_N, m.min_tau_Nm,
              m.max_tau_Nm, m.saturated_samples, m.limited_samples, m.not_optimal_samples, m.slack_events);
}

inline ControllerParams dynamicParams() {
  ControllerParams cp;
  cp.allocation = Allocation::Dynamic;
  return cp;
}


}  // namespace cddr::controller_test
