# Take the block out of the open drawer {o} and put it on top of the chest.
id: take_out_of_opened_drawer
kind: atomic
domain: drawer
scene: drawer
skill: take_out_of_opened_drawer
params: {object: block_a}
variations:
  - {name: bottom, o: bottom}
  - {name: middle, o: middle}
  - {name: top, o: top}
instructions:
  - "take the block out of the {o} drawer and place the block on the drawer's surface"
  - "remove the block from the {o} drawer and put it on top of the chest"
  - "pick the block out of the {o} drawer and set it down on the chest"
half_instructions:
  - "pick up the block in the {o} drawer"
  - "place the block on the drawer's surface"
initial_state:
  fixtures:
    - {body: chest, x: [0.46, 0.50], y: [-0.08, 0.08], yaw: [2.7489, 3.5343]}
  joints:
    - {joint: "drawer_{o}_joint", value: 0.24}
  objects:
    - {body: "{object}", region: "drawer_{o}_front", margin: 0.02, yaw: [-0.3, 0.3]}
  min_distance: 0.1
  park: [block_b, jello]
success:
  - {predicate: inside_region, body: "{object}", region: chest_top_region}
  - {predicate: not_grasped, body: "{object}"}
