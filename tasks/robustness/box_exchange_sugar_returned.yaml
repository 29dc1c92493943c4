# Robustness suite (docs/tasks.md, "Perturbations"): the paper task box_exchange, with the sugar put
# back into the cupboard after the robot took it out.
# Closed-loop DeCo has to notice it and re-plan; open-loop DeCo (the paper's protocol) does not.
id: box_exchange_sugar_returned
kind: long_horizon
suite: robustness
paper_task: false
domain: cupboard
scene: cupboard
variations:
  - {name: default}
instructions:
  - "exchange the positions of the spam and the sugar"
  - "take the sugar out of the cupboard and put the spam in"
  - "swap the sugar in the cupboard with the spam on the table"
chain:
  - {task: box_out_of_cupboard, g: sugar, item: sugar}
  - {task: box_in_cupboard, g: spam, item: spam}
initial_state:
  fixtures:
    - {body: cupboard, x: [0.57, 0.63], y: [-0.08, 0.08], yaw: [2.8798, 3.4034]}
  objects:
    - {body: sugar, region: cupboard_spot_sugar, margin: 0.001, yaw: [0, 0]}
    - {body: spam, region: grocery_table_spawn, yaw: [-3.1416, 3.1416]}
  park: [strawberry_jello]
success:
  - {predicate: inside_region, body: sugar, region: table_region}
  - {predicate: inside_region, body: spam, region: cupboard_region}
  - {predicate: not_grasped, body: sugar}
  - {predicate: not_grasped, body: spam}
perturbations:
  - after_skill: 1
    move_body: {body: sugar, region: cupboard_spot_sugar}
    description: someone puts the sugar back into the cupboard
