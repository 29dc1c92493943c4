# Robustness suite (docs/tasks.md, "Perturbations"): the paper task sweep_and_drop, with the rubbish
# thrown back onto the table after the robot dropped it in the dustpan.
# Closed-loop DeCo has to notice it and re-plan; open-loop DeCo (the paper's protocol) does not.
id: sweep_and_drop_rubbish_returned
kind: long_horizon
suite: robustness
paper_task: false
domain: rubbish
scene: rubbish
variations:
  - {name: default}
instructions:
  - "clean all the dirt and rubbish into the dustpan"
  - "put the rubbish in the dustpan and sweep the dirt into it too"
  - "drop the rubbish in the dustpan, then sweep the dirt in"
chain:
  - {task: rubbish_in_dustpan}
  - {task: sweep_to_dustpan}
initial_state:
  fixtures:
    - {body: dustpan, x: [0.17, 0.23], y: [-0.32, -0.28], yaw: [-1.67, -1.47]}
    - {body: broom_holder, x: [0.32, 0.38], y: [0.22, 0.26]}
  objects:
    - {body: broom, region: broom_holder_slot, margin: 0.001, yaw: [0, 0]}
    - {body: rubbish, region: rubbish_spawn_region, margin: 0.0, yaw: [-0.5, 0.5]}
    - {body: dirt_0, region: dirt_spawn_region, margin: 0.006, min_distance: 0.013}
    - {body: dirt_1, region: dirt_spawn_region, margin: 0.006, min_distance: 0.013}
    - {body: dirt_2, region: dirt_spawn_region, margin: 0.006, min_distance: 0.013}
    - {body: dirt_3, region: dirt_spawn_region, margin: 0.006, min_distance: 0.013}
    - {body: dirt_4, region: dirt_spawn_region, margin: 0.006, min_distance: 0.013}
  min_distance: 0.1
success:
  - {predicate: all_inside_region, bodies: [dirt_0, dirt_1, dirt_2, dirt_3, dirt_4, rubbish], region: dustpan_region}
perturbations:
  - after_skill: 1
    move_body: {body: rubbish, region: rubbish_spawn_region}
    description: someone throws the rubbish back onto the table
