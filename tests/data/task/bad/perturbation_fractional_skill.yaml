# bad: after_skill counts skills: a whole number
id: perturbation_fractional_skill
kind: atomic
domain: drawer
scene: drawer
skill: open_drawer
variations:
  - {name: bottom, o: bottom}
  - {name: top, o: top}
instructions:
  - "open the {o} drawer"
initial_state:
  fixtures:
    - {body: chest, x: [0.42, 0.48], y: [-0.08, 0.08], yaw: [2.7489, 3.5343]}
  park: [block_a, block_b, jello]
success:
  - {predicate: joint_above, joint: "drawer_{o}_joint", value: 0.15}
perturbations:
  - after_skill: 1.5
    open_gripper: true
