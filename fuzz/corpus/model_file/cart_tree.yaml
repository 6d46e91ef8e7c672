version: 1
name: cart
root: world
joints:
  - {name: drive, type: planar, parent: world, child: base}
  - {name: shoulder, type: revolute, parent: base, child: upper,
     origin: {xyz: [0.1, 0, 0.2], rpy: [0, 0.3, 0]}, axis: [0, 1, 0], limits: [-2, 2]}
  - {name: extend, type: prismatic, parent: upper, child: slider,
     origin: {xyz: [0, 0, 0.4]}, axis: [0, 0, 1], limits: [0, 0.3], op: trans1}
  - {name: wrist, type: continuous, parent: slider, child: hand, axis: [1, 0, 0], op: "circn:6"}
  - {name: finger, type: revolute, parent: hand, child: tip, limits: [-1, 1], mimic: {joint: shoulder, multiplier: -0.5, offset: 0.1}}
bodies:
  - {name: base, frame: base, origin: {xyz: [0, 0, 0.1]}, box: [0.4, 0.3, 0.2]}
  - {name: upper, frame: upper, origin: {xyz: [0, 0, 0.2]}, cylinder: {radius: 0.05, length: 0.4}}
  - {name: slider, frame: slider, sphere: 0.04, padding: 0.01}
  - {name: tip, frame: tip, points: [[0, 0, 0], [0.1, 0, 0]], radius: 0.01}
  - {name: wall, frame: world, origin: {xyz: [2, 0, 1]}, box: [0.1, 4, 2]}
safety_distance: 0.02
braking:
  latency: 0.004
  safety_factor: 2
  revolute: {deceleration: 8.0, position_uncertainty: 0.001}
  prismatic: {deceleration: 0.5}
  vehicle: {linear_deceleration: 1.0, angular_deceleration: 1.5}
pairs:
  skip_adjacent: false
  disable: [[base, wall]]
  allow: [[base, upper]]
