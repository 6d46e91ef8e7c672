version: 2
root: world
operations: {revolute: "circn:2000000000", joints: {nope: circ2}}
joints:
  - {name: a, type: revolute, parent: world, child: a, axis: [0, 0, 0], limits: [2, -2]}
  - {name: b, type: revolute, parent: nowhere, child: b, axis: [.nan, 1, 0]}
  - {name: c, type: prismatic, parent: a, child: a, axis: [1e308, 1e308, 0], origin: {xyz: [.inf, 0, 0]}}
  - {name: d, type: vehicle, parent: world, child: d, op: {type: vehicle_circ, L: 0}}
bodies:
  - {name: x, frame: world, box: [-1, 1, 1]}
  - {name: y, frame: world, sphere: 1e400}
  - {name: z, frame: world, points: [], radius: -1}
  - {name: x, frame: a, mesh: {file: /dev/null, scale: [0, 0, 0]}}
safety_distance: -1
