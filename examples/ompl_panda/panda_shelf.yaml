# The Panda (primitive collision shapes, the published SRDF's disabled pairs) before a
# shelf of two compartments (boards fixed to the base are never paired with each other). Format: docs/model-file.md; paths relative to this file.
version: 1
name: panda_shelf
urdf: ../../tests/data/panda/panda_primitives.urdf
srdf: ../../tests/data/panda/panda.srdf

joints:                        # the shelf's own frame, fixed to the base (bodies on panda_link0
                               # itself would be adjacent to link 1, and never paired with it)
  - {name: shelf_mount, type: fixed, parent: panda_link0, child: shelf}

bodies:                        # the shelf [m]
  - {name: shelf_bottom, frame: shelf,       origin: {xyz: [0.62, 0.0, 0.20]}, box: [0.34, 0.80, 0.02]}
  - {name: shelf_middle, frame: shelf,       origin: {xyz: [0.62, 0.0, 0.50]}, box: [0.34, 0.80, 0.02]}
  - {name: shelf_top,    frame: shelf,       origin: {xyz: [0.62, 0.0, 0.80]}, box: [0.34, 0.80, 0.02]}
  - {name: shelf_back,   frame: shelf,       origin: {xyz: [0.80, 0.0, 0.50]}, box: [0.02, 0.80, 1.00]}
  - {name: shelf_left,   frame: shelf,       origin: {xyz: [0.62, 0.41, 0.50]}, box: [0.34, 0.02, 1.00]}
  - {name: shelf_right,  frame: shelf,       origin: {xyz: [0.62, -0.41, 0.50]}, box: [0.34, 0.02, 1.00]}

