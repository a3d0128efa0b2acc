# encoder_noise.yaml with the pulley rates differenced from the encoder readings
# ((beta_k - beta_k-1) / 1 ms) instead of read exactly: quantisation and noise
# reach the velocity feedback, as on a real controller.
description: "1 kHz control, 4096-count encoders, noise, differenced rates"
robot:
  cables: 3
  side: 1.0
  mass: 1.0
  gravity: [0, 0]
  pulley: {radius: 0.05, inertia: 0.0008, damping: 0.01}
  cable: {model: rigid}
trajectory: {type: circle, center: [0, 0], radius: 0.2165, period: 1.0, profile: bang_bang}
controller: {kp: 2000, kd: 10, feedforward: true, virtual_input: force, rate_hz: 1000, encoder_counts: 4096, encoder_noise: 1.0e-4, noise_seed: 7, rate_measurement: differenced}
allocator: {method: exact, min_tension: 1.0, max_tension: .inf}
simulation: {model: simbody, duration: 1.0, accuracy: 1.0e-7}
output: {sample_hz: 1000}
