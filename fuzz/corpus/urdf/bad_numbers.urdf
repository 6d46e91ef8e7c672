<robot name="bad">
  <link name="a"><collision><origin xyz="nan 0 1e308" rpy="inf -inf 0"/><geometry><box size="-1 1e309 0"/></geometry></collision></link>
  <link name="b"><collision><geometry><cylinder radius="1e300" length="1e300"/></geometry></collision></link>
  <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/><limit lower="3" upper="-3" effort="1" velocity="1"/></joint>
</robot>
