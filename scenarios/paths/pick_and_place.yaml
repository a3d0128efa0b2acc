# Pick and place on a vertical 4-cable robot: up from the pick point, across,
# down to the place point, stopping at each waypoint (minimum-jerk quintic
# segments timed from the speed and acceleration limits).
description: "pick and place between 4 waypoints, vertical 4-cable robot with gravity"
robot:
  cables: 4
  side: 1.0
  mass: 1.0
  gravity: [0, -9.81]
  pulley: {radius: 0.05, inertia: 0.0008, damping: 0.01}
trajectory:
  type: waypoints
  points: [[-0.25, -0.2], [-0.25, 0.1], [0.25, 0.1], [0.25, -0.2]]
  interpolation: quintic_stop
  max_speed: 0.6
  max_acceleration: 4.0
# Dynamic allocation pays the pulleys' inertia, so the cables carry at least
# min_tension throughout. With the paper's static allocation (tau = r T) the
# lower-right cable goes slack for 1.2 s while the end effector moves
# towards its anchor faster than the pulley winds in (README, known limits).
controller: {kp: 2000, kd: 10, feedforward: true, allocation: dynamic}
allocator: {method: exact, min_tension: 1.0}
simulation: {model: simbody, duration: 4.0}
output: {sample_hz: 500}
