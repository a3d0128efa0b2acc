# K_P x K_D on the paper's 3-cable case with feedforward (Fig. 9): where is
# the peak error below 5 mm with no slack? The heat maps of peak_error_m and
# slack_time_s answer it; the best case (lowest peak error) is rendered.
name: kp_kd_grid
description: "K_P x K_D grid on the paper's 3-cable case with feedforward"
base: ../paper/three_cable_feedforward.yaml
set: {allocator.method: exact}   # the paper's Ipopt tensions (to 1e-6 N), in 0.5-0.7 of the time
axes:
  grid:
    controller.kp: {logspace: [250, 8000, 6]}
    controller.kd: [2, 5, 10, 20, 40]
render: {best: 1, by: peak_error_m}
plots: [peak_error_m, rms_error_m, slack_time_s, min_tension_N]
