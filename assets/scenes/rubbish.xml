<!-- Rubbish-cleanup domain: the broom in its holder, the dustpan, five dirt pieces and the rubbish.
     Default layout (world): holder at (0.35, 0.24), the broom leaning back towards the robot; dustpan
     region centred at (0.20, -0.30) with its mouth facing +y (dirt is swept along -y); the dirt in a
     patch 0.195-0.27 m in front of the region centre; the rubbish at (0.42, 0.0). Tasks move the
     holder and the dustpan (mocap fixtures) and place the free bodies. -->
<mujoco model="rubbish">
  <include file="../common/physics.xml"/>
  <include file="../common/workspace.xml"/>
  <include file="../robot/panda.xml"/>
  <include file="../objects/broom.xml"/>
  <include file="../objects/dustpan.xml"/>
  <include file="../objects/rubbish.xml"/>
  <keyframe>
    <key name="home" qpos="0 0.1745 0 -0.8727 0 1.2217 0.7854 0.04 0.04  0.35 0.24 0.7645 1 0 0 0  0.225 -0.08 0.757 1 0 0 0  0.2 -0.03 0.757 1 0 0 0  0.175 -0.08 0.757 1 0 0 0  0.225 -0.03 0.757 1 0 0 0  0.175 -0.105 0.757 1 0 0 0  0.42 0 0.771 1 0 0 0"/>
  </keyframe>
</mujoco>
