urdf: panda_primitives.urdf
srdf: [panda.srdf]
mount:
  root: map
  joint: {name: base, type: planar, origin: {xyz: [0, 0, 0.3]}}
operations:
  revolute: circ1
  joints: {panda_joint1: {type: circn, n: 5}, base/orientation: rot3d4}
package_paths: {franka_description: .}
shapes:
  "panda_link1": {radius: 0.0138, points: [[0.0, 0.0, -0.19], [0.05, 0.02, -0.1]]}
braking:
  inputs:
    panda_joint1: {deceleration: 4.0}
    base: {linear_velocity_uncertainty: 0.02}
