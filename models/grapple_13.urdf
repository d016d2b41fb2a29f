<?xml version="1.0"?>
<!-- grapple_13.urdf - a 10 t station module carrying a 6-joint, 13.6 m grapple arm (two 5.6 m
     booms) whose end effector holds a 7-joint, 3.1 m dexterous arm: 13 revolute joints in
     one serial chain (msd example). The end effector ("tool_plate") is attached to the last
     grapple link by a fixed joint, turned 90 deg about z: msd merges it into that link (mass
     sum, combined centre of mass and inertia) and re-attaches the dexterous arm to it with
     the composed origin. Every link extends along its own z axis to the next joint; inertias
     are those of uniform cylinders (booms: thin-walled), about the centre of mass. -->
<robot name="grapple_13">
  <!-- station module: 10000 kg, 4 x 3 x 3 m -->
  <link name="module">
    <inertial>
      <origin xyz="0.1 -0.05 0" rpy="0 0 0"/>
      <mass value="10000"/>
      <inertia ixx="15000" ixy="120" ixz="-80" iyy="20833.3" iyz="45" izz="20833.3"/>
    </inertial>
  </link>
  <!-- grapple arm: 6 joints, mounted on the top face of the module -->
  <joint name="grapple_shoulder_roll" type="revolute">
    <parent link="module"/>
    <child link="grapple_shoulder_roll_link"/>
    <origin xyz="1.5 0 1.5" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14" upper="3.14" effort="1000" velocity="0.05"/>
    <dynamics damping="50" friction="0"/>
  </joint>
  <link name="grapple_shoulder_roll_link">
    <inertial>
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <mass value="120"/>
      <inertia ixx="5.475" ixy="0" ixz="0" iyy="5.475" iyz="0" izz="3.75"/>
    </inertial>
  </link>
  <joint name="grapple_shoulder_yaw" type="revolute">
    <parent link="grapple_shoulder_roll_link"/>
    <child link="grapple_shoulder_yaw_link"/>
    <origin xyz="0 0 0.6" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14" upper="3.14" effort="1000" velocity="0.05"/>
    <dynamics damping="50" friction="0"/>
  </joint>
  <link name="grapple_shoulder_yaw_link">
    <inertial>
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <mass value="120"/>
      <inertia ixx="5.475" ixy="0" ixz="0" iyy="5.475" iyz="0" izz="3.75"/>
    </inertial>
  </link>
  <joint name="grapple_shoulder_pitch" type="revolute">
    <parent link="grapple_shoulder_yaw_link"/>
    <child link="grapple_shoulder_pitch_link"/>
    <origin xyz="0 0 0.6" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14" upper="3.14" effort="1000" velocity="0.05"/>
    <dynamics damping="50" friction="0"/>
  </joint>
  <!-- boom -->
  <link name="grapple_shoulder_pitch_link">
    <inertial>
      <origin xyz="0 0 2.8" rpy="0 0 0"/>
      <mass value="300"/>
      <inertia ixx="790" ixy="0" ixz="0" iyy="790" iyz="0" izz="12"/>
    </inertial>
  </link>
  <joint name="grapple_elbow_pitch" type="revolute">
    <parent link="grapple_shoulder_pitch_link"/>
    <child link="grapple_elbow_pitch_link"/>
    <origin xyz="0 0 5.6" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14" upper="3.14" effort="1000" velocity="0.05"/>
    <dynamics damping="50" friction="0"/>
  </joint>
  <!-- boom -->
  <link name="grapple_elbow_pitch_link">
    <inertial>
      <origin xyz="0 0 2.8" rpy="0 0 0"/>
      <mass value="280"/>
      <inertia ixx="737.333" ixy="0" ixz="0" iyy="737.333" iyz="0" izz="11.2"/>
    </inertial>
  </link>
  <joint name="grapple_wrist_pitch" type="revolute">
    <parent link="grapple_elbow_pitch_link"/>
    <child link="grapple_wrist_pitch_link"/>
    <origin xyz="0 0 5.6" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14" upper="3.14" effort="1000" velocity="0.05"/>
    <dynamics damping="50" friction="0"/>
  </joint>
  <link name="grapple_wrist_pitch_link">
    <inertial>
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <mass value="110"/>
      <inertia ixx="5.01875" ixy="0" ixz="0" iyy="5.01875" iyz="0" izz="3.4375"/>
    </inertial>
  </link>
  <joint name="grapple_wrist_yaw" type="revolute">
    <parent link="grapple_wrist_pitch_link"/>
    <child link="grapple_wrist_yaw_link"/>
    <origin xyz="0 0 0.6" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.14" upper="3.14" effort="1000" velocity="0.05"/>
    <dynamics damping="50" friction="0"/>
  </joint>
  <link name="grapple_wrist_yaw_link">
    <inertial>
      <origin xyz="0 0 0.3" rpy="0 0 0"/>
      <mass value="110"/>
      <inertia ixx="5.01875" ixy="0" ixz="0" iyy="5.01875" iyz="0" izz="3.4375"/>
    </inertial>
  </link>
  <!-- end effector: a tool plate fixed to the last grapple link, merged by msd -->
  <joint name="tool_plate_mount" type="fixed">
    <parent link="grapple_wrist_yaw_link"/>
    <child link="tool_plate"/>
    <origin xyz="0 0 0.6" rpy="0 0 1.5707963267948966"/>
  </joint>
  <link name="tool_plate">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="80"/>
      <inertia ixx="3.8" ixy="0" ixz="0" iyy="3.8" iyz="0" izz="6.4"/>
    </inertial>
  </link>
  <!-- dexterous arm: 7 joints, on the tool plate -->
  <joint name="dex_shoulder_roll" type="revolute">
    <parent link="tool_plate"/>
    <child link="dex_shoulder_roll_link"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05" upper="3.05" effort="100" velocity="0.2"/>
    <dynamics damping="2" friction="0"/>
  </joint>
  <link name="dex_shoulder_roll_link">
    <inertial>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <mass value="25"/>
      <inertia ixx="0.192708" ixy="0" ixz="0" iyy="0.192708" iyz="0" izz="0.125"/>
    </inertial>
  </link>
  <joint name="dex_shoulder_pitch" type="revolute">
    <parent link="dex_shoulder_roll_link"/>
    <child link="dex_shoulder_pitch_link"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.05" upper="3.05" effort="100" velocity="0.2"/>
    <dynamics damping="2" friction="0"/>
  </joint>
  <link name="dex_shoulder_pitch_link">
    <inertial>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <mass value="25"/>
      <inertia ixx="0.192708" ixy="0" ixz="0" iyy="0.192708" iyz="0" izz="0.125"/>
    </inertial>
  </link>
  <joint name="dex_upper_arm_roll" type="revolute">
    <parent link="dex_shoulder_pitch_link"/>
    <child link="dex_upper_arm_roll_link"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05" upper="3.05" effort="100" velocity="0.2"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <link name="dex_upper_arm_roll_link">
    <inertial>
      <origin xyz="0 0 0.5" rpy="0 0 0"/>
      <mass value="30"/>
      <inertia ixx="2.548" ixy="0" ixz="0" iyy="2.548" iyz="0" izz="0.096"/>
    </inertial>
  </link>
  <joint name="dex_elbow_pitch" type="revolute">
    <parent link="dex_upper_arm_roll_link"/>
    <child link="dex_elbow_pitch_link"/>
    <origin xyz="0 0 1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.05" upper="3.05" effort="100" velocity="0.2"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <link name="dex_elbow_pitch_link">
    <inertial>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <mass value="20"/>
      <inertia ixx="0.136167" ixy="0" ixz="0" iyy="0.136167" iyz="0" izz="0.064"/>
    </inertial>
  </link>
  <joint name="dex_forearm_roll" type="revolute">
    <parent link="dex_elbow_pitch_link"/>
    <child link="dex_forearm_roll_link"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05" upper="3.05" effort="100" velocity="0.2"/>
    <dynamics damping="0.2" friction="0"/>
  </joint>
  <link name="dex_forearm_roll_link">
    <inertial>
      <origin xyz="0 0 0.5" rpy="0 0 0"/>
      <mass value="25"/>
      <inertia ixx="2.11396" ixy="0" ixz="0" iyy="2.11396" iyz="0" izz="0.06125"/>
    </inertial>
  </link>
  <joint name="dex_wrist_pitch" type="revolute">
    <parent link="dex_forearm_roll_link"/>
    <child link="dex_wrist_pitch_link"/>
    <origin xyz="0 0 1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.05" upper="3.05" effort="100" velocity="0.2"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="dex_wrist_pitch_link">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="15"/>
      <inertia ixx="0.0635" ixy="0" ixz="0" iyy="0.0635" iyz="0" izz="0.027"/>
    </inertial>
  </link>
  <joint name="dex_flange_roll" type="revolute">
    <parent link="dex_wrist_pitch_link"/>
    <child link="dex_flange_roll_link"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05" upper="3.05" effort="100" velocity="0.2"/>
    <dynamics damping="0.02" friction="0"/>
  </joint>
  <link name="dex_flange_roll_link">
    <inertial>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0.02775" ixy="0" ixz="0" iyy="0.02775" iyz="0" izz="0.018"/>
    </inertial>
  </link>
</robot>
