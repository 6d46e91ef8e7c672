# The Panda of bench/ompl_motions.cpp: primitive collision shapes and the published SRDF's
# disabled pairs; the scenes' boxes are added in code, on the frame `scene` (fixed to the
# base, but not its link: bodies on panda_link0 would be adjacent to link 1).
# Format: docs/model-file.md.
version: 1
name: panda_primitives
urdf: ../tests/data/panda/panda_primitives.urdf
srdf: ../tests/data/panda/panda.srdf

joints:
  - {name: scene_mount, type: fixed, parent: panda_link0, child: scene}
