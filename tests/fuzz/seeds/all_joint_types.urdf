<?xml version="1.0"?>
<robot name="seed">
  <link name="world"/>
  <joint name="float" type="floating"><parent link="world"/><child link="base"/></joint>
  <link name="base"><inertial><origin xyz="0.1 0 0" rpy="0 0 0.3"/><mass value="100"/><inertia ixx="10" ixy="0.1" ixz="0" iyy="12" iyz="0" izz="14"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="a"/><origin xyz="0 0 0.5" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="2"/></joint>
  <link name="a"><inertial><origin xyz="0 0 0.2"/><mass value="2"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.05"/></inertial></link>
  <joint name="j2" type="continuous"><parent link="a"/><child link="b"/><origin xyz="0 0 0.4"/><axis xyz="0 1 0"/></joint>
  <link name="b"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
  <joint name="j3" type="prismatic"><parent link="b"/><child link="c"/><axis xyz="1 0 0"/><limit lower="0" upper="0.3" effort="5" velocity="1"/><mimic joint="j2" multiplier="2"/></joint>
  <link name="c"><inertial><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="tool" type="fixed"><parent link="c"/><child link="tcp"/><origin xyz="0 0 0.1"/></joint>
  <link name="tcp"/>
  <joint name="j4" type="revolute"><parent link="base"/><child link="d"/><origin xyz="0 0.5 0"/><axis xyz="1 0 0"/></joint>
  <link name="d"><inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
</robot>
