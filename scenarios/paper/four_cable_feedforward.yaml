# 4-cable CDDR with feedforward (Fig. 11), gains on a Cartesian force in N
# Williams, "Planar CDDRs, Part II", Sec. 5: m = 1 kg, J = 0.0008 kg m^2,
# c = 0.01 N m s, r = 0.05 m, K_P = 2000, K_D = 10, min tension 1 N.
name: four_cable_feedforward
description: "4-cable CDDR with feedforward (Fig. 11), gains on a Cartesian force in N"
robot:
  cables: 4
  side: 0.6580
  mass: 1.0
  gravity: [0, 0]
  pulley: {radius: 0.05, inertia: 0.0008, damping: 0.01}
  cable: {model: rigid}
trajectory: {type: circle, center: [0, 0], radius: 0.2165, period: 1.0, profile: bang_bang}
controller: {kp: 2000, kd: 10, feedforward: true, virtual_input: force, rate_hz: 0}
allocator: {method: ipopt, min_tension: 1.0, max_tension: .inf}
simulation: {model: simbody, duration: 1.0, accuracy: 1.0e-6}
output: {sample_hz: 1000}
