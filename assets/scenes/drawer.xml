<!-- Drawer domain: the chest of drawers, two blocks and the strawberry jello box. -->
<mujoco model="drawer">
  <include file="../common/physics.xml"/>
  <include file="../common/workspace.xml"/>
  <include file="../robot/panda.xml"/>
  <include file="../objects/chest.xml"/>
  <include file="../objects/blocks.xml"/>
  <keyframe>
    <key name="home" qpos="0 0.1745 0 -0.8727 0 1.2217 0.7854 0.04 0.04  0 0 0  0.3 0.3 0.77 1 0 0 0  0.3 0.4 0.77 1 0 0 0  0.3 0.5 0.768 1 0 0 0"/>
  </keyframe>
</mujoco>
