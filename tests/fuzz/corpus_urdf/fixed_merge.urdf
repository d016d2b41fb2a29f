<?xml version="1.0" encoding="UTF-8"?>
<robot name="merge">
  <link name="world"/>
  <joint name="mount" type="fixed">
    <parent link="world"/><child link="bus"/>
    <origin xyz="0 0 0.1" rpy="0 0 0.5"/>
  </joint>
  <link name="bus">
    <inertial><origin xyz="0.1 0 0" rpy="0.1 0.2 0.3"/><mass value="100"/>
      <inertia ixx="10" ixy="0.1" ixz="0" iyy="12" iyz="0" izz="14"/></inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="bus"/><child link="arm"/>
    <origin xyz="0.5 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/>
    <dynamics damping="0.5" friction="0.1" msd_spring_k="3" msd_spring_theta0="0.2"/>
  </joint>
  <link name="arm">
    <inertial><origin xyz="0.4 0 0"/><mass value="5"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.3" iyz="0" izz="0.3"/></inertial>
    <visual><geometry><box size="0.8 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="tool" type="fixed">
    <parent link="arm"/><child link="tool0"/>
    <origin xyz="0.8 0 0" rpy="3.141592653589793 0 0"/>
  </joint>
  <link name="tool0"><inertial><mass value="0.5"/>
    <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
</robot>
