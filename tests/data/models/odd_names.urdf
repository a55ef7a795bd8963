<?xml version="1.0" encoding="UTF-8"?>
<!-- spart's own test model (BSD-3-Clause, as the project): names that need escaping in a
     generated C++ header (quotes, backslash, trigraph ??/, non-ASCII), a continuous joint and a
     tool frame without <inertial>. -->
<robot name="odd &quot;names&quot;">
  <link name="base &quot;q&quot; \ b">
    <inertial><mass value="50"/><inertia ixx="4" ixy="0" ixz="0" iyy="5" iyz="0" izz="6"/></inertial>
  </link>
  <joint name="j??/1" type="continuous">
    <parent link="base &quot;q&quot; \ b"/><child link="bras_é"/>
    <origin xyz="0.4 0 0.1" rpy="0.1 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="bras_é">
    <inertial><origin xyz="0.25 0 0"/><mass value="3"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.07" iyz="0" izz="0.07"/></inertial>
  </link>
  <joint name="j2 &amp; more" type="prismatic">
    <parent link="bras_é"/><child link="slide?"/>
    <origin xyz="0.5 0 0"/><axis xyz="1 0 0"/><limit lower="0" upper="0.2" effort="40" velocity="0.5"/>
  </joint>
  <link name="slide?">
    <inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <joint name="tool" type="fixed"><parent link="slide?"/><child link="tcp"/><origin xyz="0.1 0 0"/></joint>
  <link name="tcp"/>
</robot>
