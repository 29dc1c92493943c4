# Put grocery {g} (standing on the table with the other two) into the cupboard.
id: box_in_cupboard
kind: atomic
domain: cupboard
scene: cupboard
skill: box_in_cupboard
variations:
  - {name: strawberry_jello, g: strawberry_jello, item: strawberry jello}
  - {name: spam, g: spam, item: spam}
  - {name: sugar, g: sugar, item: sugar}
instructions:
  - "put the {item} in the cupboard"
  - "place the {item} inside the cupboard"
  - "pick up the {item} from the table and store it in the cupboard"
half_instructions:
  - "pick up the {item} on the table"
  - "place the {item} in the cupboard"
initial_state:
  fixtures:
    - {body: cupboard, x: [0.57, 0.63], y: [-0.08, 0.08], yaw: [2.8798, 3.4034]}
  objects:
    - {body: strawberry_jello, region: grocery_table_spawn, yaw: [-3.1416, 3.1416]}
    - {body: spam, region: grocery_table_spawn, yaw: [-3.1416, 3.1416]}
    - {body: sugar, region: grocery_table_spawn, yaw: [-3.1416, 3.1416]}
  min_distance: 0.15
success:
  - {predicate: inside_region, body: "{g}", region: cupboard_region}
  - {predicate: not_grasped, body: "{g}"}
