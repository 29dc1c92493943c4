# Robustness suite (docs/tasks.md, "Perturbations"): the paper task put_in_and_close, with the drawer pushed
# shut again right after the robot opened it.
# Closed-loop DeCo has to notice it and re-plan; open-loop DeCo (the paper's protocol) does not.
id: put_in_and_close_pushed_shut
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
  - "put the block in the {o} drawer and close it"
  - "store the block in the {o} drawer and shut the drawer"
  - "open the {o} drawer, place the block inside and close the drawer again"
chain:
  - {task: open_drawer, o: "{o}"}
  - {task: put_in_opened_drawer, o: "{o}", object: block_a}
  - {task: close_drawer, o: "{o}"}
initial_state:
  fixtures:
    - {body: chest, x: [0.46, 0.50], y: [-0.08, 0.08], yaw: [2.7489, 3.5343]}
  objects:
    - {body: block_a, region: chest_top_front, margin: 0.02, yaw: [-0.785, 0.785]}
  min_distance: 0.1
  park: [block_b, jello]
success:
  - {predicate: inside_region, body: block_a, region: "drawer_{o}_region"}
  - {predicate: joint_below, joint: "drawer_{o}_joint", value: 0.03}
perturbations:
  - after_skill: 1
    set_joint: {joint: "drawer_{o}_joint", value: 0.0}
    description: someone pushes the opened drawer shut
