<!-- expect: accept -->
<robot name="fuzz">
  <link name="base"/>
  <link name="arm"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="shoulder" type="floating">
    <parent link="base"/><child link="arm"/><origin xyz="0 0 0.1"/>
    
  </joint>
</robot>
