# The Panda of the closed-loop benchmark (docs/closed-loop.md): primitive collision shapes,
# the published SRDF's disabled pairs, a work table in front, a shelf to the left and a wall
# behind. make_mjcf.py writes the same boxes into the MuJoCo scene (panda_scene.xml).
# Format: docs/model-file.md; paths relative to this file.
version: 1
name: panda_closed_loop
urdf: ../../tests/data/panda/panda_primitives.urdf
srdf: ../../tests/data/panda/panda.srdf

# Measured at every 1 ms cycle; the brake acts at most 1 ms (the next cycle) + 2 ms (the
# actuator) after the measurement, while the driver may still accelerate at its limit.
# Deceleration: Franka's published joint acceleration limits [rad/s^2], halved by the
# safety factor in the intervals (docs/braking.md). Measurement error bounds: assumed for
# a joint-torque-controlled arm's encoders and its filtered velocity (Franka publishes
# none), 0.5 mrad and 5 mrad/s; --noise draws within them (docs/closed-loop.md).
safety_distance: 0.02
braking:
  latency: 0.003
  safety_factor: 2
  latency_acceleration: 20.0
  position_uncertainty: 0.0005
  velocity_uncertainty: 0.005
  inputs:
    panda_joint1: {deceleration: 15.0}
    panda_joint2: {deceleration: 7.5}
    panda_joint3: {deceleration: 10.0}
    panda_joint4: {deceleration: 12.5}
    panda_joint5: {deceleration: 15.0}
    panda_joint6: {deceleration: 20.0}
    panda_joint7: {deceleration: 20.0}

# The scene's own frame, fixed at the base: bodies on panda_link0 itself would inherit the
# SRDF's disabled pairs of that link (panda_link0 against panda_link1..4), which are about
# the base's casting, not about a table.
joints:
  - {name: base_to_scene, type: fixed, parent: panda_link0, child: scene}

bodies:                        # on the scene frame (= the base frame, the world) [m], full box sizes
  - {name: table,        frame: scene, origin: {xyz: [0.65, 0.0, 0.10]},  box: [0.60, 1.20, 0.04]}
  - {name: shelf_bottom, frame: scene, origin: {xyz: [0.0, 0.62, 0.30]},  box: [0.80, 0.30, 0.02]}
  - {name: shelf_middle, frame: scene, origin: {xyz: [0.0, 0.62, 0.60]},  box: [0.80, 0.30, 0.02]}
  - {name: shelf_top,    frame: scene, origin: {xyz: [0.0, 0.62, 0.90]},  box: [0.80, 0.30, 0.02]}
  - {name: shelf_back,   frame: scene, origin: {xyz: [0.0, 0.78, 0.60]},  box: [0.80, 0.02, 1.20]}
  - {name: wall,         frame: scene, origin: {xyz: [-0.45, 0.0, 0.70]}, box: [0.02, 2.00, 1.60]}
