<?xml version="1.0"?>
<!-- One lentil: a disc 5 mm across and 2 mm thick, 60 mg (a brown lentil weighs 50-70 mg).
     Drawn as a cylinder; it touches the world through three 1 mm spheres on a 1.5 mm ring (the disc's
     5 mm footprint, its 2 mm thickness), point contact with the table, the bin, the sponge and other
     lentils. A cylinder collides through one point only and rocked on its rim without end (measured: 8
     rad/s of chatter at rest); the tripod rests still. The stiffness, 2000 N/m, sinks a resting lentil by
     0.3 micrometres and one under the pressed sponge by a fraction of a millimetre. -->
<robot name="lentil" xmlns:drake="http://drake.mit.edu">
  <material name="lentil"><color rgba="0.62 0.40 0.18 1"/></material>
  <link name="lentil">
    <inertial>
      <mass value="6.0e-5"/>
      <!-- A solid cylinder r = 2.5 mm, h = 2 mm has Ixx = Iyy = m(3r^2 + h^2)/12 = 1.14e-10, Izz = m r^2 / 2
           = 1.9e-10 kg m^2. Here the three are equal, at their mean: the discrete plant integrates the
           gyroscopic torque w x (I w) explicitly, and for a disc spinning about a tilted axis that gains
           energy at every 2 ms step (a lentil spun by the sponge went from 340 to 2300 rad/s in flight
           and its quaternion overflowed; tests/test_models.py). An isotropic body has no gyroscopic
           torque, and a lentil's precession does not matter to where it is swept. -->
      <inertia ixx="1.4e-10" iyy="1.4e-10" izz="1.4e-10" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <geometry><cylinder radius="0.0025" length="0.002"/></geometry>
      <material name="lentil"/>
    </visual>
    <collision name="lentil_0">
      <origin xyz="0.00150 0.00000 0"/>
      <geometry><sphere radius="0.001"/></geometry>
      <drake:proximity_properties>
        <drake:point_contact_stiffness value="2000"/>
        <drake:hunt_crossley_dissipation value="5"/>
        <drake:mu_dynamic value="0.4"/>
        <drake:mu_static value="0.4"/>
      </drake:proximity_properties>
    </collision>
    <collision name="lentil_1">
      <origin xyz="-0.00075 0.00130 0"/>
      <geometry><sphere radius="0.001"/></geometry>
      <drake:proximity_properties>
        <drake:point_contact_stiffness value="2000"/>
        <drake:hunt_crossley_dissipation value="5"/>
        <drake:mu_dynamic value="0.4"/>
        <drake:mu_static value="0.4"/>
      </drake:proximity_properties>
    </collision>
    <collision name="lentil_2">
      <origin xyz="-0.00075 -0.00130 0"/>
      <geometry><sphere radius="0.001"/></geometry>
      <drake:proximity_properties>
        <drake:point_contact_stiffness value="2000"/>
        <drake:hunt_crossley_dissipation value="5"/>
        <drake:mu_dynamic value="0.4"/>
        <drake:mu_static value="0.4"/>
      </drake:proximity_properties>
    </collision>
  </link>
</robot>
