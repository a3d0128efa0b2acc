description: |
  The platform of rectangle_parallel.yaml (0.3 m x 0.2 m in a 2 m x 1.5 m
  frame, four parallel cables, horizontal) with pulleys the cables leave
  tangentially: drums of 0.05 m centred on the frame's corners. The drum
  moves each cable's line sideways by about its radius, and so its moment
  about the platform's centre: at q = 0 a unit tension's moment arm is
  11.7 mm with centre exits, 20.1 mm with the wraps here (ccw, cw, ccw, cw
  round the frame: each line moved away from the centre), 3.3 mm with the
  mirror image (cw, ccw, cw, ccw), and unequal (3.3 and 20.1 mm) with one
  wrap for all, which cannot hold theta = 0 on this circle within the
  tension limits (the pre-flight fails). It follows a 0.2 m circle while
  holding theta = 0.
robot:
  anchors: [[-1.0, -0.75], [1.0, -0.75], [1.0, 0.75], [-1.0, 0.75]]
  mass: 2.0
  pulley: {radius: 0.05, exit: tangent, wrap: [ccw, cw, ccw, cw]}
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
