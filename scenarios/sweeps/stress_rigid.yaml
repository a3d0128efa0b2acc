# The rigid-cable stress sweep: seeded random robots that slacken their
# cables again and again, each run on both methods for rigid cables (the
# event-driven integrator, `auto`, and `time_stepping`). Held fixed: the
# Simbody plant with rigid cables, the static allocation, the exact
# allocator with t_min = 1 N. Varied: 3, 4 or 6 cables; continuous, 1 kHz
# and 250 Hz control; bang-bang and smooth circles; vertical (gravity) and
# horizontal; mass 0.5-5 kg, pulley radius 0.02-0.08 m, inertia 0.2-4 g m^2,
# damping 0.001-0.05 N m s; K_P 500-8000, K_D 5-100; circles of 0.05-0.2 m
# radius over 0.4-3 s. Every case must complete with min_tension_N >= -1e-9
# (README, "The slack model"; tests/test_stress_sweep.cpp runs it with
# fewer samples).
name: stress_rigid
description: "random slack-heavy robots on both rigid-cable methods: every case completes, no negative tension"
base: ../paper/three_cable_feedforward.yaml
set: {allocator.method: exact, allocator.min_tension: 1.0, controller.allocation: static,
      simulation.duration: 3.0, output.sample_hz: 250}
axes:
  grid:
    simulation.integrator: [auto, time_stepping]
    robot.gravity: [[0, -9.81], [0, 0]]
    robot.cables: [3, 4, 6]
    controller.rate_hz: [0, 1000, 250]
    trajectory.profile: [bang_bang, smooth]
  random:
    samples: 14
    seed: 27
    robot.mass: {uniform: [0.5, 5]}
    robot.pulley.radius: {uniform: [0.02, 0.08]}
    robot.pulley.inertia: {uniform: [0.0002, 0.004]}
    robot.pulley.damping: {uniform: [0.001, 0.05]}
    controller.kp: {uniform: [500, 8000]}
    controller.kd: {uniform: [5, 100]}
    trajectory.radius: {uniform: [0.05, 0.2]}
    trajectory.period: {uniform: [0.4, 3]}
plots: [min_tension_N, slack_events, peak_error_m]
