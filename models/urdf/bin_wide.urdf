<?xml version="1.0"?>
<!-- The garbage bin of the whole table, for two arms: the bin of bin.urdf (6 cm inside in x, 15 cm deep,
     5 mm walls, its rim 1 cm below the table top) made 82 cm long in y, so that centred at y = 0 its inside
     runs from y = -0.41 to 0.41: 15 cm past either arm's reach along the table's edge (y = ±0.26), where
     each arm's sweeps push the lentils over the edge. Model frame: centre of the rim's top, axes as the
     robot root. -->
<robot name="bin_wide" xmlns:drake="http://drake.mit.edu">
  <material name="grey"><color rgba="0.35 0.37 0.40 1"/></material>
  <link name="bin">
    <!-- The bottom is 3 cm thick below the inside, so a falling lentil (1.7 m/s after 15 cm, 3.4 mm a
         2 ms step) cannot pass through it between two steps. -->
    <visual><origin xyz="0 0 -0.165"/><geometry><box size="0.07 0.83 0.03"/></geometry><material name="grey"/></visual>
    <collision name="bottom"><origin xyz="0 0 -0.165"/><geometry><box size="0.07 0.83 0.03"/></geometry></collision>
    <visual><origin xyz="-0.0325 0 -0.075"/><geometry><box size="0.005 0.83 0.15"/></geometry><material name="grey"/></visual>
    <collision name="wall_table_side"><origin xyz="-0.0325 0 -0.075"/><geometry><box size="0.005 0.83 0.15"/></geometry></collision>
    <visual><origin xyz="0.0325 0 -0.075"/><geometry><box size="0.005 0.83 0.15"/></geometry><material name="grey"/></visual>
    <collision name="wall_robot_side"><origin xyz="0.0325 0 -0.075"/><geometry><box size="0.005 0.83 0.15"/></geometry></collision>
    <visual><origin xyz="0 -0.4125 -0.075"/><geometry><box size="0.06 0.005 0.15"/></geometry><material name="grey"/></visual>
    <collision name="wall_left"><origin xyz="0 -0.4125 -0.075"/><geometry><box size="0.06 0.005 0.15"/></geometry></collision>
    <visual><origin xyz="0 0.4125 -0.075"/><geometry><box size="0.06 0.005 0.15"/></geometry><material name="grey"/></visual>
    <collision name="wall_right"><origin xyz="0 0.4125 -0.075"/><geometry><box size="0.06 0.005 0.15"/></geometry></collision>
  </link>
</robot>
