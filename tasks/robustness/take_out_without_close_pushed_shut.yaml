# Robustness suite (docs/tasks.md, "Perturbations"): the paper task take_out_without_close, with the drawer
# pushed shut right after the robot opened it.
# Closed-loop DeCo has to notice it and re-plan; open-loop DeCo (the paper's protocol) does not.
id: take_out_without_close_pushed_shut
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
  - "open the {o} drawer, take the block out and place the block on the drawer's surface"
  - "get the block out of the {o} drawer and put it on top of the chest"
  - "pull out the {o} drawer and move the block inside it onto the chest"
chain:
  - {task: open_drawer, o: "{o}"}
  - {task: take_out_of_opened_drawer, o: "{o}", object: block_a}
initial_state:
  fixtures:
    - {body: chest, x: [0.46, 0.50], y: [-0.08, 0.08], yaw: [2.7489, 3.5343]}
  objects:
    - {body: block_a, region: "drawer_{o}_front", margin: 0.02, yaw: [-0.3, 0.3]}
  min_distance: 0.1
  park: [block_b, jello]
success:
  - {predicate: inside_region, body: block_a, region: chest_top_region}
  - {predicate: not_grasped, body: block_a}
perturbations:
  - after_skill: 1
    set_joint: {joint: "drawer_{o}_joint", value: 0.0}
    description: someone pushes the opened drawer shut
