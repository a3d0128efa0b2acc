# Trajectories chained: a jerk-limited line out, a 0.5 s dwell, and a
# minimum-jerk return through a waypoint, one after another (each piece
# starts where the one before ended, with its velocity; checked).
description: "a sequence: line, hold, waypoints"
robot:
  cables: 4
  side: 1.0
  mass: 1.0
  pulley: {radius: 0.05, inertia: 0.0008, damping: 0.01}
trajectory:
  type: sequence
  segments:
    - {type: lines, points: [[0, 0], [0.2, 0]], speed_profile: s_curve, max_speed: 0.4, max_acceleration: 3,
       max_jerk: 60}
    - {type: hold, center: [0.2, 0], duration: 0.5}
    - {type: waypoints, points: [[0.2, 0], [0.1, 0.15], [0, 0]], interpolation: quintic_stop, max_speed: 0.4,
       max_acceleration: 3}
controller: {kp: 2000, kd: 10, feedforward: true}
allocator: {method: exact, min_tension: 1.0}
simulation: {model: simbody, duration: 3.5}
output: {sample_hz: 500}
