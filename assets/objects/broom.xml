<!--
  A small hand broom (0.12 kg) and its holder (2 kg).
  Broom frame (body `broom`, one free joint): origin at the centre of the head's bottom face,
  +x the sweeping direction (the head's pushing face), +y along the head's width, +z up when the
  broom stands on its head. The handle leans back (-x) 30 degrees from vertical, so the sweep tool
  axis is tilted 30 degrees as in DeCoBench, and the broom's rest pose in the holder is also its
  sweeping pose: head flat, pushing face vertical. The square grip at the top of the handle
  (3.0 x 2.5 cm, 6 cm long) is what the Panda's pads hold; `broom_grasp_site` is the TCP pose of
  that grasp (site z = approach axis, down the handle; site y = finger closing axis).
  Mass: head 0.10 kg, handle 0.012 kg, grip 0.008 kg; the centre of mass lies above the head, so the
  broom stands in the holder on its own.
  Holder frame (mocap body `broom_holder`, placed by tasks through mocap_pos/mocap_quat): origin
  on the table under the pocket centre, +x the broom's forward direction. The head sits in a pocket
  (3 mm clearance around the head, 1.5 cm walls) on a 1.2 cm base; `broom_holder_region`
  (group 5) is the box "broom in/above its holder" and `broom_holder_slot` the placement site for
  tasks (see below).
-->
<mujoco>
  <asset>
    <material name="broom_head_mat" rgba="0.92 0.72 0.12 1"/>
    <material name="broom_bristle_mat" rgba="0.35 0.22 0.10 1"/>
    <material name="broom_handle_mat" rgba="0.62 0.45 0.26 1"/>
    <material name="broom_grip_mat" rgba="0.15 0.35 0.75 1"/>
    <material name="broom_holder_mat" rgba="0.30 0.30 0.34 1"/>
  </asset>
  <default>
    <default class="broom">
      <geom condim="3" friction="0.8 0.01 0.001"/>
      <default class="broom_visual">
        <geom contype="0" conaffinity="0" group="1" mass="0"/>
      </default>
    </default>
    <default class="broom_holder">
      <geom condim="3" friction="0.5 0.005 0.0001" material="broom_holder_mat"/>
    </default>
  </default>
  <worldbody>
    <body name="broom_holder" mocap="true" pos="0.35 0.24 0.752">
      <geom name="broom_holder_base" class="broom_holder" type="box" size="0.06 0.1 0.006" pos="0 0 0.006" mass="1.6"/>
      <geom name="broom_holder_front" class="broom_holder" type="box" size="0.004 0.081 0.0075" pos="0.027 0 0.0195" mass="0.1"/>
      <geom name="broom_holder_back" class="broom_holder" type="box" size="0.004 0.081 0.0075" pos="-0.027 0 0.0195" mass="0.1"/>
      <geom name="broom_holder_side_l" class="broom_holder" type="box" size="0.023 0.004 0.0075" pos="0 0.077 0.0195" mass="0.1"/>
      <geom name="broom_holder_side_r" class="broom_holder" type="box" size="0.023 0.004 0.0075" pos="0 -0.077 0.0195" mass="0.1"/>
      <!-- Success region "broom in/above its holder": the broom origin (head bottom) over the
           pocket, from 1 mm below the base top up to 10 cm above it. -->
      <site name="broom_holder_region" type="box" pos="0 0 0.061" size="0.03 0.08 0.05" group="5" rgba="1 0.5 0 0.2"/>
      <!-- Placement slot: a task that places the broom as an object in this site (yaw range 0,
           margin 0.001) gets it standing in the pocket, head on the base top, 1 mm drop. -->
      <site name="broom_holder_slot" type="box" pos="0 0 0.0125" size="0.003 0.003 0.0015" group="5" rgba="1 0.5 0 0.5"/>
    </body>

    <body name="broom" pos="0.35 0.24 0.7645" childclass="broom">
      <freejoint name="broom_joint"/>
      <!-- First geom: the head (its bottom face is the body's z = 0). Low friction and priority 1
           so that it slides over the table and into the holder pocket instead of catching. -->
      <geom name="broom_head" type="box" size="0.02 0.07 0.0125" pos="0 0 0.0125" mass="0.1"
            friction="0.3 0.005 0.0001" priority="1" material="broom_head_mat"/>
      <geom name="broom_handle" type="capsule" size="0.008" fromto="0.015 0 0.019804 -0.073 0 0.172224" mass="0.012" material="broom_handle_mat"/>
      <geom name="broom_grip" type="box" size="0.0125 0.015 0.03" pos="-0.088 0 0.198205" quat="0.96592583 0 -0.25881905 0" mass="0.008" material="broom_grip_mat"/>
      <geom name="broom_bristles" class="broom_visual" type="box" size="0.021 0.068 0.003" pos="0 0 0.0031" material="broom_bristle_mat"/>
      <site name="broom_grasp_site" pos="-0.088 0 0.198205" xyaxes="-0.8660254 0 -0.5 0 1 0" size="0.005" group="5" rgba="1 0 1 0.5"/>
      <site name="broom_head_site" pos="0 0 0.0125" size="0.005" group="5" rgba="1 0 1 0.5"/>
    </body>
  </worldbody>
</mujoco>
