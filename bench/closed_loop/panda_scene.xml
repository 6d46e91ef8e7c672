<!-- Written by bench/closed_loop/make_mjcf.py from panda_scene.yaml; do not edit. -->
<mujoco model="panda_closed_loop">
  <compiler angle="radian"/>
  <option timestep="0.001" integrator="Euler"><flag contact="disable" filterparent="disable"/></option>
  <size nconmax="4000" njmax="4000"/>
  <worldbody>
    <geom name="table" type="box" pos="0.65 0 0.1" quat="1 0 0 0" size="0.3 0.6 0.02"/>
    <geom name="shelf_bottom" type="box" pos="0 0.62 0.3" quat="1 0 0 0" size="0.4 0.15 0.01"/>
    <geom name="shelf_middle" type="box" pos="0 0.62 0.6" quat="1 0 0 0" size="0.4 0.15 0.01"/>
    <geom name="shelf_top" type="box" pos="0 0.62 0.9" quat="1 0 0 0" size="0.4 0.15 0.01"/>
    <geom name="shelf_back" type="box" pos="0 0.78 0.6" quat="1 0 0 0" size="0.4 0.01 0.6"/>
    <geom name="wall" type="box" pos="-0.45 0 0.7" quat="1 0 0 0" size="0.01 1 0.8"/>
    <body name="panda_link0">
      <inertial pos="-0.041018 -0.00014 0.049974" mass="0.629769" fullinertia="0.00315 0.00388 0.004285 8.2904e-07 0.00015 8.2299e-06"/>
      <geom type="capsule" fromto="-0.09 0 0.06 -0.06 0 0.06" size="0.09"/>
      <body name="panda_link1" pos="0 0 0.333" quat="1 0 0 0">
        <inertial pos="0.003875 0.002081 -0.04762" mass="4.970684" fullinertia="0.70337 0.70661 0.009117 -0.000139 0.006772 0.019169"/>
        <joint name="panda_joint1" type="hinge" axis="0 0 1" range="-2.8973 2.8973" limited="true" damping="0.003"/>
        <geom type="capsule" fromto="0 0 -0.333 0 0 -0.05" size="0.09"/>
        <body name="panda_link2" pos="0 0 0" quat="0.707106781 -0.707106781 0 0">
          <inertial pos="-0.003141 -0.02872 0.003495" mass="0.646926" fullinertia="0.007962 0.02811 0.025995 -0.003925 0.010254 0.000704"/>
          <joint name="panda_joint2" type="hinge" axis="0 0 1" range="-1.7628 1.7628" limited="true" damping="0.003"/>
          <geom type="capsule" fromto="0 0 -0.06 0 0 0.06" size="0.09"/>
          <body name="panda_link3" pos="0 -0.316 0" quat="0.707106781 0.707106781 0 0">
            <inertial pos="0.027518 0.039252 -0.066502" mass="3.228604" fullinertia="0.037242 0.036155 0.01083 -0.004761 -0.011396 -0.012805"/>
            <joint name="panda_joint3" type="hinge" axis="0 0 1" range="-2.8973 2.8973" limited="true" damping="0.003"/>
            <geom type="capsule" fromto="0 0 -0.22 0 0 -0.07" size="0.09"/>
            <body name="panda_link4" pos="0.0825 0 0" quat="0.707106781 0.707106781 0 0">
              <inertial pos="-0.05317 0.104419 0.027454" mass="3.587895" fullinertia="0.025853 0.019552 0.028323 0.007796 -0.001332 0.008641"/>
              <joint name="panda_joint4" type="hinge" axis="0 0 1" range="-3.0718 -0.0698" limited="true" damping="0.003"/>
              <geom type="capsule" fromto="0 0 -0.06 0 0 0.06" size="0.09"/>
              <body name="panda_link5" pos="-0.0825 0.384 0" quat="0.707106781 -0.707106781 0 0">
                <inertial pos="-0.011953 0.041065 -0.038437" mass="1.225946" fullinertia="0.035549 0.029474 0.008627 -0.002117 -0.004037 0.000229"/>
                <joint name="panda_joint5" type="hinge" axis="0 0 1" range="-2.8973 2.8973" limited="true" damping="0.003"/>
                <geom type="capsule" fromto="0 0 -0.31 0 0 -0.21" size="0.09"/>
                <geom type="capsule" fromto="0 0.08 -0.2 0 0.08 -0.06" size="0.055"/>
                <body name="panda_link6" pos="0 0 0" quat="0.707106781 0.707106781 0 0">
                  <inertial pos="0.060149 -0.014117 -0.010517" mass="1.666555" fullinertia="0.001964 0.004354 0.005433 0.000109 -0.001158 0.000341"/>
                  <joint name="panda_joint6" type="hinge" axis="0 0 1" range="-0.0175 3.7525" limited="true" damping="0.003"/>
                  <geom type="capsule" fromto="0 0 -0.07 0 0 0.01" size="0.08"/>
                  <body name="panda_link7" pos="0.088 0 0" quat="0.707106781 0.707106781 0 0">
                    <inertial pos="0.010517 -0.004252 0.061597" mass="0.735522" fullinertia="0.012516 0.010027 0.004815 -0.000428 -0.001196 -0.000741"/>
                    <joint name="panda_joint7" type="hinge" axis="0 0 1" range="-2.8973 2.8973" limited="true" damping="0.003"/>
                    <geom type="capsule" fromto="0 0 -0.06 0 0 0.08" size="0.07"/>
                    <geom type="capsule" fromto="0.043535534 0.043535534 0.09 0.036464466 0.036464466 0.09" size="0.0450044516"/>
                    <body name="panda_link8" pos="0 0 0.107" quat="1 0 0 0">
                      <body name="panda_hand" pos="0 0 0" quat="0.923879533 0 0 -0.382683432">
                        <inertial pos="-0.01 0 0.03" mass="0.73" fullinertia="0.001 0.0025 0.0017 0 0 0"/>
                        <geom type="capsule" fromto="0 0.075 0.03 0 -0.075 0.03" size="0.0500597245"/>
                        <body name="panda_hand_tcp" pos="0 0 0.1034" quat="1 0 0 0">
                        </body>
                        <body name="panda_leftfinger" pos="0 0 0.0584" quat="1 0 0 0">
                          <inertial pos="0 0 0" mass="0.015" fullinertia="2.375e-06 2.375e-06 7.5e-07 0 0 0"/>
                          <geom type="capsule" fromto="0 0.015 0.015 0 0.015 0.045" size="0.015"/>
                        </body>
                        <body name="panda_rightfinger" pos="0 0 0.0584" quat="1 0 0 0">
                          <inertial pos="0 0 0" mass="0.015" fullinertia="2.375e-06 2.375e-06 7.5e-07 0 0 0"/>
                          <geom type="capsule" fromto="0 -0.015 0.015 0 -0.015 0.045" size="0.015"/>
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
    <exclude body1="panda_hand" body2="panda_leftfinger"/>
    <exclude body1="panda_hand" body2="panda_link3"/>
    <exclude body1="panda_hand" body2="panda_link4"/>
    <exclude body1="panda_hand" body2="panda_link5"/>
    <exclude body1="panda_hand" body2="panda_link6"/>
    <exclude body1="panda_hand" body2="panda_link7"/>
    <exclude body1="panda_hand" body2="panda_rightfinger"/>
    <exclude body1="panda_leftfinger" body2="panda_link3"/>
    <exclude body1="panda_leftfinger" body2="panda_link4"/>
    <exclude body1="panda_leftfinger" body2="panda_link6"/>
    <exclude body1="panda_leftfinger" body2="panda_link7"/>
    <exclude body1="panda_leftfinger" body2="panda_rightfinger"/>
    <exclude body1="panda_link0" body2="panda_link1"/>
    <exclude body1="panda_link0" body2="panda_link2"/>
    <exclude body1="panda_link0" body2="panda_link3"/>
    <exclude body1="panda_link0" body2="panda_link4"/>
    <exclude body1="panda_link1" body2="panda_link2"/>
    <exclude body1="panda_link1" body2="panda_link3"/>
    <exclude body1="panda_link1" body2="panda_link4"/>
    <exclude body1="panda_link2" body2="panda_link3"/>
    <exclude body1="panda_link2" body2="panda_link4"/>
    <exclude body1="panda_link3" body2="panda_link4"/>
    <exclude body1="panda_link3" body2="panda_link5"/>
    <exclude body1="panda_link3" body2="panda_link6"/>
    <exclude body1="panda_link3" body2="panda_link7"/>
    <exclude body1="panda_link3" body2="panda_rightfinger"/>
    <exclude body1="panda_link4" body2="panda_link5"/>
    <exclude body1="panda_link4" body2="panda_link6"/>
    <exclude body1="panda_link4" body2="panda_link7"/>
    <exclude body1="panda_link4" body2="panda_rightfinger"/>
    <exclude body1="panda_link5" body2="panda_link6"/>
    <exclude body1="panda_link5" body2="panda_link7"/>
    <exclude body1="panda_link6" body2="panda_link7"/>
    <exclude body1="panda_link6" body2="panda_rightfinger"/>
    <exclude body1="panda_link7" body2="panda_rightfinger"/>
  </contact>
  <actuator>
    <motor name="panda_joint1" joint="panda_joint1" ctrllimited="true" ctrlrange="-87 87"/>
    <motor name="panda_joint2" joint="panda_joint2" ctrllimited="true" ctrlrange="-87 87"/>
    <motor name="panda_joint3" joint="panda_joint3" ctrllimited="true" ctrlrange="-87 87"/>
    <motor name="panda_joint4" joint="panda_joint4" ctrllimited="true" ctrlrange="-87 87"/>
    <motor name="panda_joint5" joint="panda_joint5" ctrllimited="true" ctrlrange="-12 12"/>
    <motor name="panda_joint6" joint="panda_joint6" ctrllimited="true" ctrlrange="-12 12"/>
    <motor name="panda_joint7" joint="panda_joint7" ctrllimited="true" ctrlrange="-12 12"/>
  </actuator>
</mujoco>
