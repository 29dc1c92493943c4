# Source task (decomposed into box out + box in): exchange the positions of the spam (on the table) and the sugar (in the cupboard).
id: exchange_boxes
kind: source
domain: cupboard
scene: cupboard
variations:
  - {name: default}
instructions:
  - "exchange boxes: take the sugar out of the cupboard and put the spam in it"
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
