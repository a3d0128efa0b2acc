description: |
  A 0.4 m x 0.1 m platform (2 kg) in a 2 m x 1.5 m rectangular frame, four
  cables in the parallel pattern (each corner of the frame to the near corner
  of the platform), horizontal. It follows a 0.15 m circle while it turns by
  10 degrees in step with the arc length.
robot:
  anchors: [[-1.0, -0.75], [1.0, -0.75], [1.0, 0.75], [-1.0, 0.75]]
  mass: 2.0
  platform:
    inertia: 0.03
    attachments: [[-0.2, -0.05], [0.2, -0.05], [0.2, 0.05], [-0.2, 0.05]]
trajectory:
  type: circle
  radius: 0.15
  period: 2.0
  profile: smooth
  orientation: {profile: follow_path, theta0_deg: 0, amplitude_deg: 10}
controller:
  kp: [2000, 2000, 60]
  kd: [60, 60, 2]
allocator:
  method: exact
  min_tension: 5.0
simulation:
  duration: 2.0
