<!--
  A dustpan. Frame (mocap body `dustpan`, placed by tasks through mocap_pos/mocap_quat): origin on
  the table at the centre of the success region's footprint, +x into the dustpan (the direction
  dirt is swept in), +y across its mouth, z up.
  `dustpan_region` (group 5) is the 0.25 (across, y) x 0.15 (deep, x) x 0.05 m success region of
  DeCoBench; it starts 5 mm below the table so that anything lying on the floor is inside it.
  The floor is a 3 mm plate from the region's front edge (x = -0.075) to the back wall; in front of
  it a 25 mm ramp rises from below the table surface to the floor, so that dirt pushed by the broom
  slides onto the floor without meeting a step. Side walls (4 cm) and the back wall (6 cm) keep the
  dirt and the rubbish in; a short handle sticks out backwards.
  `dustpan_lip_site` marks the front (lowest) edge of the ramp; `dirt_spawn_region` is the patch
  in front of the mouth where the dirt starts (it moves with the dustpan).
-->
<mujoco>
  <asset>
    <material name="dustpan_mat" rgba="0.20 0.55 0.45 1"/>
    <material name="dustpan_handle_mat" rgba="0.15 0.40 0.33 1"/>
  </asset>
  <default>
    <default class="dustpan">
      <geom condim="3" friction="0.5 0.005 0.0001" material="dustpan_mat"/>
    </default>
  </default>
  <worldbody>
    <body name="dustpan" mocap="true" pos="0.2 -0.3 0.752" quat="0.70710678 0 0 -0.70710678" childclass="dustpan">
      <geom name="dustpan_floor" type="box" size="0.08 0.13 0.0015" pos="0.005 0 0.0015" mass="0.15"/>
      <!-- Top face from (x = -0.1, z = 0) to (x = -0.075, z = 0.003), slope 6.8 degrees; the rest of
           the plate lies below the table surface. -->
      <geom name="dustpan_ramp" type="box" size="0.01459 0.13 0.002" pos="-0.0892475 0 -0.000724" quat="0.99821762 0 -0.05967898 0" mass="0.02"/>
      <geom name="dustpan_side_l" type="box" size="0.08 0.004 0.02" pos="0.005 0.134 0.02" mass="0.06"/>
      <geom name="dustpan_side_r" type="box" size="0.08 0.004 0.02" pos="0.005 -0.134 0.02" mass="0.06"/>
      <geom name="dustpan_back" type="box" size="0.004 0.138 0.03" pos="0.089 0 0.03" mass="0.08"/>
      <geom name="dustpan_handle" type="capsule" size="0.012" fromto="0.095 0 0.045 0.17 0 0.085" mass="0.05" material="dustpan_handle_mat"/>
      <site name="dustpan_region" type="box" pos="0 0 0.02" size="0.075 0.125 0.025" group="5" rgba="0 1 0 0.2"/>
      <site name="dustpan_lip_site" pos="-0.1 0 0" size="0.005" group="5" rgba="0 1 0 0.5"/>
      <!-- Where dirt is scattered: a 10 x 7 cm patch 17-27 cm in front of the region centre, on the
           table (a task placing 1 cm cubes here gets them resting with a 1 mm drop). -->
      <site name="dirt_spawn_region" type="box" pos="-0.22 0 0.005" size="0.05 0.035 0.005" group="5" rgba="0.5 0.3 0.1 0.3"/>
    </body>
  </worldbody>
</mujoco>
