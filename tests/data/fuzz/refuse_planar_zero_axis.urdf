<!-- expect: refuse cart planar axis -->
<robot name="fuzz">
  <link name="ground"/>
  <link name="cart"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="cart" type="planar">
    <parent link="ground"/><child link="cart"/><axis xyz="0 0 0"/>
  </joint>
</robot>
