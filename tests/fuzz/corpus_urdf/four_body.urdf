<?xml version="1.0"?>
<!-- four_body.urdf - the four-body regression case of models/four_body_case.h as URDF (msd
     example): a 500 kg base carrying three revolute links (20, 15, 10 kg, about 2 m long).
     Joint 1 sits at a corner of the base, joints 2 and 3 at the link ends; axes: joint 1 z,
     joint 2 y, joint 3 the general unit axis (0.48, -0.6, 0.64). Loaded with
     msd_urdf_load_file it gives the model of four_body_build() bit for bit (names aside):
     the joint rotations are given exactly by the msd extension msd_quat="w x y z" (other URDF
     tools ignore it and read the rpy beside it, equal to within rounding). The servo and the
     initial state of the case are not part of a URDF. -->
<robot name="four_body">
  <!-- base: box-like body, 2.0 x 1.6 x 1.2 m about O_0, centre of mass slightly off O_0 -->
  <link name="base">
    <inertial>
      <origin xyz="0.05 -0.03 0.02" rpy="0 0 0"/>
      <mass value="500"/>
      <inertia ixx="400" ixy="-12" ixz="8" iyy="350" iyz="-5" izz="300"/>
    </inertial>
  </link>
  <!-- joint 1 at the base corner; 73.74 deg about y -->
  <joint name="joint1" type="continuous">
    <parent link="base"/>
    <child link="link1"/>
    <origin xyz="1 0.8 0.6" rpy="0 1.2870022175865687 0" msd_quat="0.8 0 0.6 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <!-- links: slender bodies along their own x axis -->
  <link name="link1">
    <inertial>
      <origin xyz="1 0.02 -0.01" rpy="0 0 0"/>
      <mass value="20"/>
      <inertia ixx="0.25" ixy="0.03" ixz="-0.02" iyy="6.8" iyz="0.04" izz="6.75"/>
    </inertial>
  </link>
  <!-- joint 2 at the far end of link 1; 32.52 deg about x -->
  <joint name="joint2" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="2 0 0" rpy="0.56758821841665574 0 0" msd_quat="0.96 0.28 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="1 -0.015 0.02" rpy="0 0 0"/>
      <mass value="15"/>
      <inertia ixx="0.2" ixy="-0.02" ixz="0.01" iyy="5.1" iyz="0.03" izz="5.05"/>
    </inertial>
  </link>
  <!-- joint 3 at the far end of link 2; 120 deg about (1, 1, 1) -->
  <joint name="joint3" type="continuous">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="2 0 0" rpy="1.5707963267948966 0 1.5707963267948966" msd_quat="0.5 0.5 0.5 0.5"/>
    <axis xyz="0.48 -0.6 0.64"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.9 0.01 0.01" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0.12" ixy="0.01" ixz="0" iyy="2.8" iyz="-0.02" izz="2.75"/>
    </inertial>
  </link>
</robot>
