# justin_like in its room, with kinsweep's settings: the URDF plus overrides.
# Format: docs/model-file.md. Paths are relative to this file.
version: 1
name: justin_like_demo
urdf: justin_like.urdf

operations:
  revolute: circ1              # fast default for every revolute joint ...
  joints:                      # ... and the accurate one where the lever arm is long
    torso_j1: circ2
    torso_j2: circ2
    left_arm_j1: circ2
    right_arm_j1: circ2

planar:                        # the planar joint "vehicle" (world -> base_link)
  location: trans3d1
  orientation: rot3d1
  vehicle: {type: vehicle_circ, L: 2}

cylinder: {kind: prism, segments: 8}

braking:
  latency: 0.004               # s, every input
  safety_factor: 2
  revolute: {deceleration: 8.0, position_uncertainty: 0.001, velocity_uncertainty: 0.01}
  vehicle: {linear_deceleration: 1.0, angular_deceleration: 1.5}
  inputs:
    torso_j1: {deceleration: 4.0}

joints:                        # added to the URDF's tree
  - name: head_to_camera
    type: fixed
    parent: head
    child: camera
    origin: {xyz: [0.1, 0.0, 0.05]}

bodies:                        # added to the URDF's bodies
  - name: door_frame
    frame: world
    origin: {xyz: [0.0, -2.0, 1.0]}
    box: [1.0, 0.1, 2.0]
  - name: lamp
    frame: world
    origin: {xyz: [1.2, 1.2, 1.4]}
    sphere: 0.15
  - name: camera
    frame: camera
    points: [[0.0, -0.05, 0.0], [0.0, 0.05, 0.0]]
    radius: 0.02

safety_distance: 0.02          # m

home:                          # where the viewers open: arms forward, clear of the base (SAFE at rest)
  left_arm_j1: 0.5
  right_arm_j1: 0.5
  left_arm_j3: 1.0
  right_arm_j3: 1.0

pairs:
  disable:
    - [table, shelf]           # environment bodies never move relative to each other
    - [table, wall]
    - [shelf, wall]
    - [door_frame, wall]
