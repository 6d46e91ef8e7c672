version: 1
root: world
planar: {location: trans3d1, orientation: rot3d4, vehicle: {type: vehicle_circ_omni, L: 3}}
floating: {location: trans3d1, orientation: rot3d1}
joints:
  - {name: box/location, type: location, parent: world, child: box/location}
  - {name: box/orientation, type: orientation, parent: box/location, child: box}
  - {name: veh/location, type: location, parent: world, child: veh/location}
  - {name: veh/orientation, type: orientation, parent: veh/location, child: veh/pose}
  - {name: veh/vehicle, type: vehicle, parent: veh/pose, child: veh, op: vehicle_x_omni}
  - {name: drone, type: floating, parent: world, child: drone_body, origin: {xyz: [0, 0, 2]}}
inputs:
  - {name: box, kind: floating, joints: [box/location, box/orientation]}
  - {name: veh, kind: planar, joints: [veh/location, veh/orientation, veh/vehicle]}
bodies:
  - {name: box, frame: box, box: [0.2, 0.2, 0.2]}
  - {name: veh, frame: veh, cylinder: {radius: 0.3, length: 0.5}}
  - {name: drone, frame: drone_body, sphere: 0.1}
cylinder: {kind: capsule}
