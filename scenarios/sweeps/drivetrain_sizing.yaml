# Drivetrain sizing for the paper's 3-cable task (the 0.2165 m circle in 1 s):
# pulley (drum) radius against frame size. A smaller drum needs less motor
# torque for the same tension but spins faster; a larger frame moves the
# anchors away from the circle, which changes the tensions the allocator
# needs. The plots show the torque extremes and the tracking error over
# both axes.
name: drivetrain_sizing
description: "pulley radius x frame side on the paper's 3-cable task"
base: ../paper/three_cable_feedforward.yaml
axes:
  grid:
    robot.pulley.radius: [0.02, 0.035, 0.05, 0.075, 0.1]
    robot.side: [1.0, 1.25, 1.5, 2.0]
plots: [max_torque_Nm, min_torque_Nm, max_tension_N, peak_error_m]
scatter: [[peak_error_m, max_torque_Nm], [peak_error_m, max_tension_N]]
