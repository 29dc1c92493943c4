# Robustness suite (docs/tasks.md, "Perturbations"): the paper task take_out_and_close, with the block put
# back into the open drawer after the robot took it out.
# Closed-loop DeCo has to notice it and re-plan; open-loop DeCo (the paper's protocol) does not.
id: take_out_and_close_block_returned
kind: long_horizon
suite: robustness
paper_task: false
domain: drawer
scene: drawer
variations:
  - {name: bottom, o: bottom}
  - {name: middle, o: middle}
  - {name: top, o: top}
instructions:
  - "take the block out of the {o} drawer, place the block on the drawer's surface, and then close the {o} drawer"
  - "get the block out of the {o} drawer, put it on top of the chest and shut the drawer"
  - "open the {o} drawer, move the block onto the chest and close the drawer again"
chain:
  - {task: open_drawer, o: "{o}"}
  - {task: take_out_of_opened_drawer, o: "{o}", object: block_a}
  - {task: close_drawer, o: "{o}"}
initial_state:
  fixtures:
    - {body: chest, x: [0.46, 0.50], y: [-0.08, 0.08], yaw: [2.7489, 3.5343]}
  objects:
    - {body: block_a, region: "drawer_{o}_front", margin: 0.02, yaw: [-0.3, 0.3]}
  min_distance: 0.1
  park: [block_b, jello]
success:
  - {predicate: inside_region, body: block_a, region: chest_top_region}
  - {predicate: joint_below, joint: "drawer_{o}_joint", value: 0.03}
perturbations:
  - after_skill: 2
    move_body: {body: block_a, region: "drawer_{o}_front"}
    description: someone puts the block back into the drawer
