<!-- Render test scene: a floor plane at z = 0, a 0.2 m cube centred at (0, 0, 0.1), a rotated box,
     and orientation markers (red sphere at +x, green sphere at +y). Camera "top" looks straight
     down from z = 1 (image right = world +x, image up = world +y). -->
<mujoco model="render_box_scene">
  <statistic extent="2" center="0 0 0.2"/>
  <visual>
    <global offwidth="640" offheight="480"/>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.5 0.5 0.5"/>
  </visual>
  <asset>
    <texture name="checker" type="2d" builtin="checker" rgb1="0.55 0.55 0.6" rgb2="0.35 0.35 0.4"
             width="64" height="64"/>
    <material name="floor" texture="checker" texrepeat="8 8"/>
  </asset>
  <worldbody>
    <light pos="0.3 0.3 2" dir="-0.1 -0.1 -1" diffuse="0.6 0.6 0.6"/>
    <geom name="floor" type="plane" size="2 2 0.1" material="floor"/>
    <body name="target">
      <geom name="target_box" type="box" pos="0 0 0.1" size="0.1 0.1 0.1" rgba="0.2 0.4 0.9 1"/>
    </body>
    <body name="tilted" pos="0.25 0.22 0.06" euler="0 0 30">
      <geom name="tilted_box" type="box" size="0.05 0.03 0.06" rgba="0.9 0.7 0.2 1"/>
    </body>
    <body name="markers">
      <geom name="marker_x" type="sphere" pos="0.3 -0.05 0.05" size="0.04" rgba="0.9 0.1 0.1 1"/>
      <geom name="marker_y" type="sphere" pos="-0.05 0.3 0.05" size="0.04" rgba="0.1 0.8 0.1 1"/>
    </body>
    <site name="debug_site" pos="0 0 0.25" size="0.03" rgba="1 0 1 1"/>
    <camera name="top" pos="0 0 1" fovy="45"/>
    <camera name="oblique" pos="0.7 -0.6 0.6" fovy="50"
            xyaxes="0.650791 0.759257 0 -0.361961 0.310253 0.879049"/>
  </worldbody>
</mujoco>
