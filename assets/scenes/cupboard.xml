<!-- Cupboard domain: the cupboard (mocap fixture, default pose x 0.6 facing the robot) and the
     three groceries standing on the table. `grocery_table_spawn` (group 5) is the table area
     where tasks stand the groceries (body origins; x 0.05..0.35, y -0.3..0.3 m): in top-down reach
     and clear of the cupboard's legs for every cupboard pose in x [0.57, 0.63], y [-0.08, 0.08],
     yaw pi +- pi/12. Keep the groceries >= 0.15 m apart: the hand reaches 0.1 m along its finger
     axis, over the tall sugar box beside a short one. -->
<mujoco model="cupboard">
  <include file="../common/physics.xml"/>
  <include file="../common/workspace.xml"/>
  <include file="../robot/panda.xml"/>
  <include file="../objects/cupboard.xml"/>
  <include file="../objects/groceries.xml"/>
  <worldbody>
    <site name="grocery_table_spawn" type="box" pos="0.2 0 0.777" size="0.15 0.3 0.025" group="5" rgba="0 1 1 0.15"/>
  </worldbody>
  <keyframe>
    <key name="home" qpos="0 0.1745 0 -0.8727 0 1.2217 0.7854 0.04 0.04  0.2 -0.2 0.7625 1 0 0 0  0.2 0 0.7625 1 0 0 0  0.2 0.2 0.7625 1 0 0 0"/>
  </keyframe>
</mujoco>
