<?xml version='1.0'?>
<?some-pi data?>
<!-- comment with <tags> & stuff -->
<robot name='x&amp;y &#65;&#x42;' msd_unknown="1">
  <![CDATA[ <link name="ignored"/> ]]>
  <link name="b&lt;0&gt;" msd_name="base&quot;&apos;">
    <inertial>
      <mass value="+1.5e+1"/>
      <inertia ixx="1." ixy="-0.0" ixz="0" iyy=".9" iyz="0" izz="1.1E0" msd_iyx="-0.0"/>
    </inertial>
  </link>
  <joint name="" msd_name="_msd_joint1" type="continuous">
    <parent link="b&lt;0&gt;"/>
    <child link="l1"/>
    <origin xyz="0 0 1" msd_quat="0.7071067811865476 0 0 0.7071067811865476"/>
    <axis xyz="0 2 0"/>
  </joint>
  <link name="l1"><inertial><mass value="1"/><inertia ixx="0.5" ixy="0" ixz="0" iyy="0.25" iyz="0" izz="0.25"/></inertial></link>
</robot>
