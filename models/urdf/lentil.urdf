<?xml version="1.0"?>
<!-- One lentil: a disc 5 mm across and 2 mm thick, 60 mg (a brown lentil weighs 50-70 mg).
     Point contact (rigid) with the table, the bin and the sponge. -->
<robot name="lentil" xmlns:drake="http://drake.mit.edu">
  <material name="lentil"><color rgba="0.62 0.40 0.18 1"/></material>
  <link name="lentil">
    <inertial>
      <mass value="6.0e-5"/>
      <!-- Solid cylinder r = 2.5 mm, h = 2 mm: Ixx = Iyy = m(3r^2 + h^2)/12, Izz = m r^2 / 2. -->
      <inertia ixx="1.14e-10" iyy="1.14e-10" izz="1.875e-10" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.0025" length="0.002"/></geometry>
      <material name="lentil"/>
    </visual>
    <collision name="lentil">
      <geometry><cylinder radius="0.0025" length="0.002"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="0.4"/>
        <drake:mu_static value="0.4"/>
      </drake:proximity_properties>
    </collision>
  </link>
</robot>
