root: world
joints:
  - {name: j1, type: revolute, parent: world, child: l1, limits: [-3, 3], op: circ2}
  - {name: j2, type: revolute, parent: l1, child: l2, origin: {xyz: [0, 0, 0.5]}, axis: [0, 1, 0], op: "circn:8"}
  - {name: j3, type: revolute, parent: l2, child: l3, origin: {xyz: [0, 0, 0.5]}, axis: [0, 1, 0], op: "circn:8"}
  - {name: j4, type: revolute, parent: l3, child: l4, origin: {xyz: [0, 0, 0.5]}, axis: [0, 1, 0], op: "circn:8"}
bodies:
  - {name: b1, frame: l1, cylinder: {radius: 0.05, length: 0.5}}
  - {name: b2, frame: l2, cylinder: {radius: 0.05, length: 0.5}}
  - {name: b3, frame: l3, cylinder: {radius: 0.05, length: 0.5}}
  - {name: b4, frame: l4, cylinder: {radius: 0.05, length: 0.5}}
  - {name: floor, frame: world, origin: {xyz: [0, 0, -0.1]}, box: [4, 4, 0.1]}
