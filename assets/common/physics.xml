<!-- Simulator options shared by every DeCoBench scene. -->
<mujoco>
  <compiler angle="radian" autolimits="true" inertiafromgeom="true"/>
  <option timestep="0.002" integrator="implicit" cone="elliptic" impratio="10" noslip_iterations="0"/>
  <!-- Contact/constraint buffers: larger values cost start-up time (njmax=2000 took 0.2 s). -->
  <size nconmax="200" njmax="800"/>
  <visual>
    <global offwidth="640" offheight="640"/>
    <quality shadowsize="0" offsamples="0"/>
    <map znear="0.01" zfar="20"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.55 0.55 0.55" specular="0.05 0.05 0.05"/>
  </visual>
</mujoco>
