# Robustness of the paper's 3-cable case to model error: 200 robots whose
# end-effector mass and pulley inertia are each drawn within +-20 % of the
# paper's (m = 1 kg, J = 0.0008 kg m^2), each run with feedforward on and
# off. The controller's model is the scenario's, so the draw changes the
# plant and the model together: the spread is what the nominal gains give
# over a family of robots. Histograms and CDFs of the peak error and of the
# minimum tension, one series per feedforward setting (the same 200 robots
# in both: sample s draws the same values in every grid case).
name: monte_carlo_mass_inertia
description: "200 robots, mass and pulley inertia +-20 %, feedforward on and off"
base: ../paper/three_cable_feedforward.yaml
set: {allocator.method: exact}   # the paper's Ipopt tensions (to 1e-6 N), in 0.5-0.7 of the time
axes:
  grid:
    controller.feedforward: [true, false]
  random:
    samples: 200
    seed: 1
    robot.mass: {relative: 20}
    robot.pulley.inertia: {relative: 20}
plots: [peak_error_m, min_tension_N, slack_time_s]
