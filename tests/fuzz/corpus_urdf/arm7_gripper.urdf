<?xml version="1.0"?>
<!-- A 7-joint arm with a parallel gripper on a small free-flying platform (msd issue 14):
     the two fingers are prismatic joints, the second mimicking the first (msd loads it
     as an independent joint, with a warning); a wrist camera is a point mass on a fixed
     sensor frame and the flange and the tool centre point are massless fixed frames,
     all merged into the bodies they are fixed to. Plausible numbers, written for the
     tests: a 40 kg platform, an 18 kg arm, fingers of 15 g. -->
<robot name="arm7_gripper">
  <link name="platform">
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 0 0"/>
      <mass value="40"/>
      <inertia ixx="1.2" ixy="0" ixz="0" iyy="1.2" iyz="0" izz="1.5"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="platform_mount" type="fixed">
    <parent link="platform"/>
    <child link="arm_link0"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
  </joint>
  <link name="arm_link0">
    <inertial>
      <origin xyz="-0.04 0 0.06" rpy="0 0 0"/>
      <mass value="3"/>
      <inertia ixx="0.012" ixy="0" ixz="0" iyy="0.015" iyz="0" izz="0.014"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="arm_joint1" type="revolute">
    <parent link="arm_link0"/>
    <child link="arm_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="87" velocity="2.1"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="arm_link1">
    <inertial>
      <origin xyz="0 -0.03 -0.07" rpy="0 0 0"/>
      <mass value="2.7"/>
      <inertia ixx="0.018" ixy="0" ixz="0" iyy="0.017" iyz="0" izz="0.006"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="arm_joint2" type="revolute">
    <parent link="arm_link1"/>
    <child link="arm_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="87" velocity="2.1"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="arm_link2">
    <inertial>
      <origin xyz="0 -0.07 0.03" rpy="0 0 0"/>
      <mass value="2.7"/>
      <inertia ixx="0.018" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.017"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="arm_joint3" type="revolute">
    <parent link="arm_link2"/>
    <child link="arm_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="87" velocity="2.1"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="arm_link3">
    <inertial>
      <origin xyz="0.04 0.02 -0.03" rpy="0 0 0"/>
      <mass value="2.4"/>
      <inertia ixx="0.012" ixy="0" ixz="0" iyy="0.011" iyz="0" izz="0.006"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="arm_joint4" type="revolute">
    <parent link="arm_link3"/>
    <child link="arm_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="87" velocity="2.1"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="arm_link4">
    <inertial>
      <origin xyz="-0.04 0.04 0.03" rpy="0 0 0"/>
      <mass value="2.4"/>
      <inertia ixx="0.012" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.011"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="arm_joint5" type="revolute">
    <parent link="arm_link4"/>
    <child link="arm_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="87" velocity="2.1"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="arm_link5">
    <inertial>
      <origin xyz="0 0.04 -0.11" rpy="0 0 0"/>
      <mass value="2.6"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.028" iyz="0" izz="0.005"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="arm_joint6" type="revolute">
    <parent link="arm_link5"/>
    <child link="arm_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="87" velocity="2.1"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="arm_link6">
    <inertial>
      <origin xyz="0.05 -0.01 0" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.006"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="arm_joint7" type="revolute">
    <parent link="arm_link6"/>
    <child link="arm_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="87" velocity="2.1"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="arm_link7">
    <inertial>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0012" ixy="0" ixz="0" iyy="0.0012" iyz="0" izz="0.0008"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>

  <!-- the flange, the hand, its camera and tool centre point: fixed frames -->
  <joint name="flange" type="fixed">
    <parent link="arm_link7"/>
    <child link="arm_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <link name="arm_link8"/>
  <joint name="hand_mount" type="fixed">
    <parent link="arm_link8"/>
    <child link="hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.7853981633974483"/>
  </joint>
  <link name="hand">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.0025" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0025"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="camera_mount" type="fixed">
    <parent link="hand"/>
    <child link="wrist_camera"/>
    <origin xyz="0.05 0 0.03" rpy="0 -1.5707963267948966 0"/>
  </joint>
  <!-- a point mass on a sensor frame -->
  <link name="wrist_camera">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="tcp_frame" type="fixed">
    <parent link="hand"/>
    <child link="tcp"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
  </joint>
  <link name="tcp"/>

  <!-- the fingers: prismatic, the second one mimics the first -->
  <joint name="finger_joint1" type="prismatic">
    <parent link="hand"/>
    <child link="left_finger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
    <dynamics damping="0.3" friction="0.1"/>
  </joint>
  <link name="left_finger">
    <inertial>
      <origin xyz="0 0.01 0.02" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="3.625e-06" ixy="0" ixz="0" iyy="3.625e-06" iyz="0" izz="1e-06"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
  <joint name="finger_joint2" type="prismatic">
    <parent link="hand"/>
    <child link="right_finger"/>
    <origin xyz="0 0 0.0584" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="20" velocity="0.2"/>
    <mimic joint="finger_joint1" multiplier="1" offset="0"/>
    <dynamics damping="0.3" friction="0.1"/>
  </joint>
  <link name="right_finger">
    <inertial>
      <origin xyz="0 -0.01 0.02" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="3.625e-06" ixy="0" ixz="0" iyy="3.625e-06" iyz="0" izz="1e-06"/>
    </inertial>
    <visual><geometry><box size="0.1 0.1 0.1"/></geometry></visual>
  </link>
</robot>
