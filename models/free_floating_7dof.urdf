<?xml version="1.0"?>
<!-- free_floating_7dof.urdf - a 7-joint manipulator on a free-flying 1000 kg spacecraft bus
     (msd example). The bus is a 1.6 x 1.4 x 1.2 m box; the arm is mounted on its +x face, its
     first joint axis along the bus x axis. Joints alternate z (roll) and y (pitch) like a
     typical 7-DOF arm; every link extends along its own z axis to the next joint. Link
     inertias are those of uniform cylinders, about the centre of mass. Reach: 2.65 m.
     Loaded by msd_urdf_load_file: the bus is the free-flying base (body 0), links 1..7 the
     chain. <limit>, <visual> and <collision> are read by other tools and ignored by msd
     (msd joints are unlimited). -->
<robot name="free_floating_7dof">
  <!-- spacecraft bus: 1000 kg, centre of mass slightly off the geometric centre -->
  <link name="bus">
    <inertial>
      <origin xyz="0.02 0 -0.05" rpy="0 0 0"/>
      <mass value="1000"/>
      <inertia ixx="283.333" ixy="-2.5" ixz="4" iyy="333.333" iyz="1.5" izz="376.667"/>
    </inertial>
  </link>
  <!-- joint 1 on the +x face of the bus; rpy turns the arm's z axis onto the bus x axis -->
  <joint name="shoulder_roll_joint" type="revolute">
    <parent link="bus"/>
    <child link="shoulder_roll_link"/>
    <origin xyz="0.8 0 0.3" rpy="0 1.5707963267948966 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05" upper="3.05" effort="150" velocity="0.5"/>
    <dynamics damping="2" friction="0"/>
  </joint>
  <link name="shoulder_roll_link">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="12"/>
      <inertia ixx="0.1092" ixy="0" ixz="0" iyy="0.1092" iyz="0" izz="0.0384"/>
    </inertial>
  </link>
  <joint name="shoulder_pitch_joint" type="revolute">
    <parent link="shoulder_roll_link"/>
    <child link="shoulder_pitch_link"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.05" upper="3.05" effort="150" velocity="0.5"/>
    <dynamics damping="2" friction="0"/>
  </joint>
  <link name="shoulder_pitch_link">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="10"/>
      <inertia ixx="0.091" ixy="0" ixz="0" iyy="0.091" iyz="0" izz="0.032"/>
    </inertial>
  </link>
  <joint name="upper_arm_roll_joint" type="revolute">
    <parent link="shoulder_pitch_link"/>
    <child link="upper_arm_roll_link"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05" upper="3.05" effort="150" velocity="0.5"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <link name="upper_arm_roll_link">
    <inertial>
      <origin xyz="0 0 0.35" rpy="0 0 0"/>
      <mass value="15"/>
      <inertia ixx="0.630875" ixy="0" ixz="0" iyy="0.630875" iyz="0" izz="0.03675"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.35" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.7"/></geometry>
      <material name="grey"><color rgba="0.7 0.7 0.7 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.35" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.7"/></geometry>
    </collision>
  </link>
  <joint name="elbow_pitch_joint" type="revolute">
    <parent link="upper_arm_roll_link"/>
    <child link="elbow_pitch_link"/>
    <origin xyz="0 0 0.7" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.05" upper="3.05" effort="150" velocity="0.5"/>
    <dynamics damping="1" friction="0"/>
  </joint>
  <link name="elbow_pitch_link">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0 0 0"/>
      <mass value="8"/>
      <inertia ixx="0.0698" ixy="0" ixz="0" iyy="0.0698" iyz="0" izz="0.0196"/>
    </inertial>
  </link>
  <joint name="forearm_roll_joint" type="revolute">
    <parent link="elbow_pitch_link"/>
    <child link="forearm_roll_link"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05" upper="3.05" effort="150" velocity="0.5"/>
    <dynamics damping="0.2" friction="0"/>
  </joint>
  <link name="forearm_roll_link">
    <inertial>
      <origin xyz="0 0 0.35" rpy="0 0 0"/>
      <mass value="12"/>
      <inertia ixx="0.5008" ixy="0" ixz="0" iyy="0.5008" iyz="0" izz="0.0216"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.35" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.7"/></geometry>
      <material name="grey"><color rgba="0.7 0.7 0.7 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.35" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.7"/></geometry>
    </collision>
  </link>
  <joint name="wrist_pitch_joint" type="revolute">
    <parent link="forearm_roll_link"/>
    <child link="wrist_pitch_link"/>
    <origin xyz="0 0 0.7" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3.05" upper="3.05" effort="150" velocity="0.5"/>
    <dynamics damping="0.1" friction="0"/>
  </joint>
  <link name="wrist_pitch_link">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="5"/>
      <inertia ixx="0.0197917" ixy="0" ixz="0" iyy="0.0197917" iyz="0" izz="0.00625"/>
    </inertial>
  </link>
  <joint name="flange_roll_joint" type="revolute">
    <parent link="wrist_pitch_link"/>
    <child link="flange_roll_link"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05" upper="3.05" effort="150" velocity="0.5"/>
    <dynamics damping="0.02" friction="0"/>
  </joint>
  <link name="flange_roll_link">
    <inertial>
      <origin xyz="0 0 0.075" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/>
    </inertial>
  </link>
</robot>
