<!--
  Free objects of the rubbish domain.
  dirt_0 .. dirt_4: 1 cm cubes of 3 g. Priority 1 makes their own friction (0.5) govern their
  contacts with the table and the dustpan, so they slide rather than tumble when the broom pushes
  them (a cube pushed at up to its full height does not tip while the friction coefficient stays
  below 1).
  rubbish: a crumpled piece of paper of 0.42 kg (DeCoBench's mass), modelled as a 4.8 x 4.2 x 3.8 cm
  box (the first geom, used for contacts and grasping) with a few visual folds; it fits the
  gripper's 8 cm opening across either horizontal side.
  Tasks place these bodies (or park them off the table).
-->
<mujoco>
  <asset>
    <material name="dirt_mat" rgba="0.30 0.20 0.12 1"/>
    <material name="rubbish_mat" rgba="0.90 0.90 0.86 1"/>
    <material name="rubbish_fold_mat" rgba="0.80 0.80 0.76 1"/>
  </asset>
  <default>
    <default class="dirt">
      <geom type="box" size="0.005 0.005 0.005" mass="0.003" condim="3" friction="0.5 0.005 0.0001" priority="1" material="dirt_mat"/>
    </default>
    <default class="rubbish_fold">
      <geom type="box" contype="0" conaffinity="0" group="1" mass="0" material="rubbish_fold_mat"/>
    </default>
  </default>
  <worldbody>
    <body name="dirt_0" pos="0.225 -0.08 0.757">
      <freejoint name="dirt_0_joint"/>
      <geom name="dirt_0_geom" class="dirt"/>
    </body>
    <body name="dirt_1" pos="0.2 -0.03 0.757">
      <freejoint name="dirt_1_joint"/>
      <geom name="dirt_1_geom" class="dirt"/>
    </body>
    <body name="dirt_2" pos="0.175 -0.08 0.757">
      <freejoint name="dirt_2_joint"/>
      <geom name="dirt_2_geom" class="dirt"/>
    </body>
    <body name="dirt_3" pos="0.225 -0.03 0.757">
      <freejoint name="dirt_3_joint"/>
      <geom name="dirt_3_geom" class="dirt"/>
    </body>
    <body name="dirt_4" pos="0.175 -0.105 0.757">
      <freejoint name="dirt_4_joint"/>
      <geom name="dirt_4_geom" class="dirt"/>
    </body>
    <body name="rubbish" pos="0.42 0 0.771">
      <freejoint name="rubbish_joint"/>
      <geom name="rubbish_geom" type="box" size="0.024 0.021 0.019" mass="0.42" condim="4" friction="1 0.01 0.001" material="rubbish_mat"/>
      <geom name="rubbish_fold_0" class="rubbish_fold" size="0.02 0.016 0.012" pos="0.006 0.004 0.009" quat="0.95 0.2 0.15 0.18"/>
      <geom name="rubbish_fold_1" class="rubbish_fold" size="0.018 0.015 0.012" pos="-0.007 -0.004 -0.004" quat="0.93 -0.17 0.22 -0.25"/>
      <geom name="rubbish_fold_2" class="rubbish_fold" size="0.015 0.018 0.011" pos="0.003 -0.006 0.01" quat="0.9 0.1 -0.3 0.3"/>
    </body>
      <!-- Where tasks place the rubbish piece: in front of the robot, clear of the dustpan, the dirt
         patch and the broom holder, within top-down reach. -->
    <site name="rubbish_spawn_region" type="box" pos="0.405 0 0.777" size="0.045 0.08 0.025" group="5" rgba="0.6 0.6 0.2 0.2"/>
  </worldbody>
</mujoco>
