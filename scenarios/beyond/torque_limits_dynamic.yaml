# The torque limits of torque_limits.yaml, 0.05..1.8 N m, with dynamic
# allocation: the limits are constraints of the allocation, and where they
# cannot deliver the commanded acceleration the closest one is delivered, so
# the cables stay taut (no slack) while the motors saturate.
description: "motor torque limits 0.05..1.8 N m, dynamic allocation"
robot:
  cables: 3
  side: 1.0
  mass: 1.0
  gravity: [0, 0]
  pulley: {radius: 0.05, inertia: 0.0008, damping: 0.01}
  cable: {model: rigid}
trajectory: {type: circle, center: [0, 0], radius: 0.2165, period: 1.0, profile: bang_bang}
controller: {kp: 2000, kd: 10, feedforward: true, virtual_input: force, rate_hz: 0, tau_min: 0.05, tau_max: 1.8, allocation: dynamic}
allocator: {method: exact, min_tension: 1.0, max_tension: .inf}
simulation: {model: simbody, duration: 1.0, accuracy: 1.0e-7}
output: {sample_hz: 1000}
