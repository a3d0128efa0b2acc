# Beyond the rigid-cable stress sweep's ranges: 4 and 8 cables, rigid and
# elastic cables, motor torque limits, encoder quantisation, lighter and
# heavier robots, softer and stiffer gains, faster circles; each case on
# both methods (the event-driven integrator, `auto`, and `time_stepping`).
# Vertical, static allocation, exact allocator with t_min = 1 N, 1 kHz
# control. Every case must complete with min_tension_N >= -1e-9 (README,
# "The slack model"; tests/test_stress_sweep.cpp runs it with fewer samples).
name: stress_beyond
description: "beyond the stress ranges: 8 cables, elastic cables, torque limits, encoder quantisation, both methods"
base: ../paper/three_cable_feedforward.yaml
set: {allocator.method: exact, allocator.min_tension: 1.0, controller.allocation: static,
      controller.rate_hz: 1000, robot.gravity: [0, -9.81], simulation.duration: 2.0, output.sample_hz: 250}
axes:
  grid:
    simulation.integrator: [auto, time_stepping]
    robot.cables: [4, 8]
    robot.cable.model: [rigid, elastic]
    controller.tau_max: [.inf, 2.5]
    controller.encoder_counts: [0, 4096]
  random:
    samples: 4
    seed: 27
    robot.mass: {uniform: [0.2, 8]}
    robot.pulley.radius: {uniform: [0.015, 0.1]}
    robot.pulley.inertia: {uniform: [0.0001, 0.008]}
    robot.pulley.damping: {uniform: [0.0005, 0.1]}
    controller.kp: {uniform: [200, 15000]}
    controller.kd: {uniform: [2, 150]}
    trajectory.radius: {uniform: [0.05, 0.25]}
    trajectory.period: {uniform: [0.25, 3]}
plots: [min_tension_N, slack_events, peak_error_m]
