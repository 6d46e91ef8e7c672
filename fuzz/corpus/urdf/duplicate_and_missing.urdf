<robot name="dup">
  <link name="a"/><link name="a"/>
  <joint name="j" type="fixed"><parent link="a"/><child link="nowhere"/></joint>
  <joint name="j" type="weird"><parent link="a"/><child link="a"/></joint>
</robot>
