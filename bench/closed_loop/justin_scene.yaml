# The Justin-class model of the closed-loop benchmark (docs/closed-loop.md): models/justin_like
# with its planar base as a velocity-controlled, non-holonomic vehicle, in the URDF's room
# (table, shelf, wall) plus a side table, two shelf boards and a side wall near the robot.
# make_mjcf.py writes the same boxes into the MuJoCo scene (justin_scene.xml).
# Format: docs/model-file.md; paths relative to this file.
version: 1
name: justin_like_closed_loop
urdf: ../../models/justin_like/justin_like.urdf

# As models/justin_like/justin_like.yaml.
operations:
  revolute: circ1
  joints:
    torso_j1: circ2
    torso_j2: circ2
    left_arm_j1: circ2
    right_arm_j1: circ2
planar:
  location: trans3d1
  orientation: rot3d1
  vehicle: {type: vehicle_circ, L: 2}
cylinder: {kind: prism, segments: 8}
safety_distance: 0.02

# Measured at every 1 ms cycle; the brake acts at most 1 ms (the next cycle) + 2 ms (the
# actuator) after the measurement, within the 4 ms latency of justin_like.yaml. Meanwhile
# the driver may still accelerate at its limits: the joints' by latency_acceleration (8 =
# the largest joint acceleration limit, which equal the decelerations), the base's by its
# latency accelerations (1.0 m/s^2 and 1.5 rad/s^2). The base's (v, w) are MuJoCo's, exact.
# Its wheels slip: it may slide sideways at up to 0.05 m/s until it stands (slip_speed).
braking:
  latency: 0.004
  safety_factor: 2
  latency_acceleration: 8.0
  revolute: {deceleration: 8.0, position_uncertainty: 0.001, velocity_uncertainty: 0.01}
  vehicle: {linear_deceleration: 1.0, angular_deceleration: 1.5,
            latency_linear_acceleration: 1.0, latency_angular_acceleration: 1.5, slip_speed: 0.05}
  inputs:
    torso_j1: {deceleration: 4.0}

# The added boxes hang on a frame of their own, fixed to the world: bodies on the world frame
# itself would be adjacent to base_link (the planar joint joins them) and never checked
# against it.
joints:
  - {name: world_to_scene, type: fixed, parent: world, child: scene}

bodies:                        # on the scene frame (= the world) [m], full box sizes
  - {name: side_table,   frame: scene, origin: {xyz: [0.2, -1.35, 0.72]},  box: [0.90, 0.50, 0.04]}
  - {name: side_wall,    frame: scene, origin: {xyz: [0.0, -2.05, 1.0]},   box: [3.00, 0.10, 2.00]}
  - {name: board_low,    frame: scene, origin: {xyz: [-0.8, 1.35, 0.95]},  box: [0.70, 0.35, 0.02]}
  - {name: board_high,   frame: scene, origin: {xyz: [-0.8, 1.35, 1.40]},  box: [0.70, 0.35, 0.02]}

# The upper arms swing and roll about axes that keep them 0.34 m beside the chest's centre
# plane, 3.5 cm clear of it at the least: they can never touch it (an SRDF "Never" pair), and
# the permanent 3.5 cm would hide every other clearance at standstill.
pairs:
  disable:
    - [left_upper_arm, chest]
    - [right_upper_arm, chest]
