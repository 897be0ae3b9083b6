<?xml version="1.0"?>
<!-- published-URDF quirk: effort 0 (URDF for unlimited) on every joint -->
<robot name="quirk_effort_zero">
<link name="base"/>
<link name="link1"><inertial><origin xyz="0 0 0.2"/><mass value="2.0"/><inertia ixx="0.027" iyy="0.027" izz="0.0027" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="joint1" type="revolute"><parent link="base"/><child link="link1"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="0" velocity="2"/></joint>
<link name="link2"><inertial><origin xyz="0 0 0.15"/><mass value="1.0"/><inertia ixx="0.0075" iyy="0.0075" izz="0.00075" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="joint2" type="revolute"><parent link="link1"/><child link="link2"/><origin xyz="0 0 0.4"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="0" velocity="3"/></joint>
</robot>
