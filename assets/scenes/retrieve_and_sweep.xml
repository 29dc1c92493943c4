<!-- Cross-domain scene for retrieve_and_sweep: the cupboard domain's cupboard with the broom
     stored in it, and the rubbish domain's broom holder, dustpan and dirt on the table (the
     rubbish piece is parked by the task). Layout as in both domains: cupboard straight ahead at
     x ~ 0.6, holder front-left at (0.35, 0.24), dustpan front-right at (0.20, -0.30). -->
<mujoco model="retrieve_and_sweep">
  <include file="../common/physics.xml"/>
  <include file="../common/workspace.xml"/>
  <include file="../robot/panda.xml"/>
  <include file="../objects/cupboard.xml"/>
  <include file="../objects/broom.xml"/>
  <include file="../objects/dustpan.xml"/>
  <include file="../objects/rubbish.xml"/>
  <keyframe>
    <key name="home" qpos="0 0.1745 0 -0.8727 0 1.2217 0.7854 0.04 0.04  0.593 0 1.2535 1 0 0 0  0.225 -0.08 0.757 1 0 0 0  0.2 -0.03 0.757 1 0 0 0  0.175 -0.08 0.757 1 0 0 0  0.225 -0.03 0.757 1 0 0 0  0.175 -0.105 0.757 1 0 0 0  0.42 0 0.771 1 0 0 0"/>
  </keyframe>
</mujoco>
