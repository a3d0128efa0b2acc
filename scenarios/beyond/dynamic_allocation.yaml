# Paper's 3-cable circle with dynamics-aware allocation: T for the commanded
# acceleration, tau = r T + J betadd_cmd + C betad. Compare: ../paper/three_cable_feedforward.yaml
description: "dynamics-aware tension allocation, no slack"
robot:
  cables: 3
  side: 1.0
  mass: 1.0
  gravity: [0, 0]
  pulley: {radius: 0.05, inertia: 0.0008, damping: 0.01}
  cable: {model: rigid}
trajectory: {type: circle, center: [0, 0], radius: 0.2165, period: 1.0, profile: bang_bang}
controller: {kp: 2000, kd: 10, feedforward: true, virtual_input: force, rate_hz: 0, allocation: dynamic}
allocator: {method: exact, min_tension: 1.0, max_tension: .inf}
simulation: {model: simbody, duration: 1.0, accuracy: 1.0e-7}
output: {sample_hz: 1000}
