<robot name="m">
  <link name="a"><collision><geometry><mesh filename="package://nothing/meshes/x.stl" scale="1 -1 1"/></geometry></collision></link>
  <link name="b"><collision><geometry><mesh filename="file:///dev/null"/></geometry></collision></link>
  <joint name="j" type="fixed"><parent link="a"/><child link="b"/></joint>
</robot>
