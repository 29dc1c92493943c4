# Take the broom out of the cupboard and stand it in its holder on the table.
id: broom_out_of_cupboard
kind: atomic
domain: cupboard
scene: cupboard_broom
skill: broom_out_of_cupboard
variations:
  - {name: default}
instructions:
  - "put the broom on the table"
  - "take the broom out of the cupboard and put it in its holder"
  - "get the broom from the cupboard and stand it in the holder on the table"
half_instructions:
  - "pick up the broom in the cupboard"
  - "place the broom on its holder"
initial_state:
  fixtures:
    - {body: cupboard, x: [0.57, 0.63], y: [-0.08, 0.08], yaw: [2.8798, 3.4034]}
    - {body: broom_holder, x: [0.30, 0.40], y: [0.20, 0.28], yaw: [-0.2, 0.2]}
  objects:
    - {body: broom, region: cupboard_spot_broom, margin: 0.001, yaw: [-0.026, 0.026]}
success:
  - {predicate: inside_region, body: broom, region: broom_holder_region}
  - {predicate: not_grasped, body: broom}
