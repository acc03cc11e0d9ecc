<!-- expect: accept -->
<robot name="fuzz">
  <link name="base"/>
  <link name="arm"></link>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="arm"/><origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="2"/>
  </joint>
</robot>
