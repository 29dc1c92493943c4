<!-- Free objects of the drawer domain: two 3.2 cm / 33 g blocks of distinct colours and the
     strawberry jello box. Tasks place them (or park them off the table). -->
<mujoco>
  <default>
    <default class="block">
      <geom type="box" size="0.016 0.016 0.016" mass="0.033" condim="4" friction="1 0.01 0.001"/>
    </default>
  </default>
  <worldbody>
    <body name="block_a" pos="0.3 0.3 0.77">
      <freejoint name="block_a_joint"/>
      <geom name="block_a_geom" class="block" rgba="0.85 0.15 0.15 1"/>
    </body>
    <body name="block_b" pos="0.3 0.4 0.77">
      <freejoint name="block_b_joint"/>
      <geom name="block_b_geom" class="block" rgba="0.15 0.35 0.85 1"/>
    </body>
    <!-- The strawberry jello box (0.17 kg), lying flat: fits a drawer and the gripper's 8 cm. -->
    <body name="jello" pos="0.3 0.5 0.768">
      <freejoint name="jello_joint"/>
      <geom name="jello_geom" type="box" size="0.0425 0.03 0.016" mass="0.17" condim="4" friction="1 0.01 0.001" rgba="0.85 0.1 0.3 1"/>
    </body>
  </worldbody>
</mujoco>
