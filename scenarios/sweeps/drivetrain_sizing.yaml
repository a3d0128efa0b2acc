# Drivetrain sizing for the paper's 3-cable task (the 0.2165 m circle in 1 s):
# pulley (drum) radius against frame size. A smaller drum needs less motor
# torque for the same tension but spins faster; a larger frame moves the
# anchors away from the circle, which changes the tensions the allocator
# needs. The plots show the motor's peak and RMS torque, its peak shaft
# power and the pulley speed (summary.json's drivetrain figures, the largest
# over the three motors) against both axes and against the tracking error.
name: drivetrain_sizing
description: "pulley radius x frame side on the paper's 3-cable task"
base: ../paper/three_cable_feedforward.yaml
set: {allocator.method: exact}   # the paper's Ipopt tensions (to 1e-6 N), in 0.5-0.7 of the time
axes:
  grid:
    robot.pulley.radius: [0.02, 0.035, 0.05, 0.075, 0.1]
    robot.side: [1.0, 1.25, 1.5, 2.0]
plots: [motor_peak_torque_Nm, motor_rms_torque_Nm, motor_peak_power_W, peak_pulley_speed_radps, peak_error_m]
scatter: [[peak_error_m, motor_peak_torque_Nm], [peak_error_m, motor_rms_torque_Nm], [peak_error_m, motor_peak_power_W]]
