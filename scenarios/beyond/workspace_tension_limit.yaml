# Wrench-feasible workspace of the paper's triangle when cable tensions are
# limited to [1, 40] N: `build/cddr workspace scenarios/beyond/workspace_tension_limit.yaml`
# maps where 10 N in 8 directions can be produced (69 % of the triangle).
# Run as a scenario it is the paper's feedforward circle with that limit.
description: "paper triangle with max_tension 40 N (workspace map)"
robot: {cables: 3, side: 1.0, mass: 1.0, gravity: [0, 0],
        pulley: {radius: 0.05, inertia: 0.0008, damping: 0.01}, cable: {model: rigid}}
trajectory: {type: circle, center: [0, 0], radius: 0.2165, period: 1.0, profile: bang_bang}
controller: {kp: 2000, kd: 10, feedforward: true, virtual_input: force, rate_hz: 0}
allocator: {method: exact, min_tension: 1.0, max_tension: 40.0}
simulation: {model: simbody, duration: 1.0, accuracy: 1.0e-7}
output: {sample_hz: 1000}
