<robot name="mobile">
  <link name="world"/>
  <link name="base"><collision><geometry><box size="0.6 0.4 0.3"/></geometry></collision></link>
  <link name="drone"><collision><geometry><sphere radius="0.2"/></geometry></collision></link>
  <joint name="vehicle" type="planar"><parent link="world"/><child link="base"/><origin xyz="0 0 0.15"/><axis xyz="0 0 1"/></joint>
  <joint name="fly" type="floating"><parent link="world"/><child link="drone"/><origin xyz="1 0 1"/></joint>
</robot>
