# A G-code drawing: the outline of a D (letter_d.gcode: lines and a
# clockwise arc) on the horizontal 4-cable robot, jerk-limited, stopping at
# every corner.
description: "G-code drawing: the outline of a D with lines and an arc"
robot:
  cables: 4
  side: 1.0
  mass: 1.0
  pulley: {radius: 0.05, inertia: 0.0008, damping: 0.01}
trajectory:
  type: gcode
  file: letter_d.gcode
  center: [0, 0]
  speed_profile: s_curve
  max_speed: 0.3
  max_acceleration: 3.0
  max_jerk: 60.0
controller: {kp: 2000, kd: 10, feedforward: true}
allocator: {method: exact, min_tension: 1.0}
simulation: {model: simbody, duration: 7.0}
output: {sample_hz: 500}
