<robot name="g">
<link name="bus"><inertial><mass value="100"/><inertia ixx="10" ixy="0" ixz="0" iyy="11" iyz="0" izz="12"/></inertial></link>
<joint name="az" type="continuous"><parent link="bus"/><child link="yoke"/><origin xyz="0 0 1"/><axis xyz="0 0 1"/></joint>
<link name="yoke"/>
<joint name="el" type="revolute"><parent link="yoke"/><child link="dish"/><origin xyz="0 0 0.2"/><axis xyz="0 1 0"/></joint>
<link name="dish"><inertial><origin xyz="0 0 0.3"/><mass value="2"/><inertia ixx="0.2" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/></inertial></link>
<joint name="cam" type="fixed"><parent link="bus"/><child link="camera"/><origin xyz="0.5 0 0"/><mimic joint="az"/></joint>
<link name="camera"><inertial><mass value="0.1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial></link>
<joint name="f1" type="prismatic"><parent link="bus"/><child link="l"/><origin xyz="1 0 0"/><axis xyz="0 1 0"/><limit lower="0" upper="0.1" effort="1" velocity="1"/></joint>
<link name="l"><inertial><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
<joint name="f2" type="prismatic"><parent link="bus"/><child link="r"/><origin xyz="1 0 0"/><axis xyz="0 -1 0"/><mimic joint="f1" multiplier="1"/></joint>
<link name="r"><inertial><mass value="0.1"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
</robot>
