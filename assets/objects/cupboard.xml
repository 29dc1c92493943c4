<!--
  The cupboard: an open-front cabinet (one compartment) on four slim legs, its floor (the shelf)
  0.50 m above the table. Frame: origin on the table under the cabinet centre, +x out of the
  opening (towards the robot when the body is turned by yaw = pi), z up.
  The cupboard root is a mocap body: tasks place and rotate it per episode through mjData
  (mocap_pos/mocap_quat), so one compiled model serves every seed and the pose is part of the
  saved state. Nothing in it moves; its geoms collide with the robot and the groceries.

  Layout (the original's shelf is about 0.6 m above the task root, straight ahead of the robot):
  measured with robot::Kinematics::Solve and the collision world, the Panda's hand pointing
  horizontally forward reaches TCP heights 0.3-0.65 m above the table out to world x ~ 0.6 m
  (with wrist configurations far from joint 5 = 0), so the cabinet stays straight ahead, opening
  towards the robot, at x ~ 0.57-0.63 (opening plane ~0.15 m nearer the robot), and the shelf at
  0.50 m puts the in-cupboard grasps (TCP ~0.045 m above the shelf, ~0.08 m inside the opening)
  inside that band. The height also keeps the table visible to the front camera under the
  cabinet: lower cabinets hide the groceries on the table from it, and a cabinet beside the robot
  fills a shoulder camera's view. No fixed camera sees into the cabinet (as in the original,
  whose front camera faces its back); the wrist camera does.

  Interior: 0.28 deep (x -0.13 .. 0.15) x 0.46 wide (y +-0.23) x 0.28 tall (z 0.50 .. 0.78); wider
  than the 0.36 m region so that the 0.2 m wide hand fits beside a box in an outer slot.
  Sites (group 5):
    cupboard_region       the 0.24 x 0.36 x 0.24 m in-cupboard success region, from the opening
                          plane inwards, resting on the shelf;
    cupboard_opening      centre of the opening, on the shelf (x = opening plane), for skills;
    cupboard_spot_<g>     initial-state placement sites for the three groceries lying in the
                          cupboard as the original stores them (top face towards the opening,
                          long side vertical; lateral slots sugar -0.11, jello 0, spam +0.11 m: the
                          original spaces them 0.08 m, too close for the open fingers, which
                          reach 0.062 m to each side of the TCP).
                          Each site is turned so that its z axis points out of the opening and
                          its x axis up: a task that places grocery <g> "resting on the region's
                          bottom face" with yaw 0 and margin 0.001 puts the grocery's base face on
                          the site's inner face (1 mm off), its top face 0.045 m inside the
                          opening, resting on the shelf; the 0.006 m lateral half-size leaves
                          5 mm of lateral jitter.
    cupboard_spot_broom   the same for the broom of assets/objects/broom.xml (scene
                          cupboard_broom), standing on its head on the shelf (see there).
-->
<mujoco>
  <asset>
    <material name="cupboard_mat" rgba="0.86 0.84 0.80 1"/>
    <material name="cupboard_inner_mat" rgba="0.74 0.70 0.64 1"/>
    <material name="cupboard_leg_mat" rgba="0.35 0.33 0.31 1"/>
  </asset>
  <worldbody>
    <body name="cupboard" mocap="true" pos="0.6 0 0.752" quat="0 0 0 1">
      <geom name="cupboard_shelf" type="box" size="0.15 0.25 0.01" pos="0 0 0.49" material="cupboard_inner_mat"/>
      <geom name="cupboard_roof" type="box" size="0.15 0.25 0.01" pos="0 0 0.79" material="cupboard_mat"/>
      <geom name="cupboard_side_l" type="box" size="0.15 0.01 0.14" pos="0 0.24 0.64" material="cupboard_mat"/>
      <geom name="cupboard_side_r" type="box" size="0.15 0.01 0.14" pos="0 -0.24 0.64" material="cupboard_mat"/>
      <geom name="cupboard_back" type="box" size="0.01 0.23 0.14" pos="-0.14 0 0.64" material="cupboard_mat"/>
      <geom name="cupboard_leg_fl" type="box" size="0.0125 0.0125 0.24" pos="0.09 0.22 0.24" material="cupboard_leg_mat"/>
      <geom name="cupboard_leg_fr" type="box" size="0.0125 0.0125 0.24" pos="0.09 -0.22 0.24" material="cupboard_leg_mat"/>
      <geom name="cupboard_leg_bl" type="box" size="0.0125 0.0125 0.24" pos="-0.13 0.22 0.24" material="cupboard_leg_mat"/>
      <geom name="cupboard_leg_br" type="box" size="0.0125 0.0125 0.24" pos="-0.13 -0.22 0.24" material="cupboard_leg_mat"/>
      <site name="cupboard_region" type="box" pos="0.03 0 0.62" size="0.12 0.18 0.12" group="5" rgba="0 1 0 0.2"/>
      <site name="cupboard_opening" pos="0.15 0 0.50" size="0.005" group="5"/>
      <!-- Placement sites: z out of the opening, x up (quat: half-turn about (1, 0, 1)/sqrt 2).
           Inner face at depth 0.045 + grocery height from the opening; centre height = shelf +
           half the grocery's long side + 1 mm. -->
      <site name="cupboard_spot_strawberry_jello" type="box" quat="0 0.70710678 0 0.70710678"
            pos="0.0410 0 0.5455" size="0.001 0.006 0.01" group="5" rgba="1 0 1 0.3"/>
      <site name="cupboard_spot_spam" type="box" quat="0 0.70710678 0 0.70710678"
            pos="0.0320 0.11 0.5495" size="0.001 0.006 0.01" group="5" rgba="1 0 1 0.3"/>
      <site name="cupboard_spot_sugar" type="box" quat="0 0.70710678 0 0.70710678"
            pos="-0.0610 -0.11 0.5455" size="0.001 0.006 0.01" group="5" rgba="1 0 1 0.3"/>
      <!-- The broom (assets/objects/broom.xml) stands on its head on the shelf facing into the
           cupboard (site x = -cupboard x), its handle leaning towards the opening: the grip centre
           0.055 m inside the opening, 0.198 m above the shelf; placed with yaw 0, margin 0.001. -->
      <site name="cupboard_spot_broom" type="box" quat="0 0 0 1" pos="0.007 0 0.5015"
            size="0.001 0.006 0.0015" group="5" rgba="1 0 1 0.3"/>
    </body>
  </worldbody>
</mujoco>
