<!-- Test scene: a wall on the table splits the workspace into a left and a right half. -->
<mujoco model="executor_wall">
  <include file="../../../assets/common/physics.xml"/>
  <include file="../../../assets/common/workspace.xml"/>
  <include file="../../../assets/robot/panda.xml"/>
  <worldbody>
    <geom name="wall" type="box" size="0.12 0.01 0.2" pos="0.35 0 0.952" rgba="0.8 0.3 0.3 1"/>
  </worldbody>
  <keyframe>
    <key name="home" qpos="0 0.1745 0 -0.8727 0 1.2217 0.7854 0.04 0.04"/>
  </keyframe>
</mujoco>
