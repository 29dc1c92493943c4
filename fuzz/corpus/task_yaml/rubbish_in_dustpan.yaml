# Atomic task: pick the rubbish piece up from the table and drop it into the dustpan.
id: rubbish_in_dustpan
kind: atomic
domain: rubbish
scene: rubbish
skill: rubbish_in_dustpan
variations:
  - {name: default}
instructions:
  - "drop the rubbish into the dustpan"
  - "put the rubbish in the dustpan"
  - "pick up the rubbish and drop it in the dustpan"
half_instructions:
  - "pick up the rubbish on the table"
  - "drop the rubbish into the dustpan"
initial_state:
  fixtures:
    - {body: dustpan, x: [0.17, 0.23], y: [-0.32, -0.28], yaw: [-1.67, -1.47]}
    - {body: broom_holder, x: [0.32, 0.38], y: [0.22, 0.26]}
  objects:
    - {body: broom, region: broom_holder_slot, margin: 0.001, yaw: [0, 0]}
    - {body: rubbish, region: rubbish_spawn_region, margin: 0.0, yaw: [-0.5, 0.5]}
  min_distance: 0.1
  park: [dirt_0, dirt_1, dirt_2, dirt_3, dirt_4]
success:
  - {predicate: inside_region, body: rubbish, region: dustpan_region}
  - {predicate: not_grasped, body: rubbish}
