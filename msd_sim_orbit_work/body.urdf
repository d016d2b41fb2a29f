<robot name="body">
  <link name="bus"><inertial><mass value="1000"/><inertia ixx="300" ixy="0" ixz="0" iyy="400" iyz="0" izz="500"/></inertial></link>
</robot>
