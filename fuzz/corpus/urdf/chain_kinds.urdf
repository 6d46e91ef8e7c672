<robot name="kinds">
  <link name="base"><collision><geometry><box size="0.2 0.2 0.1"/></geometry></collision></link>
  <link name="a"><collision><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.2"/></geometry></collision></link>
  <link name="b"><collision><geometry><sphere radius="0.04"/></geometry></collision><collision><geometry><box size="0.1 0.02 0.02"/></geometry></collision></link>
  <link name="c"/>
  <link name="d"><collision><geometry><sphere radius="0.03"/></geometry></collision></link>
  <joint name="j_rev" type="revolute"><parent link="base"/><child link="a"/><origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit lower="-2.9" upper="2.9" effort="1" velocity="1"/></joint>
  <joint name="j_cont" type="continuous"><parent link="a"/><child link="b"/><origin xyz="0 0 0.2" rpy="1.57 0 0"/><axis xyz="0 1 0"/></joint>
  <joint name="j_pri" type="prismatic"><parent link="b"/><child link="c"/><axis xyz="1 0 0"/><limit lower="0" upper="0.3" effort="1" velocity="1"/></joint>
  <joint name="j_mimic" type="revolute"><parent link="c"/><child link="d"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/><mimic joint="j_rev" multiplier="-0.5" offset="0.1"/></joint>
</robot>
