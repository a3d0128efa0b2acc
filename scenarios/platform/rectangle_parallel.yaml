description: |
  A 0.3 m x 0.2 m platform in a 2 m x 1.5 m rectangular frame, four cables
  in the parallel pattern (each corner of the frame to the near corner of the
  platform), horizontal. It follows a 0.2 m circle while holding theta = 0.
robot:
  anchors: [[-1.0, -0.75], [1.0, -0.75], [1.0, 0.75], [-1.0, 0.75]]
  mass: 2.0
  platform:
    inertia: 0.05
    attachments: [[-0.15, -0.1], [0.15, -0.1], [0.15, 0.1], [-0.15, 0.1]]
trajectory:
  type: circle
  radius: 0.2
  period: 2.0
  profile: smooth
  orientation: {profile: constant, theta0_deg: 0}
controller:
  kp: [2000, 2000, 60]
  kd: [60, 60, 2]
allocator:
  method: exact
  min_tension: 5.0
simulation:
  duration: 2.0
