# Robustness suite (docs/tasks.md, "Perturbations"): the paper task put_two_in_same, with the first block
# taken out of the drawer again and put back on the chest.
# Closed-loop DeCo has to notice it and re-plan; open-loop DeCo (the paper's protocol) does not.
id: put_two_in_same_block_returned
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
  - "put two blocks in the {o} drawer"
  - "place both blocks into the {o} drawer"
  - "open the {o} drawer and put the two blocks inside"
chain:
  - {task: open_drawer, o: "{o}"}
  - {task: put_in_opened_drawer, o: "{o}", object: block_a}
  - {task: put_in_opened_drawer, o: "{o}", object: block_b}
initial_state:
  fixtures:
    - {body: chest, x: [0.46, 0.50], y: [-0.08, 0.08], yaw: [2.7489, 3.5343]}
  objects:
    - {body: block_a, region: chest_top_front, margin: 0.02, yaw: [-0.785, 0.785]}
    - {body: block_b, region: chest_top_front, margin: 0.02, yaw: [-0.785, 0.785]}
  min_distance: 0.1
  park: [jello]
success:
  - {predicate: all_inside_region, bodies: [block_a, block_b], region: "drawer_{o}_region"}
  - {predicate: not_grasped, body: block_a}
  - {predicate: not_grasped, body: block_b}
perturbations:
  - after_skill: 2
    move_body: {body: block_a, region: chest_top_front}
    description: someone takes the first block out again
