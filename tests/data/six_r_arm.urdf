<?xml version="1.0"?>
<!-- A generic 6R arm with UR5-like offsets (not our robot), for testing that nothing is wired to it. -->
<robot name="six_r_arm">
  <link name="base"/>
  <link name="shoulder"><inertial><origin xyz="0 0 0.05"/><mass value="3.7"/><inertia ixx="0.01" iyy="0.01" izz="0.007" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="upper"><inertial><origin xyz="0.21 0 0"/><mass value="8.4"/><inertia ixx="0.02" iyy="0.13" izz="0.13" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="fore"><inertial><origin xyz="0.19 0 0"/><mass value="2.3"/><inertia ixx="0.005" iyy="0.03" izz="0.03" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="w1"><inertial><mass value="1.2"/><inertia ixx="0.002" iyy="0.002" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="w2"><inertial><mass value="1.2"/><inertia ixx="0.002" iyy="0.002" izz="0.002" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="w3"><inertial><mass value="0.2"/><inertia ixx="0.0002" iyy="0.0002" izz="0.0002" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tool0"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="shoulder"/><origin xyz="0 0 0.089"/><axis xyz="0 0 1"/><limit lower="-6.28" upper="6.28" effort="150" velocity="3"/></joint>
  <joint name="j2" type="revolute"><parent link="shoulder"/><child link="upper"/><origin xyz="0 0.136 0"/><axis xyz="0 1 0"/><limit lower="-6.28" upper="6.28" effort="150" velocity="3"/></joint>
  <joint name="j3" type="revolute"><parent link="upper"/><child link="fore"/><origin xyz="0.425 -0.12 0"/><axis xyz="0 1 0"/><limit lower="-3.14" upper="3.14" effort="150" velocity="3"/></joint>
  <joint name="j4" type="revolute"><parent link="fore"/><child link="w1"/><origin xyz="0.392 0 0"/><axis xyz="0 1 0"/><limit lower="-6.28" upper="6.28" effort="28" velocity="3"/></joint>
  <joint name="j5" type="revolute"><parent link="w1"/><child link="w2"/><origin xyz="0 0.093 0"/><axis xyz="0 0 -1"/><limit lower="-6.28" upper="6.28" effort="28" velocity="3"/></joint>
  <joint name="j6" type="revolute"><parent link="w2"/><child link="w3"/><origin xyz="0 0 -0.095"/><axis xyz="0 1 0"/><limit lower="-6.28" upper="6.28" effort="28" velocity="3"/></joint>
  <joint name="jt" type="fixed"><parent link="w3"/><child link="tool0"/><origin xyz="0 0.082 0"/></joint>
</robot>
