<!-- Cross-domain scene for transfer_box: the chest of drawers and the cupboard side by side.
     The cupboard stands straight ahead of the robot as in the cupboard domain; the chest is turned
     about the robot's base axis to its right (polar angle -40 deg, 0.03 m nearer the base than in
     the drawer domain, drawer faces towards the base), so every drawer skill sees the chest exactly
     as in the drawer domain, rotated with joint 1. The cupboard's body is above the chest's top
     (shelf 0.50 m, chest 0.38 m) and its legs stay >= 0.1 m from the chest's corners.
     The groceries are the cupboard domain's (the strawberry jello stands upright in a drawer: its
     0.073 m height fits under the drawer above); the task parks the spam and the sugar. The keyframe places both mocap fixtures (mpos/mquat) clear of each
     other; tasks randomise them. -->
<mujoco model="transfer_box">
  <include file="../common/physics.xml"/>
  <include file="../common/workspace.xml"/>
  <include file="../robot/panda.xml"/>
  <include file="../objects/chest.xml"/>
  <include file="../objects/groceries.xml"/>
  <include file="../objects/cupboard.xml"/>
  <keyframe>
    <key name="home"
         qpos="0 0.1745 0 -0.8727 0 1.2217 0.7854 0.04 0.04  0 0 0  0.2 0.2 0.7625 1 0 0 0  0.1 0.3 0.7625 1 0 0 0  0.2 0.4 0.7625 1 0 0 0"
         mpos="0.255 -0.465 0.752  0.6 0.03 0.752"
         mquat="0.3420 0 0 0.9397  0 0 0 1"/>
  </keyframe>
</mujoco>
