# The Panda of bench/ompl_motions.cpp: primitive collision shapes and the published SRDF's
# disabled pairs; the scenes' boxes are added in code. Format: docs/model-file.md.
version: 1
name: panda_primitives
urdf: ../tests/data/panda/panda_primitives.urdf
srdf: ../tests/data/panda/panda.srdf
