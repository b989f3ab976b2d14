<?xml version="1.0"?>
<!-- The table of the paper: a white top whose front edge is 15 cm in front of the robot and whose
     surface is 3 cm below the root frame. Model frame: centre of the front edge of the top surface,
     axes as the robot root (x backward, so the top extends towards -x). Rigid hydroelastic so that
     the compliant sponge meets it with a pressure field; point contact for lentils (fallback). -->
<robot name="table" xmlns:drake="http://drake.mit.edu">
  <material name="white"><color rgba="0.96 0.96 0.94 1"/></material>
  <material name="wood"><color rgba="0.45 0.33 0.22 1"/></material>
  <link name="table_top">
    <visual>
      <origin xyz="-0.35 0 -0.015"/>
      <geometry><box size="0.70 1.20 0.03"/></geometry>
      <material name="white"/>
    </visual>
    <collision name="table_top">
      <origin xyz="-0.35 0 -0.015"/>
      <geometry><box size="0.70 1.20 0.03"/></geometry>
      <drake:proximity_properties>
        <drake:rigid_hydroelastic/>
        <drake:mu_dynamic value="0.3"/>
        <drake:mu_static value="0.3"/>
      </drake:proximity_properties>
    </collision>
    <!-- Legs: visual only, so the overview camera sees a table. -->
    <visual><origin xyz="-0.03 -0.57 -0.39"/><geometry><box size="0.04 0.04 0.72"/></geometry><material name="wood"/></visual>
    <visual><origin xyz="-0.03 0.57 -0.39"/><geometry><box size="0.04 0.04 0.72"/></geometry><material name="wood"/></visual>
    <visual><origin xyz="-0.67 -0.57 -0.39"/><geometry><box size="0.04 0.04 0.72"/></geometry><material name="wood"/></visual>
    <visual><origin xyz="-0.67 0.57 -0.39"/><geometry><box size="0.04 0.04 0.72"/></geometry><material name="wood"/></visual>
  </link>
  <!-- The floor, 75 cm below the top: what falls off the table lands somewhere. -->
  <link name="floor">
    <collision name="floor">
      <origin xyz="-0.35 0 -0.775"/>
      <geometry><box size="3.0 3.0 0.05"/></geometry>
    </collision>
  </link>
  <joint name="floor_under_table" type="fixed">
    <parent link="table_top"/>
    <child link="floor"/>
  </joint>
</robot>
