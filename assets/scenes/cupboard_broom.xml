<!-- Cupboard domain, broom variant (broom_out_of_cupboard): the cupboard (mocap fixture) with the
     broom standing in it on its head, facing into the cupboard, and the broom holder (mocap fixture)
     on the table. Default layout (world): cupboard at (0.6, 0) turned to face the robot, holder at
     (0.35, 0.24); tasks move both fixtures and place the broom (site cupboard_spot_broom). -->
<mujoco model="cupboard_broom">
  <include file="../common/physics.xml"/>
  <include file="../common/workspace.xml"/>
  <include file="../robot/panda.xml"/>
  <include file="../objects/cupboard.xml"/>
  <include file="../objects/broom.xml"/>
  <keyframe>
    <key name="home" qpos="0 0.1745 0 -0.8727 0 1.2217 0.7854 0.04 0.04  0.593 0 1.2535 1 0 0 0"/>
  </keyframe>
</mujoco>
