<!-- Test scene: the workspace with a 3 cm / 33 g block and a 0.4 kg box on the table. -->
<mujoco model="grasp_objects">
  <include file="../../../assets/common/physics.xml"/>
  <include file="../../../assets/common/workspace.xml"/>
  <include file="../../../assets/robot/panda.xml"/>
  <worldbody>
    <body name="block" pos="0.25 0 0.768">
      <freejoint name="block_joint"/>
      <geom name="block_geom" type="box" size="0.016 0.016 0.016" mass="0.033" condim="4" friction="1 0.01 0.001" rgba="0.9 0.2 0.2 1"/>
    </body>
    <body name="box" pos="0.25 0.25 0.802">
      <freejoint name="box_joint"/>
      <geom name="box_geom" type="box" size="0.045 0.025 0.05" mass="0.4" condim="4" friction="1 0.01 0.001" rgba="0.2 0.4 0.9 1"/>
    </body>
  </worldbody>
  <keyframe>
    <key name="home" qpos="0 0.1745 0 -0.8727 0 1.2217 0.7854 0.04 0.04  0.25 0 0.768 1 0 0 0  0.25 0.25 0.802 1 0 0 0"/>
  </keyframe>
</mujoco>
