# Open one drawer of the chest; every drawer starts closed.
id: open_drawer
kind: atomic
domain: drawer
scene: drawer
skill: open_drawer
description: Pull drawer {o} out past 0.15 m (0.24 m is fully open).
variations:
  - {name: bottom, o: bottom}
  - {name: middle, o: middle}
  - {name: top, o: top}
instructions:
  - "open the {o} drawer"
  - "slide the {o} drawer out"
  - "pull out the {o} drawer of the chest"
half_instructions:
  - "grasp the {o} drawer handle"
  - "pull the {o} drawer open"
initial_state:
  fixtures:
    - {body: chest, x: [0.46, 0.50], y: [-0.08, 0.08], yaw: [2.7489, 3.5343]}  # pi +- pi/8
  joints:
    - {joint: drawer_bottom_joint, value: 0.0}
    - {joint: drawer_middle_joint, value: 0.0}
    - {joint: drawer_top_joint, value: 0.0}
  park: [block_a, block_b, jello]
success:
  - {predicate: joint_above, joint: "drawer_{o}_joint", value: 0.15}
