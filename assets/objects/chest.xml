<!--
  A chest of three drawers (bottom, middle, top), about 0.8 x the RLBench chest. Frame: origin on
  the table under the chest centre, +x out of the drawer faces (the pull direction), z up.
  The chest root is a mocap body: tasks place and rotate it per episode through mjData
  (mocap_pos/mocap_quat), so one compiled model serves every seed and the pose is part of the
  saved state. Drawers slide on joints (0 .. 0.24 m) and never touch the frame, so they move only
  when the gripper pulls or pushes them. Handles are vertical pull tabs grasped top-down (the Panda
  cannot point its hand horizontally this low and this close to its base); they are staggered
  sideways so that the hand above one tab clears the tab of the drawer above.
  Regions (sites, group 5): drawer_<o>_region is the 0.24 x 0.24 x 0.06 m in-drawer success
  region (moves with the drawer); chest_top_region is the same size on the chest top.
  drawer_<o>_front and chest_top_front are the placement areas inside them that the hand can
  reach once the drawer is open (the rest lies under the drawer above or beyond the arm's reach).
-->
<mujoco>
  <asset>
    <material name="chest_mat" rgba="0.55 0.36 0.22 1"/>
    <material name="chest_front_mat" rgba="0.66 0.45 0.28 1"/>
    <material name="drawer_mat" rgba="0.60 0.42 0.27 1"/>
    <material name="handle_mat" rgba="0.75 0.75 0.78 1"/>
  </asset>
  <worldbody>
    <body name="chest" mocap="true" pos="0.48 0 0.752" quat="0 0 0 1">
      <geom name="chest_side_l" type="box" size="0.15 0.005 0.154" pos="0 0.165 0.227" material="chest_mat"/>
      <geom name="chest_side_r" type="box" size="0.15 0.005 0.154" pos="0 -0.165 0.227" material="chest_mat"/>
      <geom name="chest_back" type="box" size="0.005 0.16 0.154" pos="-0.145 0 0.227" material="chest_mat"/>
      <geom name="chest_top" type="box" size="0.15 0.17 0.005" pos="0 0 0.376" material="chest_mat"/>
      <geom name="chest_divider_1" type="box" size="0.14 0.16 0.003" pos="0 0 0.179" material="chest_mat"/>
      <geom name="chest_divider_2" type="box" size="0.14 0.16 0.003" pos="0 0 0.275" material="chest_mat"/>
      <geom name="chest_bottom" type="box" size="0.15 0.17 0.005" pos="0 0 0.078" material="chest_mat"/>
      <geom name="chest_leg_fl" type="box" size="0.015 0.015 0.0365" pos="0.13 0.15 0.0365" material="chest_mat"/>
      <geom name="chest_leg_fr" type="box" size="0.015 0.015 0.0365" pos="0.13 -0.15 0.0365" material="chest_mat"/>
      <geom name="chest_leg_bl" type="box" size="0.015 0.015 0.0365" pos="-0.13 0.15 0.0365" material="chest_mat"/>
      <geom name="chest_leg_br" type="box" size="0.015 0.015 0.0365" pos="-0.13 -0.15 0.0365" material="chest_mat"/>
      <site name="chest_top_region" type="box" pos="0 0 0.411" size="0.12 0.12 0.03" group="5" rgba="0 0 1 0.2"/>
      <!-- Placement area on the chest top: its front half, within the arm's top-down reach. -->
      <site name="chest_top_front" type="box" pos="0.04 0 0.411" size="0.06 0.12 0.03" group="5" rgba="0 0 1 0.2"/>
      <body name="drawer_bottom" pos="0 0 0.131">
        <joint name="drawer_bottom_joint" type="slide" axis="1 0 0" range="0 0.24" damping="3" frictionloss="0.3" armature="0.05"/>
        <geom name="drawer_bottom_floor" type="box" size="0.13 0.146 0.005" pos="-0.005 0 -0.035" mass="0.06" material="drawer_mat"/>
        <geom name="drawer_bottom_side_l" type="box" size="0.13 0.004 0.03" pos="-0.005 0.15 -0.01" mass="0.02" material="drawer_mat"/>
        <geom name="drawer_bottom_side_r" type="box" size="0.13 0.004 0.03" pos="-0.005 -0.15 -0.01" mass="0.02" material="drawer_mat"/>
        <geom name="drawer_bottom_back" type="box" size="0.005 0.146 0.03" pos="-0.13 0 -0.01" mass="0.015" material="drawer_mat"/>
        <geom name="drawer_bottom_front" type="box" size="0.005 0.158 0.044" pos="0.145 0 0" mass="0.04" material="chest_front_mat"/>
        <geom name="drawer_bottom_handle" type="box" size="0.035 0.006 0.015" pos="0.185 0.110 0" mass="0.01" material="handle_mat" friction="1.2 0.02 0.002"/>
        <site name="drawer_bottom_handle_site" pos="0.202 0.110 0" size="0.005" group="5"/>
        <site name="drawer_bottom_region" type="box" pos="-0.005 0 0" size="0.12 0.12 0.03" group="5" rgba="0 1 0 0.2"/>
        <site name="drawer_bottom_front" type="box" pos="0.06 0 0" size="0.035 0.09 0.03" group="5" rgba="0 1 0 0.2"/>
      </body>
      <body name="drawer_middle" pos="0 0 0.227">
        <joint name="drawer_middle_joint" type="slide" axis="1 0 0" range="0 0.24" damping="3" frictionloss="0.3" armature="0.05"/>
        <geom name="drawer_middle_floor" type="box" size="0.13 0.146 0.005" pos="-0.005 0 -0.035" mass="0.06" material="drawer_mat"/>
        <geom name="drawer_middle_side_l" type="box" size="0.13 0.004 0.03" pos="-0.005 0.15 -0.01" mass="0.02" material="drawer_mat"/>
        <geom name="drawer_middle_side_r" type="box" size="0.13 0.004 0.03" pos="-0.005 -0.15 -0.01" mass="0.02" material="drawer_mat"/>
        <geom name="drawer_middle_back" type="box" size="0.005 0.146 0.03" pos="-0.13 0 -0.01" mass="0.015" material="drawer_mat"/>
        <geom name="drawer_middle_front" type="box" size="0.005 0.158 0.044" pos="0.145 0 0" mass="0.04" material="chest_front_mat"/>
        <geom name="drawer_middle_handle" type="box" size="0.035 0.006 0.015" pos="0.185 0.000 0" mass="0.01" material="handle_mat" friction="1.2 0.02 0.002"/>
        <site name="drawer_middle_handle_site" pos="0.202 0.000 0" size="0.005" group="5"/>
        <site name="drawer_middle_region" type="box" pos="-0.005 0 0" size="0.12 0.12 0.03" group="5" rgba="0 1 0 0.2"/>
        <site name="drawer_middle_front" type="box" pos="0.06 0 0" size="0.035 0.09 0.03" group="5" rgba="0 1 0 0.2"/>
      </body>
      <body name="drawer_top" pos="0 0 0.323">
        <joint name="drawer_top_joint" type="slide" axis="1 0 0" range="0 0.24" damping="3" frictionloss="0.3" armature="0.05"/>
        <geom name="drawer_top_floor" type="box" size="0.13 0.146 0.005" pos="-0.005 0 -0.035" mass="0.06" material="drawer_mat"/>
        <geom name="drawer_top_side_l" type="box" size="0.13 0.004 0.03" pos="-0.005 0.15 -0.01" mass="0.02" material="drawer_mat"/>
        <geom name="drawer_top_side_r" type="box" size="0.13 0.004 0.03" pos="-0.005 -0.15 -0.01" mass="0.02" material="drawer_mat"/>
        <geom name="drawer_top_back" type="box" size="0.005 0.146 0.03" pos="-0.13 0 -0.01" mass="0.015" material="drawer_mat"/>
        <geom name="drawer_top_front" type="box" size="0.005 0.158 0.044" pos="0.145 0 0" mass="0.04" material="chest_front_mat"/>
        <geom name="drawer_top_handle" type="box" size="0.035 0.006 0.015" pos="0.185 -0.110 0" mass="0.01" material="handle_mat" friction="1.2 0.02 0.002"/>
        <site name="drawer_top_handle_site" pos="0.202 -0.110 0" size="0.005" group="5"/>
        <site name="drawer_top_region" type="box" pos="-0.005 0 0" size="0.12 0.12 0.03" group="5" rgba="0 1 0 0.2"/>
        <site name="drawer_top_front" type="box" pos="0.06 0 0" size="0.035 0.09 0.03" group="5" rgba="0 1 0 0.2"/>
      </body>
    </body>
  </worldbody>
  <!-- The drawers ride on their joints (the rails); the frame never touches them. -->
  <contact>
    <exclude body1="chest" body2="drawer_bottom"/>
    <exclude body1="chest" body2="drawer_middle"/>
    <exclude body1="chest" body2="drawer_top"/>
  </contact>
</mujoco>
