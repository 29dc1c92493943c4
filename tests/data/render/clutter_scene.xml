<!-- Render timing/visual scene: floor, table, a 3-link arm with a wrist camera and 30 free
     objects (40 geoms in all), viewed by the RLBench cameras front, left_shoulder, right_shoulder
     and wrist. -->
<mujoco model="render_clutter_scene">
  <visual>
    <global offwidth="640" offheight="480"/>
  </visual>
  <asset>
    <texture name="checker" type="2d" builtin="checker" rgb1="0.6 0.6 0.62" rgb2="0.4 0.4 0.42"
             width="64" height="64"/>
    <material name="floor" texture="checker" texrepeat="10 10"/>
    <material name="wood" rgba="0.55 0.38 0.22 1"/>
  </asset>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" diffuse="0.7 0.7 0.7"/>
    <geom name="floor" type="plane" size="3 3 0.1" material="floor"/>
    <body name="table" pos="0 0 0">
      <geom name="table_top" type="box" pos="0 0 0.74" size="0.45 0.45 0.02" material="wood"/>
      <geom name="table_leg0" type="box" pos="0.4 0.4 0.36" size="0.03 0.03 0.36" material="wood"/>
      <geom name="table_leg1" type="box" pos="-0.4 0.4 0.36" size="0.03 0.03 0.36" material="wood"/>
      <geom name="table_leg2" type="box" pos="0.4 -0.4 0.36" size="0.03 0.03 0.36" material="wood"/>
      <geom name="table_leg3" type="box" pos="-0.4 -0.4 0.36" size="0.03 0.03 0.36" material="wood"/>
    </body>
    <body name="arm_base" pos="-0.55 0 0.76">
      <geom name="arm_base_geom" type="cylinder" size="0.06 0.05" rgba="0.9 0.9 0.9 1"/>
      <body name="arm_link1" pos="0 0 0.05">
        <joint name="arm_j1" axis="0 0 1" stiffness="500" damping="20"/>
        <geom name="arm_link1_geom" type="capsule" fromto="0 0 0 0 0 0.35" size="0.04"
              rgba="0.85 0.85 0.85 1"/>
        <body name="arm_link2" pos="0 0 0.35">
          <joint name="arm_j2" axis="0 1 0" stiffness="500" damping="20"/>
          <geom name="arm_link2_geom" type="capsule" fromto="0 0 0 0.3 0 0" size="0.035"
                rgba="0.85 0.85 0.85 1"/>
          <body name="arm_hand" pos="0.3 0 0">
            <joint name="arm_j3" axis="0 1 0" stiffness="500" damping="20"/>
            <geom name="arm_hand_geom" type="box" pos="0 0 -0.04" size="0.03 0.05 0.02"
                  rgba="0.3 0.3 0.3 1"/>
            <camera name="wrist" pos="0.04 0 -0.06" fovy="60" xyaxes="0 -1 0 1 0 0"/>
          </body>
        </body>
      </body>
    </body>
    <body name="obj00" pos="-0.250 -0.250 0.795" euler="0 0 0">
      <freejoint/>
      <geom name="obj00_geom" type="box" size="0.025 0.02 0.03" rgba="0.20 0.20 0.20 1"/>
    </body>
    <body name="obj01" pos="-0.250 -0.150 0.795" euler="0 0 23">
      <freejoint/>
      <geom name="obj01_geom" type="sphere" size="0.025" rgba="0.69 0.41 0.27 1"/>
    </body>
    <body name="obj02" pos="-0.250 -0.050 0.795" euler="0 0 46">
      <freejoint/>
      <geom name="obj02_geom" type="cylinder" size="0.02 0.03" rgba="0.48 0.62 0.34 1"/>
    </body>
    <body name="obj03" pos="-0.250 0.050 0.795" euler="0 0 69">
      <freejoint/>
      <geom name="obj03_geom" type="capsule" size="0.015 0.02" rgba="0.27 0.83 0.41 1"/>
    </body>
    <body name="obj04" pos="-0.250 0.150 0.795" euler="0 0 2">
      <freejoint/>
      <geom name="obj04_geom" type="ellipsoid" size="0.03 0.02 0.025" rgba="0.76 0.34 0.48 1"/>
    </body>
    <body name="obj05" pos="-0.250 0.250 0.795" euler="0 0 25">
      <freejoint/>
      <geom name="obj05_geom" type="box" size="0.025 0.02 0.03" rgba="0.55 0.55 0.55 1"/>
    </body>
    <body name="obj06" pos="-0.150 -0.250 0.795" euler="0 0 37">
      <freejoint/>
      <geom name="obj06_geom" type="sphere" size="0.025" rgba="0.34 0.76 0.62 1"/>
    </body>
    <body name="obj07" pos="-0.150 -0.150 0.795" euler="0 0 60">
      <freejoint/>
      <geom name="obj07_geom" type="cylinder" size="0.02 0.03" rgba="0.83 0.27 0.69 1"/>
    </body>
    <body name="obj08" pos="-0.150 -0.050 0.795" euler="0 0 83">
      <freejoint/>
      <geom name="obj08_geom" type="capsule" size="0.015 0.02" rgba="0.62 0.48 0.76 1"/>
    </body>
    <body name="obj09" pos="-0.150 0.050 0.795" euler="0 0 16">
      <freejoint/>
      <geom name="obj09_geom" type="ellipsoid" size="0.03 0.02 0.025" rgba="0.41 0.69 0.83 1"/>
    </body>
    <body name="obj10" pos="-0.150 0.150 0.795" euler="0 0 39">
      <freejoint/>
      <geom name="obj10_geom" type="box" size="0.025 0.02 0.03" rgba="0.20 0.20 0.20 1"/>
    </body>
    <body name="obj11" pos="-0.150 0.250 0.795" euler="0 0 62">
      <freejoint/>
      <geom name="obj11_geom" type="sphere" size="0.025" rgba="0.69 0.41 0.27 1"/>
    </body>
    <body name="obj12" pos="-0.050 -0.250 0.795" euler="0 0 74">
      <freejoint/>
      <geom name="obj12_geom" type="cylinder" size="0.02 0.03" rgba="0.48 0.62 0.34 1"/>
    </body>
    <body name="obj13" pos="-0.050 -0.150 0.795" euler="0 0 7">
      <freejoint/>
      <geom name="obj13_geom" type="capsule" size="0.015 0.02" rgba="0.27 0.83 0.41 1"/>
    </body>
    <body name="obj14" pos="-0.050 -0.050 0.795" euler="0 0 30">
      <freejoint/>
      <geom name="obj14_geom" type="ellipsoid" size="0.03 0.02 0.025" rgba="0.76 0.34 0.48 1"/>
    </body>
    <body name="obj15" pos="-0.050 0.050 0.795" euler="0 0 53">
      <freejoint/>
      <geom name="obj15_geom" type="box" size="0.025 0.02 0.03" rgba="0.55 0.55 0.55 1"/>
    </body>
    <body name="obj16" pos="-0.050 0.150 0.795" euler="0 0 76">
      <freejoint/>
      <geom name="obj16_geom" type="sphere" size="0.025" rgba="0.34 0.76 0.62 1"/>
    </body>
    <body name="obj17" pos="-0.050 0.250 0.795" euler="0 0 9">
      <freejoint/>
      <geom name="obj17_geom" type="cylinder" size="0.02 0.03" rgba="0.83 0.27 0.69 1"/>
    </body>
    <body name="obj18" pos="0.050 -0.250 0.795" euler="0 0 21">
      <freejoint/>
      <geom name="obj18_geom" type="capsule" size="0.015 0.02" rgba="0.62 0.48 0.76 1"/>
    </body>
    <body name="obj19" pos="0.050 -0.150 0.795" euler="0 0 44">
      <freejoint/>
      <geom name="obj19_geom" type="ellipsoid" size="0.03 0.02 0.025" rgba="0.41 0.69 0.83 1"/>
    </body>
    <body name="obj20" pos="0.050 -0.050 0.795" euler="0 0 67">
      <freejoint/>
      <geom name="obj20_geom" type="box" size="0.025 0.02 0.03" rgba="0.20 0.20 0.20 1"/>
    </body>
    <body name="obj21" pos="0.050 0.050 0.795" euler="0 0 0">
      <freejoint/>
      <geom name="obj21_geom" type="sphere" size="0.025" rgba="0.69 0.41 0.27 1"/>
    </body>
    <body name="obj22" pos="0.050 0.150 0.795" euler="0 0 23">
      <freejoint/>
      <geom name="obj22_geom" type="cylinder" size="0.02 0.03" rgba="0.48 0.62 0.34 1"/>
    </body>
    <body name="obj23" pos="0.050 0.250 0.795" euler="0 0 46">
      <freejoint/>
      <geom name="obj23_geom" type="capsule" size="0.015 0.02" rgba="0.27 0.83 0.41 1"/>
    </body>
    <body name="obj24" pos="0.150 -0.250 0.795" euler="0 0 58">
      <freejoint/>
      <geom name="obj24_geom" type="ellipsoid" size="0.03 0.02 0.025" rgba="0.76 0.34 0.48 1"/>
    </body>
    <body name="obj25" pos="0.150 -0.150 0.795" euler="0 0 81">
      <freejoint/>
      <geom name="obj25_geom" type="box" size="0.025 0.02 0.03" rgba="0.55 0.55 0.55 1"/>
    </body>
    <body name="obj26" pos="0.150 -0.050 0.795" euler="0 0 14">
      <freejoint/>
      <geom name="obj26_geom" type="sphere" size="0.025" rgba="0.34 0.76 0.62 1"/>
    </body>
    <body name="obj27" pos="0.150 0.050 0.795" euler="0 0 37">
      <freejoint/>
      <geom name="obj27_geom" type="cylinder" size="0.02 0.03" rgba="0.83 0.27 0.69 1"/>
    </body>
    <body name="obj28" pos="0.150 0.150 0.795" euler="0 0 60">
      <freejoint/>
      <geom name="obj28_geom" type="capsule" size="0.015 0.02" rgba="0.62 0.48 0.76 1"/>
    </body>
    <body name="obj29" pos="0.150 0.250 0.795" euler="0 0 83">
      <freejoint/>
      <geom name="obj29_geom" type="ellipsoid" size="0.03 0.02 0.025" rgba="0.41 0.69 0.83 1"/>
    </body>
    <camera name="front" pos="1.2 0 1.6" fovy="50"
            xyaxes="0 1 0 -0.554700 0 0.832050"/>
    <camera name="left_shoulder" pos="0.2 0.9 1.66" fovy="50"
            xyaxes="-0.976187 0.216930 0 -0.131180 -0.590308 0.796447"/>
    <camera name="right_shoulder" pos="0.2 -0.9 1.66" fovy="50"
            xyaxes="0.976187 0.216930 0 -0.131180 0.590308 0.796447"/>
  </worldbody>
</mujoco>
