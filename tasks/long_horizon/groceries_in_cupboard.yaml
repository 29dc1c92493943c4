# A composition of our own (not among the paper's 12): two groceries into the cupboard, the
# second into a free slot beside the first (assets/objects/container_capacity.yaml), as in
# RLBench's put_groceries_in_cupboard. All three groceries start on the table.
id: groceries_in_cupboard
kind: long_horizon
paper_task: false  # tables add an average over the paper's 12 alone
domain: cupboard
scene: cupboard
variations:
  - {name: spam_sugar, g0: spam, g1: sugar, i1: sugar}
  - {name: sugar_jello, g0: sugar, g1: strawberry_jello, i1: strawberry jello}
instructions:
  - "put the {g0} and then the {i1} in the cupboard"
  - "stow the {g0} in the cupboard, then the {i1} next to it"
  - "place the {g0} and the {i1} into the cupboard"
chain:
  - {task: box_in_cupboard, g: "{g0}", item: "{g0}"}
  - {task: box_in_cupboard, g: "{g1}", item: "{i1}"}
initial_state:
  fixtures:
    - {body: cupboard, x: [0.57, 0.63], y: [-0.08, 0.08], yaw: [2.8798, 3.4034]}
  objects:
    - {body: strawberry_jello, region: grocery_table_spawn, yaw: [-3.1416, 3.1416]}
    - {body: spam, region: grocery_table_spawn, yaw: [-3.1416, 3.1416]}
    - {body: sugar, region: grocery_table_spawn, yaw: [-3.1416, 3.1416]}
  min_distance: 0.15
success:
  - {predicate: all_inside_region, bodies: ["{g0}", "{g1}"], region: cupboard_region}
  - {predicate: not_grasped, body: "{g0}"}
  - {predicate: not_grasped, body: "{g1}"}
