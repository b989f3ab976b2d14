<?xml version="1.0"?>
<!-- The garbage bin standing in the gap between the robot and the table, where swept lentils fall.
     Model frame: centre of the rim's top, axes as the robot root. Inside 6 cm (x) by 46 cm (y) by
     15 cm deep, 5 mm walls; the rim sits 1 cm below the table top so lentils drop in over the edge.
     The default scenario puts it at y = 0.18, so its inside runs to y = 0.41, 15 cm past the arm's reach
     on the right (y = 0.26): a sweep pushes lentils along the edge past the reach, and they fall in there. -->
<robot name="bin" xmlns:drake="http://drake.mit.edu">
  <material name="grey"><color rgba="0.35 0.37 0.40 1"/></material>
  <link name="bin">
    <!-- The bottom is 3 cm thick below the inside, so a falling lentil (1.7 m/s after 15 cm, 3.4 mm a
         2 ms step) cannot pass through it between two steps. -->
    <visual><origin xyz="0 0 -0.165"/><geometry><box size="0.07 0.47 0.03"/></geometry><material name="grey"/></visual>
    <collision name="bottom"><origin xyz="0 0 -0.165"/><geometry><box size="0.07 0.47 0.03"/></geometry></collision>
    <visual><origin xyz="-0.0325 0 -0.075"/><geometry><box size="0.005 0.47 0.15"/></geometry><material name="grey"/></visual>
    <collision name="wall_table_side"><origin xyz="-0.0325 0 -0.075"/><geometry><box size="0.005 0.47 0.15"/></geometry></collision>
    <visual><origin xyz="0.0325 0 -0.075"/><geometry><box size="0.005 0.47 0.15"/></geometry><material name="grey"/></visual>
    <collision name="wall_robot_side"><origin xyz="0.0325 0 -0.075"/><geometry><box size="0.005 0.47 0.15"/></geometry></collision>
    <visual><origin xyz="0 -0.2325 -0.075"/><geometry><box size="0.06 0.005 0.15"/></geometry><material name="grey"/></visual>
    <collision name="wall_left"><origin xyz="0 -0.2325 -0.075"/><geometry><box size="0.06 0.005 0.15"/></geometry></collision>
    <visual><origin xyz="0 0.2325 -0.075"/><geometry><box size="0.06 0.005 0.15"/></geometry><material name="grey"/></visual>
    <collision name="wall_right"><origin xyz="0 0.2325 -0.075"/><geometry><box size="0.06 0.005 0.15"/></geometry></collision>
  </link>
</robot>
