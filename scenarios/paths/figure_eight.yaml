# A figure eight (Lissajous 2:1) on the paper's 3-cable robot, starting from
# rest with a smooth 0.5 s ramp of its clock.
description: "figure eight, Lissajous 2:1, the paper's 3-cable robot"
robot:
  cables: 3
  side: 1.0
  mass: 1.0
  pulley: {radius: 0.05, inertia: 0.0008, damping: 0.01}
trajectory: {type: lissajous, center: [0, 0], amplitude: [0.15, 0.1], frequency: [1.0, 0.5], phase_deg: 0,
             ramp: 0.5, duration: 4.0}
controller: {kp: 2000, kd: 10, feedforward: true}
allocator: {method: exact, min_tension: 1.0}
simulation: {model: simbody, duration: 4.0}
output: {sample_hz: 500}
