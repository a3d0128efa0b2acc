description: |
  An 8-cable frame: two anchors at each corner of a 2 m x 1.5 m frame, each
  cable to the middle of the 0.4 m x 0.1 m platform's edge on its side. In a
  vertical plane (gravity down the frame), with gravity compensation, the
  platform draws a 0.25 m circle while theta turns from -15 to +15 degrees
  in step with the arc length.
robot:
  anchors: [[-1.0, -0.74], [-0.99, -0.75], [0.99, -0.75], [1.0, -0.74],
            [1.0, 0.74], [0.99, 0.75], [-0.99, 0.75], [-1.0, 0.74]]
  mass: 2.0
  gravity: [0, -9.81]
  platform:
    inertia: 0.03
    attachments: [[-0.2, 0], [0, -0.05], [0, -0.05], [0.2, 0],
                  [0.2, 0], [0, 0.05], [0, 0.05], [-0.2, 0]]
trajectory:
  type: circle
  radius: 0.25
  period: 2.0
  profile: smooth
  orientation: {profile: follow_path, theta0_deg: -15, amplitude_deg: 30}
controller:
  kp: [3000, 3000, 80]
  kd: [80, 80, 3]
allocator:
  method: exact
  min_tension: 5.0
simulation:
  duration: 2.0
