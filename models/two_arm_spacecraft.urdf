<?xml version="1.0"?>
<!-- A servicing spacecraft with two 6-joint arms: a tree (msd issue 14). The bus is the
     free-flying base; each arm is mounted on a plate fixed to the bus, and a star tracker
     (a point mass on a fixed sensor frame) is merged into the bus. Plausible numbers,
     written for the tests: a 1500 kg bus, arms of 85 kg reaching 2.6 m. -->
<robot name="two_arm_spacecraft">
  <link name="bus">
    <inertial>
      <origin xyz="0.02 0 0.05" rpy="0 0 0"/>
      <mass value="1500"/>
      <inertia ixx="900" ixy="0" ixz="0" iyy="1100" iyz="0" izz="800"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="star_tracker_mount" type="fixed">
    <parent link="bus"/>
    <child link="star_tracker"/>
    <origin xyz="0.6 0.4 0.9" rpy="0 -0.5 0"/>
  </joint>
  <!-- a point mass on a sensor frame: fine once merged into the bus -->
  <link name="star_tracker">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>

  <!-- the left arm -->
  <joint name="left_mount_weld" type="fixed">
    <parent link="bus"/>
    <child link="left_mount"/>
    <origin xyz="0.8 1.1 0.5" rpy="-1.5707963267948966 0 0"/>
  </joint>
  <link name="left_mount"/>
  <joint name="left_shoulder_yaw" type="revolute">
    <parent link="left_mount"/>
    <child link="left_shoulder_yaw_link"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="200" velocity="0.2"/>
    <dynamics damping="5" friction="0.5"/>
  </joint>
  <link name="left_shoulder_yaw_link">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="12"/>
      <inertia ixx="0.0544" ixy="0" ixz="0" iyy="0.0544" iyz="0" izz="0.0288"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="left_shoulder_pitch" type="revolute">
    <parent link="left_shoulder_yaw_link"/>
    <child link="left_shoulder_pitch_link"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="200" velocity="0.2"/>
    <dynamics damping="5" friction="0.5"/>
  </joint>
  <link name="left_shoulder_pitch_link">
    <inertial>
      <origin xyz="0 0 0.45" rpy="0 0 0"/>
      <mass value="18"/>
      <inertia ixx="1.2366" ixy="0" ixz="0" iyy="1.2366" iyz="0" izz="0.0432"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="left_elbow_pitch" type="revolute">
    <parent link="left_shoulder_pitch_link"/>
    <child link="left_elbow_pitch_link"/>
    <origin xyz="0 0 0.9" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="200" velocity="0.2"/>
    <dynamics damping="5" friction="0.5"/>
  </joint>
  <link name="left_elbow_pitch_link">
    <inertial>
      <origin xyz="0 0 0.4" rpy="0 0 0"/>
      <mass value="15"/>
      <inertia ixx="0.818" ixy="0" ixz="0" iyy="0.818" iyz="0" izz="0.036"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="left_wrist_pitch" type="revolute">
    <parent link="left_elbow_pitch_link"/>
    <child link="left_wrist_pitch_link"/>
    <origin xyz="0 0 0.8" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="200" velocity="0.2"/>
    <dynamics damping="5" friction="0.5"/>
  </joint>
  <link name="left_wrist_pitch_link">
    <inertial>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.0512667" ixy="0" ixz="0" iyy="0.0512667" iyz="0" izz="0.0192"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="left_wrist_yaw" type="revolute">
    <parent link="left_wrist_pitch_link"/>
    <child link="left_wrist_yaw_link"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="200" velocity="0.2"/>
    <dynamics damping="5" friction="0.5"/>
  </joint>
  <link name="left_wrist_yaw_link">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="7"/>
      <inertia ixx="0.0317333" ixy="0" ixz="0" iyy="0.0317333" iyz="0" izz="0.0168"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="left_wrist_roll" type="revolute">
    <parent link="left_wrist_yaw_link"/>
    <child link="left_wrist_roll_link"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.1" upper="3.1" effort="200" velocity="0.2"/>
    <dynamics damping="5" friction="0.5"/>
  </joint>
  <link name="left_wrist_roll_link">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="25"/>
      <inertia ixx="0.375" ixy="0" ixz="0" iyy="0.375" iyz="0" izz="0.375"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>

  <!-- the right arm -->
  <joint name="right_mount_weld" type="fixed">
    <parent link="bus"/>
    <child link="right_mount"/>
    <origin xyz="0.8 -1.1 0.5" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="right_mount"/>
  <joint name="right_shoulder_yaw" type="revolute">
    <parent link="right_mount"/>
    <child link="right_shoulder_yaw_link"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="200" velocity="0.2"/>
    <dynamics damping="5" friction="0.5"/>
  </joint>
  <link name="right_shoulder_yaw_link">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="12"/>
      <inertia ixx="0.0544" ixy="0" ixz="0" iyy="0.0544" iyz="0" izz="0.0288"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="right_shoulder_pitch" type="revolute">
    <parent link="right_shoulder_yaw_link"/>
    <child link="right_shoulder_pitch_link"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="200" velocity="0.2"/>
    <dynamics damping="5" friction="0.5"/>
  </joint>
  <link name="right_shoulder_pitch_link">
    <inertial>
      <origin xyz="0 0 0.45" rpy="0 0 0"/>
      <mass value="18"/>
      <inertia ixx="1.2366" ixy="0" ixz="0" iyy="1.2366" iyz="0" izz="0.0432"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="right_elbow_pitch" type="revolute">
    <parent link="right_shoulder_pitch_link"/>
    <child link="right_elbow_pitch_link"/>
    <origin xyz="0 0 0.9" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="200" velocity="0.2"/>
    <dynamics damping="5" friction="0.5"/>
  </joint>
  <link name="right_elbow_pitch_link">
    <inertial>
      <origin xyz="0 0 0.4" rpy="0 0 0"/>
      <mass value="15"/>
      <inertia ixx="0.818" ixy="0" ixz="0" iyy="0.818" iyz="0" izz="0.036"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="right_wrist_pitch" type="revolute">
    <parent link="right_elbow_pitch_link"/>
    <child link="right_wrist_pitch_link"/>
    <origin xyz="0 0 0.8" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.1" upper="3.1" effort="200" velocity="0.2"/>
    <dynamics damping="5" friction="0.5"/>
  </joint>
  <link name="right_wrist_pitch_link">
    <inertial>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.0512667" ixy="0" ixz="0" iyy="0.0512667" iyz="0" izz="0.0192"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="right_wrist_yaw" type="revolute">
    <parent link="right_wrist_pitch_link"/>
    <child link="right_wrist_yaw_link"/>
    <origin xyz="0 0 0.25" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="200" velocity="0.2"/>
    <dynamics damping="5" friction="0.5"/>
  </joint>
  <link name="right_wrist_yaw_link">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="7"/>
      <inertia ixx="0.0317333" ixy="0" ixz="0" iyy="0.0317333" iyz="0" izz="0.0168"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="right_wrist_roll" type="revolute">
    <parent link="right_wrist_yaw_link"/>
    <child link="right_wrist_roll_link"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.1" upper="3.1" effort="200" velocity="0.2"/>
    <dynamics damping="5" friction="0.5"/>
  </joint>
  <link name="right_wrist_roll_link">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="25"/>
      <inertia ixx="0.375" ixy="0" ixz="0" iyy="0.375" iyz="0" izz="0.375"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
</robot>
