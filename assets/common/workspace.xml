<!-- The table, floor, lights and the three fixed RLBench-style cameras shared by every domain.
     Table top is at z = 0.752 m as in RLBench; the robot base stands on it at x = -0.3 m. -->
<mujoco>
  <asset>
    <texture name="floor_tex" type="2d" builtin="checker" rgb1="0.55 0.55 0.58" rgb2="0.48 0.48 0.5" width="64" height="64"/>
    <material name="floor_mat" texture="floor_tex" texrepeat="6 6"/>
    <material name="table_mat" rgba="0.72 0.58 0.42 1"/>
  </asset>
  <worldbody>
    <light name="top_light" pos="0.3 0 2.6" dir="0 0 -1" diffuse="0.5 0.5 0.5" castshadow="false"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="floor_mat"/>
    <body name="table">
      <geom name="table_top" type="box" size="0.65 0.8 0.025" pos="0.2 0 0.727" material="table_mat"/>
      <site name="table_region" type="box" pos="0.25 0 0.777" size="0.25 0.4 0.025" group="5" rgba="1 1 0 0.15"/>
      <geom name="table_leg_base" type="box" size="0.5 0.6 0.35" pos="0.2 0 0.35" rgba="0.45 0.36 0.27 1"/>
    </body>
    <camera name="front" pos="1.35 0 1.58" xyaxes="0 1 0 -0.4527 0 0.8917" fovy="50"/>
    <camera name="left_shoulder" pos="-0.15 0.6 1.6" xyaxes="-0.7926 -0.6097 0 0.4258 -0.5535 0.7158" fovy="45"/>
    <camera name="right_shoulder" pos="-0.15 -0.6 1.6" xyaxes="0.7926 -0.6097 0 0.4258 0.5535 0.7158" fovy="45"/>
  </worldbody>
</mujoco>
