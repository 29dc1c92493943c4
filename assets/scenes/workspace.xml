<!-- The bare workspace: Panda on the table, no task objects. -->
<mujoco model="workspace">
  <include file="../common/physics.xml"/>
  <include file="../common/workspace.xml"/>
  <include file="../robot/panda.xml"/>
  <keyframe>
    <key name="home" qpos="0 0.1745 0 -0.8727 0 1.2217 0.7854 0.04 0.04"/>
  </keyframe>
</mujoco>
