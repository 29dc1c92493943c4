<!--
  The three groceries of the cupboard domain, box-like free bodies sized like their YCB
  counterparts (gelatin box, potted meat can, sugar box). Each stands upright on the table with
  its thin side (y) narrow enough for the Panda's 0.08 m opening; in the cupboard it lies with its
  top face (+z) towards the opening and its long side (x) vertical, as the original stores them:
  grasped top-down from the table, the hand turns horizontal and the box with it.
                       x (long)  y (grasped)  z (height)  mass
    strawberry_jello   0.089     0.028        0.073       0.17 kg
    spam               0.097     0.050        0.082       0.40 kg
    sugar              0.089     0.038        0.175       0.55 kg
  The body frame origin is 0.01 m above the centre of the box's BASE (bottom face), not the box
  centre: region predicates test the body origin, and the 0.05 m tall table region must contain
  an upright sugar box (centre 0.0875 m above the table); the 0.01 m keeps the origin inside the
  region despite contact penetration. Lying in the cupboard, the base is the face deepest inside.
  Skills read the geom (box centre) pose for grasping.
  Contacts: condim 4 (torsional friction keeps a standing box from spinning), friction 1.0; the
  finger pads (priority 1, friction 1.5) set the friction of grasp contacts.
-->
<mujoco>
  <default>
    <default class="grocery">
      <geom type="box" condim="4" friction="1 0.01 0.001"/>
    </default>
  </default>
  <worldbody>
    <body name="strawberry_jello" pos="0.2 -0.2 0.7625">
      <freejoint name="strawberry_jello_joint"/>
      <geom name="strawberry_jello_geom" class="grocery" size="0.0445 0.014 0.0365" pos="0 0 0.0265" mass="0.17" rgba="0.86 0.12 0.22 1"/>
    </body>
    <body name="spam" pos="0.2 0 0.7625">
      <freejoint name="spam_joint"/>
      <geom name="spam_geom" class="grocery" size="0.0485 0.025 0.041" pos="0 0 0.031" mass="0.40" rgba="0.16 0.30 0.70 1"/>
    </body>
    <body name="sugar" pos="0.2 0.2 0.7625">
      <freejoint name="sugar_joint"/>
      <geom name="sugar_geom" class="grocery" size="0.0445 0.019 0.0875" pos="0 0 0.0775" mass="0.55" rgba="0.95 0.85 0.35 1"/>
    </body>
  </worldbody>
</mujoco>
