<!-- Written by bench/closed_loop/make_mjcf.py from justin_scene.yaml; do not edit. -->
<mujoco model="justin_like_closed_loop">
  <compiler angle="radian" inertiafromgeom="auto"/>
  <option timestep="0.001" integrator="Euler"><flag contact="disable" filterparent="disable"/></option>
  <size nconmax="4000" njmax="4000"/>
  <default><geom density="100"/></default>
  <worldbody>
    <geom name="side_table" type="box" pos="0.2 -1.35 0.72" quat="1 0 0 0" size="0.45 0.25 0.02"/>
    <geom name="side_wall" type="box" pos="0 -2.05 1" quat="1 0 0 0" size="1.5 0.05 1"/>
    <geom name="board_low" type="box" pos="-0.8 1.35 0.95" quat="1 0 0 0" size="0.35 0.175 0.01"/>
    <geom name="board_high" type="box" pos="-0.8 1.35 1.4" quat="1 0 0 0" size="0.35 0.175 0.01"/>
    <body name="table" pos="1.25 0 0" quat="1 0 0 0">
      <geom type="box" pos="0 0 0.375" quat="1 0 0 0" size="0.6 0.4 0.375"/>
    </body>
    <body name="shelf" pos="0.2 1.6 0" quat="1 0 0 0">
      <geom type="box" pos="0 0 0.9" quat="1 0 0 0" size="0.2 0.5 0.9"/>
    </body>
    <body name="wall" pos="-1.6 0 0" quat="1 0 0 0">
      <geom type="box" pos="0 0 1" quat="1 0 0 0" size="0.05 2 1"/>
    </body>
    <body name="base_link" pos="0 0 0" quat="1 0 0 0">
      <joint name="vehicle_x" type="slide" axis="1 0 0"/>
      <joint name="vehicle_y" type="slide" axis="0 1 0"/>
      <joint name="vehicle_yaw" type="hinge" axis="0 0 1"/>
      <geom type="box" pos="0 0 0.38" quat="1 0 0 0" size="0.31 0.31 0.11"/>
      <body name="leg_0" pos="0.2 0.2 0.2" quat="0.923879564 0 0 0.382683357">
        <geom type="box" pos="0.17 0 0" quat="1 0 0 0" size="0.17 0.05 0.05"/>
        <body name="wheel_0" pos="0.34 0 -0.12" quat="1 0 0 0">
          <geom type="cylinder" pos="0 0 0" quat="0.707105483 0.70710808 0 0" size="0.08 0.03"/>
        </body>
      </body>
      <body name="leg_1" pos="0.2 -0.2 0.2" quat="0.923879564 0 0 -0.382683357">
        <geom type="box" pos="0.17 0 0" quat="1 0 0 0" size="0.17 0.05 0.05"/>
        <body name="wheel_1" pos="0.34 0 -0.12" quat="1 0 0 0">
          <geom type="cylinder" pos="0 0 0" quat="0.707105483 0.70710808 0 0" size="0.08 0.03"/>
        </body>
      </body>
      <body name="leg_2" pos="-0.2 0.2 0.2" quat="0.382685507 0 0 0.923878673">
        <geom type="box" pos="0.17 0 0" quat="1 0 0 0" size="0.17 0.05 0.05"/>
        <body name="wheel_2" pos="0.34 0 -0.12" quat="1 0 0 0">
          <geom type="cylinder" pos="0 0 0" quat="0.707105483 0.70710808 0 0" size="0.08 0.03"/>
        </body>
      </body>
      <body name="leg_3" pos="-0.2 -0.2 0.2" quat="0.382685507 0 0 -0.923878673">
        <geom type="box" pos="0.17 0 0" quat="1 0 0 0" size="0.17 0.05 0.05"/>
        <body name="wheel_3" pos="0.34 0 -0.12" quat="1 0 0 0">
          <geom type="cylinder" pos="0 0 0" quat="0.707105483 0.70710808 0 0" size="0.08 0.03"/>
        </body>
      </body>
      <body name="torso_1" pos="0 0 0.49" quat="1 0 0 0">
        <joint name="torso_j1" type="hinge" axis="0 0 1" range="-2 2" limited="true" damping="0"/>
        <geom type="cylinder" pos="0 0 0.08" quat="1 0 0 0" size="0.13 0.08"/>
        <body name="torso_2" pos="0 0 0.16" quat="1 0 0 0">
          <joint name="torso_j2" type="hinge" axis="0 1 0" range="-2 2" limited="true" damping="0"/>
          <geom type="box" pos="0 0 0.15" quat="1 0 0 0" size="0.11 0.13 0.15"/>
          <body name="torso_3" pos="0 0 0.3" quat="1 0 0 0">
            <joint name="torso_j3" type="hinge" axis="0 1 0" range="-2 2" limited="true" damping="0"/>
            <geom type="box" pos="0 0 0.15" quat="1 0 0 0" size="0.11 0.13 0.15"/>
            <body name="chest" pos="0 0 0.3" quat="1 0 0 0">
              <joint name="torso_j4" type="hinge" axis="0 1 0" range="-2 2" limited="true" damping="0"/>
              <geom type="box" pos="0 0 0.15" quat="1 0 0 0" size="0.13 0.24 0.15"/>
              <body name="neck" pos="0 0 0.3" quat="1 0 0 0">
                <joint name="neck_j1" type="hinge" axis="0 0 1" range="-2 2" limited="true" damping="0"/>
                <geom type="cylinder" pos="0 0 0.05" quat="1 0 0 0" size="0.05 0.05"/>
                <body name="head" pos="0 0 0.1" quat="1 0 0 0">
                  <joint name="neck_j2" type="hinge" axis="0 1 0" range="-2 2" limited="true" damping="0"/>
                  <geom type="sphere" pos="0.02 0 0.12" size="0.12"/>
                </body>
              </body>
              <body name="left_shoulder" pos="0 0.27 0.22" quat="1 0 0 0">
                <joint name="left_arm_j1" type="hinge" axis="0 1 0" range="-2.9 2.9" limited="true" damping="0"/>
                <geom type="cylinder" pos="0 0 0" quat="0.707105483 0.70710808 0 0" size="0.07 0.07"/>
                <body name="left_upper_arm" pos="0 0.07 0" quat="1 0 0 0">
                  <joint name="left_arm_j2" type="hinge" axis="0 0 1" range="-2.9 2.9" limited="true" damping="0"/>
                  <geom type="cylinder" pos="0 0 -0.13" quat="1 0 0 0" size="0.065 0.11"/>
                  <body name="left_elbow" pos="0 0 -0.2" quat="1 0 0 0">
                    <joint name="left_arm_j3" type="hinge" axis="0 1 0" range="-2.9 2.9" limited="true" damping="0"/>
                    <geom type="cylinder" pos="0 0 -0.12" quat="1 0 0 0" size="0.065 0.1"/>
                    <body name="left_forearm" pos="0 0 -0.2" quat="1 0 0 0">
                      <joint name="left_arm_j4" type="hinge" axis="0 0 1" range="-2.9 2.9" limited="true" damping="0"/>
                      <geom type="cylinder" pos="0 0 -0.12" quat="1 0 0 0" size="0.06 0.11"/>
                      <body name="left_wrist" pos="0 0 -0.19" quat="1 0 0 0">
                        <joint name="left_arm_j5" type="hinge" axis="0 1 0" range="-2.9 2.9" limited="true" damping="0"/>
                        <geom type="sphere" pos="0 0 -0.1" size="0.07"/>
                        <body name="left_wrist_2" pos="0 0 -0.2" quat="1 0 0 0">
                          <joint name="left_arm_j6" type="hinge" axis="0 0 1" range="-2.9 2.9" limited="true" damping="0"/>
                          <geom type="cylinder" pos="0 0 -0.03" quat="1 0 0 0" size="0.05 0.03"/>
                          <body name="left_hand" pos="0 0 -0.078" quat="1 0 0 0">
                            <joint name="left_arm_j7" type="hinge" axis="0 1 0" range="-2.9 2.9" limited="true" damping="0"/>
                            <geom type="box" pos="0 0 -0.1" quat="1 0 0 0" size="0.04 0.06 0.09"/>
                          </body>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
              <body name="right_shoulder" pos="0 -0.27 0.22" quat="1 0 0 0">
                <joint name="right_arm_j1" type="hinge" axis="0 -1 0" range="-2.9 2.9" limited="true" damping="0"/>
                <geom type="cylinder" pos="0 0 0" quat="0.707105483 0.70710808 0 0" size="0.07 0.07"/>
                <body name="right_upper_arm" pos="0 -0.07 0" quat="1 0 0 0">
                  <joint name="right_arm_j2" type="hinge" axis="0 0 1" range="-2.9 2.9" limited="true" damping="0"/>
                  <geom type="cylinder" pos="0 0 -0.13" quat="1 0 0 0" size="0.065 0.11"/>
                  <body name="right_elbow" pos="0 0 -0.2" quat="1 0 0 0">
                    <joint name="right_arm_j3" type="hinge" axis="0 1 0" range="-2.9 2.9" limited="true" damping="0"/>
                    <geom type="cylinder" pos="0 0 -0.12" quat="1 0 0 0" size="0.065 0.1"/>
                    <body name="right_forearm" pos="0 0 -0.2" quat="1 0 0 0">
                      <joint name="right_arm_j4" type="hinge" axis="0 0 1" range="-2.9 2.9" limited="true" damping="0"/>
                      <geom type="cylinder" pos="0 0 -0.12" quat="1 0 0 0" size="0.06 0.11"/>
                      <body name="right_wrist" pos="0 0 -0.19" quat="1 0 0 0">
                        <joint name="right_arm_j5" type="hinge" axis="0 1 0" range="-2.9 2.9" limited="true" damping="0"/>
                        <geom type="sphere" pos="0 0 -0.1" size="0.07"/>
                        <body name="right_wrist_2" pos="0 0 -0.2" quat="1 0 0 0">
                          <joint name="right_arm_j6" type="hinge" axis="0 0 1" range="-2.9 2.9" limited="true" damping="0"/>
                          <geom type="cylinder" pos="0 0 -0.03" quat="1 0 0 0" size="0.05 0.03"/>
                          <body name="right_hand" pos="0 0 -0.078" quat="1 0 0 0">
                            <joint name="right_arm_j7" type="hinge" axis="0 1 0" range="-2.9 2.9" limited="true" damping="0"/>
                            <geom type="box" pos="0 0 -0.1" quat="1 0 0 0" size="0.04 0.06 0.09"/>
                          </body>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <contact>
    <exclude body1="base_link" body2="torso_1"/>
    <exclude body1="torso_1" body2="torso_2"/>
    <exclude body1="torso_2" body2="torso_3"/>
    <exclude body1="torso_3" body2="chest"/>
    <exclude body1="chest" body2="neck"/>
    <exclude body1="neck" body2="head"/>
    <exclude body1="chest" body2="left_shoulder"/>
    <exclude body1="left_shoulder" body2="left_upper_arm"/>
    <exclude body1="left_upper_arm" body2="left_elbow"/>
    <exclude body1="left_elbow" body2="left_forearm"/>
    <exclude body1="left_forearm" body2="left_wrist"/>
    <exclude body1="left_wrist" body2="left_wrist_2"/>
    <exclude body1="left_wrist_2" body2="left_hand"/>
    <exclude body1="chest" body2="right_shoulder"/>
    <exclude body1="right_shoulder" body2="right_upper_arm"/>
    <exclude body1="right_upper_arm" body2="right_elbow"/>
    <exclude body1="right_elbow" body2="right_forearm"/>
    <exclude body1="right_forearm" body2="right_wrist"/>
    <exclude body1="right_wrist" body2="right_wrist_2"/>
    <exclude body1="right_wrist_2" body2="right_hand"/>
    <exclude body1="left_upper_arm" body2="chest"/>
    <exclude body1="right_upper_arm" body2="chest"/>
  </contact>
  <actuator>
    <motor name="vehicle_x" joint="vehicle_x" ctrllimited="false"/>
    <motor name="vehicle_y" joint="vehicle_y" ctrllimited="false"/>
    <motor name="vehicle_yaw" joint="vehicle_yaw" ctrllimited="false"/>
    <motor name="torso_j1" joint="torso_j1" ctrllimited="true" ctrlrange="-100 100"/>
    <motor name="torso_j2" joint="torso_j2" ctrllimited="true" ctrlrange="-100 100"/>
    <motor name="torso_j3" joint="torso_j3" ctrllimited="true" ctrlrange="-100 100"/>
    <motor name="torso_j4" joint="torso_j4" ctrllimited="true" ctrlrange="-100 100"/>
    <motor name="neck_j1" joint="neck_j1" ctrllimited="true" ctrlrange="-100 100"/>
    <motor name="neck_j2" joint="neck_j2" ctrllimited="true" ctrlrange="-100 100"/>
    <motor name="left_arm_j1" joint="left_arm_j1" ctrllimited="true" ctrlrange="-100 100"/>
    <motor name="left_arm_j2" joint="left_arm_j2" ctrllimited="true" ctrlrange="-100 100"/>
    <motor name="left_arm_j3" joint="left_arm_j3" ctrllimited="true" ctrlrange="-100 100"/>
    <motor name="left_arm_j4" joint="left_arm_j4" ctrllimited="true" ctrlrange="-100 100"/>
    <motor name="left_arm_j5" joint="left_arm_j5" ctrllimited="true" ctrlrange="-100 100"/>
    <motor name="left_arm_j6" joint="left_arm_j6" ctrllimited="true" ctrlrange="-100 100"/>
    <motor name="left_arm_j7" joint="left_arm_j7" ctrllimited="true" ctrlrange="-100 100"/>
    <motor name="right_arm_j1" joint="right_arm_j1" ctrllimited="true" ctrlrange="-100 100"/>
    <motor name="right_arm_j2" joint="right_arm_j2" ctrllimited="true" ctrlrange="-100 100"/>
    <motor name="right_arm_j3" joint="right_arm_j3" ctrllimited="true" ctrlrange="-100 100"/>
    <motor name="right_arm_j4" joint="right_arm_j4" ctrllimited="true" ctrlrange="-100 100"/>
    <motor name="right_arm_j5" joint="right_arm_j5" ctrllimited="true" ctrlrange="-100 100"/>
    <motor name="right_arm_j6" joint="right_arm_j6" ctrllimited="true" ctrlrange="-100 100"/>
    <motor name="right_arm_j7" joint="right_arm_j7" ctrllimited="true" ctrlrange="-100 100"/>
  </actuator>
</mujoco>
