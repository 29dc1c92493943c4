# Close one drawer that starts fully open (0.24 m); the others are closed.
id: close_drawer
kind: atomic
domain: drawer
scene: drawer
skill: close_drawer
description: Push drawer {o} in below 0.03 m.
variations:
  - {name: bottom, o: bottom}
  - {name: middle, o: middle}
  - {name: top, o: top}
instructions:
  - "close the {o} drawer"
  - "push the {o} drawer closed"
  - "slide the {o} drawer back into the chest"
half_instructions:
  - "move close to the {o} drawer handle"
  - "push the {o} drawer shut"
initial_state:
  fixtures:
    - {body: chest, x: [0.46, 0.50], y: [-0.08, 0.08], yaw: [2.7489, 3.5343]}
  joints:
    - {joint: "drawer_{o}_joint", value: 0.24}
  park: [block_a, block_b, jello]
success:
  - {predicate: joint_below, joint: "drawer_{o}_joint", value: 0.03}
