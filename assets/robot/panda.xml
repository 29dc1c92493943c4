<!--
  Franka Emika Panda built from primitive geoms. Link frames follow the modified-DH table of the
  Franka documentation (a, d, alpha per joint): a body's pos is (a, -d sin(alpha), d cos(alpha)) and
  its quat is RotX(alpha); every joint rotates about its body's z axis.
  Physics contacts: robot geoms have contype=1 conaffinity=0, so the arm never self-collides in the
  simulator (self-collision is the motion planner's job) but touches every scene geom.
  Actuators are PD servos (general: force = kp*ctrl - kp*q - kv*qdot); gravity is compensated by the
  controller (robot/controller.cc), not here.
-->
<mujoco model="panda">
  <compiler angle="radian" autolimits="true"/>
  <default>
    <default class="panda">
      <joint damping="0.5" armature="0.1"/>
      <geom contype="1" conaffinity="0" condim="3" friction="0.8 0.02 0.001" rgba="0.95 0.95 0.95 1"/>
      <general dyntype="none" biastype="affine"/>
      <default class="panda_dark">
        <geom rgba="0.25 0.25 0.27 1"/>
      </default>
      <default class="panda_finger">
        <joint type="slide" range="0 0.04" damping="0" armature="0.01"/>
        <geom type="box" rgba="0.2 0.2 0.2 1"/>
        <default class="panda_pad">
          <geom condim="4" friction="1.5 0.02 0.002" priority="1" solref="0.004 1"
                solimp="0.95 0.99 0.001" rgba="0.1 0.1 0.1 1"/>
        </default>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="panda_link0" pos="-0.3 0 0.752" childclass="panda">
      <geom name="panda_link0_base" type="cylinder" size="0.09 0.02" pos="-0.04 0 0.02" mass="2.0" class="panda_dark"/>
      <geom name="panda_link0_column" type="capsule" fromto="-0.03 0 0.05 0 0 0.10" size="0.07" mass="0.9"/>
      <body name="panda_link1" pos="0 0 0.333">
        <joint name="panda_joint1" range="-2.8973 2.8973"/>
        <geom name="panda_link1_geom" type="capsule" fromto="0 0 -0.19 0 0 -0.06" size="0.065" mass="2.74"/>
        <body name="panda_link2" quat="0.70710678 -0.70710678 0 0">
          <joint name="panda_joint2" range="-1.7628 1.7628"/>
          <geom name="panda_link2_hub" type="cylinder" fromto="0 0 -0.065 0 0 0.065" size="0.065" mass="1.0" class="panda_dark"/>
          <geom name="panda_link2_geom" type="capsule" fromto="0 -0.06 0 0 -0.20 0" size="0.065" mass="1.74"/>
          <body name="panda_link3" pos="0 -0.316 0" quat="0.70710678 0.70710678 0 0">
            <joint name="panda_joint3" range="-2.8973 2.8973"/>
            <geom name="panda_link3_geom" type="capsule" fromto="0 0 -0.13 0 0 -0.03" size="0.06" mass="2.38"/>
            <body name="panda_link4" pos="0.0825 0 0" quat="0.70710678 0.70710678 0 0">
              <joint name="panda_joint4" range="-3.0718 -0.0698"/>
              <geom name="panda_link4_hub" type="cylinder" fromto="0 0 -0.06 0 0 0.06" size="0.06" mass="1.0" class="panda_dark"/>
              <geom name="panda_link4_geom" type="capsule" fromto="-0.01 0.06 0 -0.075 0.12 0" size="0.055" mass="1.38"/>
              <body name="panda_link5" pos="-0.0825 0.384 0" quat="0.70710678 -0.70710678 0 0">
                <joint name="panda_joint5" range="-2.8973 2.8973"/>
                <geom name="panda_link5_geom" type="capsule" fromto="0 0 -0.25 0 0 -0.07" size="0.055" mass="2.0"/>
                <geom name="panda_link5_rear" type="capsule" fromto="0 0.075 -0.22 0 0.075 -0.14" size="0.035" mass="0.74"/>
                <body name="panda_link6" quat="0.70710678 0.70710678 0 0">
                  <joint name="panda_joint6" range="-0.0175 3.7525"/>
                  <geom name="panda_link6_hub" type="cylinder" fromto="0 0 -0.05 0 0 0.05" size="0.055" mass="0.8" class="panda_dark"/>
                  <geom name="panda_link6_geom" type="capsule" fromto="0.02 0 0 0.07 0 0" size="0.05" mass="0.75"/>
                  <body name="panda_link7" pos="0.088 0 0" quat="0.70710678 0.70710678 0 0">
                    <joint name="panda_joint7" range="-2.8973 2.8973"/>
                    <geom name="panda_link7_geom" type="cylinder" fromto="0 0 -0.02 0 0 0.075" size="0.045" mass="0.54" class="panda_dark"/>
                    <body name="panda_hand" pos="0 0 0.107" quat="0.92387953 0 0 -0.38268343">
                      <geom name="panda_hand_flange" type="cylinder" fromto="0 0 0 0 0 0.012" size="0.04" mass="0.1" class="panda_dark"/>
                      <geom name="panda_hand_geom" type="box" size="0.025 0.1 0.023" pos="0 0 0.035" mass="0.63"/>
                      <site name="tcp" pos="0 0 0.1034" size="0.005" rgba="1 0 0 0.5" group="5"/>
                      <camera name="wrist" pos="0.055 0 0.045" quat="0 1 0 0" fovy="60"/>
                      <body name="panda_left_finger" pos="0 0 0.0584">
                        <joint name="panda_finger_joint1" axis="0 1 0" class="panda_finger"/>
                        <geom name="panda_left_finger_stem" class="panda_finger" size="0.011 0.009 0.019" pos="0 0.013 0.019" mass="0.03"/>
                        <geom name="panda_left_pad" class="panda_pad" size="0.011 0.005 0.0175" pos="0 0.005 0.045" mass="0.02"/>
                      </body>
                      <body name="panda_right_finger" pos="0 0 0.0584">
                        <joint name="panda_finger_joint2" axis="0 -1 0" class="panda_finger"/>
                        <geom name="panda_right_finger_stem" class="panda_finger" size="0.011 0.009 0.019" pos="0 -0.013 0.019" mass="0.03"/>
                        <geom name="panda_right_pad" class="panda_pad" size="0.011 0.005 0.0175" pos="0 -0.005 0.045" mass="0.02"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <!-- The fingers are mechanically coupled, as on the real hand: without the coupling two
       force-saturated servos leave the grasped object free to drift along the closing axis. -->
  <equality>
    <joint name="panda_finger_coupling" joint1="panda_finger_joint1" joint2="panda_finger_joint2"
           polycoef="0 1 0 0 0" solref="0.01 1" solimp="0.95 0.99 0.001"/>
  </equality>

  <actuator>
    <general name="panda_act1" class="panda" joint="panda_joint1" gainprm="4500" biasprm="0 -4500 -450" forcerange="-87 87" forcelimited="true" ctrllimited="false"/>
    <general name="panda_act2" class="panda" joint="panda_joint2" gainprm="4500" biasprm="0 -4500 -450" forcerange="-87 87" forcelimited="true" ctrllimited="false"/>
    <general name="panda_act3" class="panda" joint="panda_joint3" gainprm="3500" biasprm="0 -3500 -350" forcerange="-87 87" forcelimited="true" ctrllimited="false"/>
    <general name="panda_act4" class="panda" joint="panda_joint4" gainprm="3500" biasprm="0 -3500 -350" forcerange="-87 87" forcelimited="true" ctrllimited="false"/>
    <general name="panda_act5" class="panda" joint="panda_joint5" gainprm="2000" biasprm="0 -2000 -200" forcerange="-12 12" forcelimited="true" ctrllimited="false"/>
    <general name="panda_act6" class="panda" joint="panda_joint6" gainprm="2000" biasprm="0 -2000 -200" forcerange="-12 12" forcelimited="true" ctrllimited="false"/>
    <general name="panda_act7" class="panda" joint="panda_joint7" gainprm="2000" biasprm="0 -2000 -200" forcerange="-12 12" forcelimited="true" ctrllimited="false"/>
    <!-- Arm set-points are not ctrl-limited: the controller clamps positions to the joint limits and
         adds (kv/kp) * desired velocity, so a set-point may lie slightly beyond a limit. -->
    <!-- Each finger is its own force-limited PD servo; the controller commands both with one value.
         A set-point below 0 squeezes: the joint limit stops the finger, the force limit caps the grip. -->
    <general name="panda_finger_act1" class="panda" joint="panda_finger_joint1" gainprm="300" biasprm="0 -300 -20" ctrlrange="-0.05 0.04" forcerange="-15 15" forcelimited="true" ctrllimited="true"/>
    <general name="panda_finger_act2" class="panda" joint="panda_finger_joint2" gainprm="300" biasprm="0 -300 -20" ctrlrange="-0.05 0.04" forcerange="-15 15" forcelimited="true" ctrllimited="true"/>
  </actuator>
</mujoco>
