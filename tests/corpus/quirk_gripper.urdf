<?xml version="1.0"?>
<!-- published-URDF quirk: two prismatic finger joints (one mimics the other) after the arm joints -->
<robot name="quirk_gripper">
<link name="base"/>
<link name="link1"><inertial><origin xyz="0 0 0.2"/><mass value="2.0"/><inertia ixx="0.027" iyy="0.027" izz="0.0027" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="joint1" type="revolute"><parent link="base"/><child link="link1"/><axis xyz="0 1 0"/><limit lower="-2.5" upper="2.5" effort="60" velocity="2"/></joint>
<link name="link2"><inertial><origin xyz="0 0 0.15"/><mass value="1.0"/><inertia ixx="0.0075" iyy="0.0075" izz="0.00075" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="joint2" type="revolute"><parent link="link1"/><child link="link2"/><origin xyz="0 0 0.4"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="30" velocity="3"/></joint>
<link name="left_finger"><inertial><origin xyz="0 0 0.02"/><mass value="0.015"/><inertia ixx="2e-6" iyy="2e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
<link name="right_finger"><inertial><origin xyz="0 0 0.02"/><mass value="0.015"/><inertia ixx="2e-6" iyy="2e-6" izz="1e-6" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="finger_joint1" type="prismatic"><parent link="link2"/><child link="left_finger"/><origin xyz="0 0 0.3"/><axis xyz="1 0 0"/><limit lower="0.0" upper="0.04" effort="20" velocity="0.2"/></joint>
<joint name="finger_joint2" type="prismatic"><parent link="link2"/><child link="right_finger"/><origin xyz="0 0 0.3"/><axis xyz="-1 0 0"/><limit lower="0.0" upper="0.04" effort="20" velocity="0.2"/><mimic joint="finger_joint1"/></joint>
</robot>
