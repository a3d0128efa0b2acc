# Deliberately too fast: a 0.6 m line at up to 40 m/s^2 with the tensions
# capped at 25 N. The pre-flight check flags the acceleration phases (the
# cables cannot give m a there); the run goes on so that the failure can be
# seen (`cddr run --strict-preflight` refuses it).
description: "a line too fast for the 25 N tension cap: the pre-flight check fails"
robot:
  cables: 4
  side: 1.0
  mass: 1.0
  pulley: {radius: 0.05, inertia: 0.0008, damping: 0.01}
trajectory:
  type: lines
  points: [[-0.3, 0.0], [0.3, 0.0]]
  speed_profile: s_curve
  max_speed: 1.5
  max_acceleration: 40.0
  max_jerk: 4000.0
controller: {kp: 2000, kd: 10, feedforward: true}
allocator: {method: exact, min_tension: 1.0, max_tension: 25.0}
simulation: {model: simbody, duration: 1.0}
output: {sample_hz: 1000}
