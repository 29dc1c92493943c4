# Take grocery {g} out of the cupboard (all three lie in it) and put it on the table.
id: box_out_of_cupboard
kind: atomic
domain: cupboard
scene: cupboard
skill: box_out_of_cupboard
variations:
  - {name: strawberry_jello, g: strawberry_jello, item: strawberry jello}
  - {name: spam, g: spam, item: spam}
  - {name: sugar, g: sugar, item: sugar}
instructions:
  - "put the {item} on the table"
  - "take the {item} out of the cupboard and put it on the table"
  - "move the {item} from the cupboard onto the table"
half_instructions:
  - "pick up the {item} in the cupboard"
  - "place the {item} on the table"
initial_state:
  fixtures:
    - {body: cupboard, x: [0.57, 0.63], y: [-0.08, 0.08], yaw: [2.8798, 3.4034]}
  objects:
    # Lying as the original stores them, top face 4.5 cm inside the opening (see cupboard.xml).
    - {body: strawberry_jello, region: cupboard_spot_strawberry_jello, margin: 0.001, yaw: [0, 0]}
    - {body: spam, region: cupboard_spot_spam, margin: 0.001, yaw: [0, 0]}
    - {body: sugar, region: cupboard_spot_sugar, margin: 0.001, yaw: [0, 0]}
success:
  - {predicate: inside_region, body: "{g}", region: table_region}
  - {predicate: not_grasped, body: "{g}"}
