# Source task (decomposed into box out + box in): take grocery {out} out of the cupboard and put
# grocery {put} (on the table) in. The paper's exchange is variation 0 (the sugar out, the spam in);
# the other ordered pairs make every grocery appear in both atomic datasets it is cut into.
id: exchange_boxes
kind: source
domain: cupboard
scene: cupboard
variations:
  - {name: default, out: sugar, out_item: sugar, put: spam, put_item: spam, rest: strawberry_jello}
  - {name: spam_jello, out: spam, out_item: spam, put: strawberry_jello, put_item: strawberry jello, rest: sugar}
  - {name: jello_sugar, out: strawberry_jello, out_item: strawberry jello, put: sugar, put_item: sugar, rest: spam}
  - {name: spam_sugar, out: spam, out_item: spam, put: sugar, put_item: sugar, rest: strawberry_jello}
  - {name: jello_spam, out: strawberry_jello, out_item: strawberry jello, put: spam, put_item: spam, rest: sugar}
  - {name: sugar_jello, out: sugar, out_item: sugar, put: strawberry_jello, put_item: strawberry jello, rest: spam}
instructions:
  - "exchange boxes: take the {out_item} out of the cupboard and put the {put_item} in it"
  - "take the {out_item} out of the cupboard and put the {put_item} in"
  - "swap the {out_item} in the cupboard with the {put_item} on the table"
chain:
  - {task: box_out_of_cupboard, g: "{out}", item: "{out_item}"}
  - {task: box_in_cupboard, g: "{put}", item: "{put_item}"}
initial_state:
  fixtures:
    - {body: cupboard, x: [0.57, 0.63], y: [-0.08, 0.08], yaw: [2.8798, 3.4034]}
  objects:
    - {body: "{out}", region: "cupboard_spot_{out}", margin: 0.001, yaw: [0, 0]}
    - {body: "{put}", region: grocery_table_spawn, yaw: [-3.1416, 3.1416]}
  park: ["{rest}"]
success:
  - {predicate: inside_region, body: "{out}", region: table_region}
  - {predicate: inside_region, body: "{put}", region: cupboard_region}
  - {predicate: not_grasped, body: "{out}"}
  - {predicate: not_grasped, body: "{put}"}
