<?xml version="1.0"?>
<robot name="user_arm">
<link name="l0"/>
<link name="l1"><inertial><origin xyz="0 0 0.2"/><mass value="2.0"/><inertia ixx="0.026666666666666672" iyy="0.026666666666666672" izz="0.002666666666666667" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="j1" type="revolute"><parent link="l0"/><child link="l1"/><origin xyz="0 0 0.0"/><axis xyz="0 1 0"/><limit lower="-6" upper="6" effort="100" velocity="5"/><dynamics damping="0" armature="0.5"/></joint>
<link name="l2"><inertial><origin xyz="0 0 0.15"/><mass value="1.0"/><inertia ixx="0.0075" iyy="0.0075" izz="0.00075" ixy="0.015" ixz="0" iyz="0"/></inertial></link>
<joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0 0 0.4"/><axis xyz="0 1 0"/><limit lower="-6" upper="6" effort="100" velocity="5"/><dynamics damping="0" armature="0.3"/></joint>
<link name="l3"><inertial><origin xyz="0 0 0.05"/><mass value="0.2"/><inertia ixx="0.00016666666666666672" iyy="0.00016666666666666672" izz="1.666666666666667e-05" ixy="0" ixz="0" iyz="0"/></inertial></link>
<joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-6" upper="6" effort="100" velocity="5"/><dynamics damping="0" armature="0.1"/></joint>
</robot>
