<?xml version="1.0"?>
<!-- The cleaning tool of the paper: a white-board eraser sponge, 6 x 13 x 5 cm (height, width, depth),
     on a rigid 3D-printed support fixed to the right palm. Model frame = r_hand_dh_frame (iKin): +x to
     the fingers, +z the palm normal, palm surface 4 mm below the origin on the -z side. The sponge hangs
     on the palm side (+z), its 13 cm width across the hand (y), centred under the palm (x = -3 cm), so
     that with the palm down its 13 x 5 cm face lies flat on the table. The compliant properties below
     are defaults; the scenario's `contact` section sets the values used (and says why). -->
<robot name="sponge_tool" xmlns:drake="http://drake.mit.edu">
  <material name="printed"><color rgba="0.95 0.55 0.10 1"/></material>
  <material name="sponge"><color rgba="0.20 0.45 0.85 1"/></material>
  <link name="tool_base">
    <!-- The support plate, PLA: 5 x 8 x 1.6 cm, about 40 g. Visual only: it never meets the table. -->
    <inertial>
      <origin xyz="-0.03 0 0.004"/>
      <mass value="0.04"/>
      <inertia ixx="2.2e-5" iyy="9.2e-6" izz="2.97e-5" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <origin xyz="-0.03 0 0.004"/>
      <geometry><box size="0.05 0.08 0.016"/></geometry>
      <material name="printed"/>
    </visual>
  </link>
  <link name="sponge">
    <!-- Foam, about 30 g (390 cm^3 at ~75 kg/m^3). -->
    <inertial>
      <mass value="0.03"/>
      <inertia ixx="5.13e-5" iyy="1.53e-5" izz="4.85e-5" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual>
      <geometry><box size="0.05 0.13 0.06"/></geometry>
      <material name="sponge"/>
    </visual>
    <collision name="sponge">
      <geometry><box size="0.05 0.13 0.06"/></geometry>
      <drake:proximity_properties>
        <drake:compliant_hydroelastic/>
        <drake:hydroelastic_modulus value="1.0e4"/>
        <drake:hunt_crossley_dissipation value="5.0"/>
        <!-- Against point-contact bodies (lentils): a 5 mm disc pressed into a 10 kPa foam, E·d / 3 per
             contact sphere (icub_drake.station.foam_point_stiffness, which sets it from the modulus). -->
        <drake:point_contact_stiffness value="16.7"/>
        <drake:mu_dynamic value="1.0"/>
        <drake:mu_static value="1.0"/>
      </drake:proximity_properties>
    </collision>
  </link>
  <joint name="sponge_glued" type="fixed">
    <parent link="tool_base"/>
    <child link="sponge"/>
    <origin xyz="-0.03 0 0.042"/>
  </joint>
  <!-- The centre of the sponge's working face: the point that follows the planned path on the table. -->
  <frame name="sponge_face" link="sponge" xyz="0 0 0.03" rpy="0 0 0"/>
</robot>
