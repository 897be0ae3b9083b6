<?xml version="1.0"?>
<!-- published-URDF quirk: a tool frame of mass 0 and a sensor frame with zero inertia, both on fixed joints (merged into link2) -->
<robot name="quirk_massless_frame">
<link name="base"/>
<link name="link1"><inertial><origin xyz="0 0 0.2"/><mass value="2.0"/><inertia ixx="0.027" iyy="0.027" izz="0.0027" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="joint1" type="revolute"><parent link="base"/><child link="link1"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="60" velocity="2"/></joint>
<link name="link2"><inertial><origin xyz="0 0 0.15"/><mass value="1.0"/><inertia ixx="0.0075" iyy="0.0075" izz="0.00075" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="joint2" type="revolute"><parent link="link1"/><child link="link2"/><origin xyz="0 0 0.4"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="30" velocity="3"/></joint>
<link name="tool_frame"><inertial><mass value="0"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="tool_joint" type="fixed"><parent link="link2"/><child link="tool_frame"/><origin xyz="0 0 0.3"/><axis xyz="0 0 0"/></joint>
<link name="ft_sensor"><inertial><mass value="0.05"/><inertia ixx="0" iyy="0" izz="0" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="sensor_joint" type="fixed"><parent link="link2"/><child link="ft_sensor"/><origin xyz="0 0 0.28"/></joint>
</robot>
