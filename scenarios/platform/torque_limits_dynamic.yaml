description: |
  rectangle_parallel.yaml (a 0.4 m x 0.1 m platform, 2 kg, four parallel
  cables, a 0.15 m circle while it turns by 10 degrees) with motors rated
  at 0.8 N m and the dynamics-aware allocation: the tensions and torques
  give the commanded acceleration of the pose (x, y, theta) through the
  pulley dynamics within the tension and torque limits, and where the limits
  cannot deliver it the allocation takes the closest acceleration they can
  (the moment's error weighed by the radius of gyration). The motors
  saturate on the fast part of the circle; the cables stay at min_tension or
  above throughout.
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
  allocation: dynamic
  tau_max: 0.8
allocator:
  method: exact
  min_tension: 5.0
simulation:
  duration: 2.0
