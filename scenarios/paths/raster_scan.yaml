# A raster scan of a 0.5 m x 0.4 m field with jerk-limited (S-curve) moves,
# stopping at every corner, on the horizontal 4-cable robot.
description: "raster scan with lines under speed, acceleration and jerk limits"
robot:
  cables: 4
  side: 1.0
  mass: 1.0
  pulley: {radius: 0.05, inertia: 0.0008, damping: 0.01}
trajectory:
  type: lines
  points: [[-0.25, -0.2], [0.25, -0.2], [0.25, -0.1], [-0.25, -0.1], [-0.25, 0.0], [0.25, 0.0],
           [0.25, 0.1], [-0.25, 0.1], [-0.25, 0.2], [0.25, 0.2]]
  speed_profile: s_curve
  max_speed: 0.5
  max_acceleration: 4.0
  max_jerk: 80.0
controller: {kp: 2000, kd: 10, feedforward: true}
allocator: {method: exact, min_tension: 1.0}
simulation: {model: simbody, duration: 8.0}
output: {sample_hz: 500}
