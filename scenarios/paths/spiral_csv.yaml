# A path from a file: spiral.csv holds t, x, y samples at 20 Hz (two turns
# of a spiral from r = 0.05 m to 0.2 m in 4 s); the reference is the C2
# cubic spline through them, its derivatives the spline's.
description: "a CSV path (t, x, y at 20 Hz) through a cubic spline"
robot:
  cables: 4
  side: 1.0
  mass: 1.0
  pulley: {radius: 0.05, inertia: 0.0008, damping: 0.01}
trajectory: {type: file, file: spiral.csv}
controller: {kp: 2000, kd: 10, feedforward: true}
allocator: {method: exact, min_tension: 1.0}
simulation: {model: simbody, duration: 4.5}
output: {sample_hz: 500}
