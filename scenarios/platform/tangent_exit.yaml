description: |
  rectangle_parallel.yaml (a 0.4 m x 0.1 m platform, 2 kg, four parallel
  cables in a 2 m x 1.5 m frame, following a 0.15 m circle while it turns by
  10 degrees) with pulleys the cables leave tangentially: drums of 0.05 m
  centred on the frame's corners, wraps ccw, cw, ccw, cw. Each cable now
  leaves its drum at a tangent point and the wound length changes with the
  cable's direction. At q = 0 the moment arm of each cable about the
  platform's centre is 94.1 mm with centre exits and 102.6 or 85.3 mm with a
  tangent exit, depending on the side the cable leaves the drum on.
robot:
  anchors: [[-1.0, -0.75], [1.0, -0.75], [1.0, 0.75], [-1.0, 0.75]]
  mass: 2.0
  pulley: {radius: 0.05, exit: tangent, wrap: [ccw, cw, ccw, cw]}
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
