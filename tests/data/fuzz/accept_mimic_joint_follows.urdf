<!-- expect: accept -->
<robot name="fuzz">
  <link name="base"/>
  <link name="left"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="right"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="left_finger" type="prismatic"><parent link="base"/><child link="left"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
  <joint name="right_finger" type="prismatic"><parent link="base"/><child link="right"/><axis xyz="0 -1 0"/><limit lower="-1" upper="1" effort="10" velocity="2"/><mimic joint="left_finger"/></joint>
</robot>
