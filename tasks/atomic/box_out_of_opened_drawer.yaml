# Take the strawberry jello box out of the open drawer {o} and put it on top of the chest.
id: box_out_of_opened_drawer
kind: atomic
domain: drawer
scene: drawer
skill: box_out_of_opened_drawer
params: {object: jello}
variations:
  - {name: bottom, o: bottom}
  - {name: middle, o: middle}
  - {name: top, o: top}
instructions:
  - "take the strawberry jello out of the {o} drawer and place the strawberry jello on the drawer's surface"
  - "remove the strawberry jello box from the {o} drawer and put it on top of the chest"
  - "lift the strawberry jello out of the {o} drawer and set it on the chest"
half_instructions:
  - "pick up the strawberry jello in the {o} drawer"
  - "place the strawberry jello on the drawer's surface"
initial_state:
  fixtures:
    - {body: chest, x: [0.46, 0.50], y: [-0.08, 0.08], yaw: [2.7489, 3.5343]}
  joints:
    - {joint: "drawer_{o}_joint", value: 0.24}
  objects:
    # 2.5 cm in from the region's sides: the fingers, open across the box's narrow side, then
    # clear the drawer's side walls (at the region's edge they reach 6 mm into them).
    - {body: "{object}", region: "drawer_{o}_front", margin: 0.025, yaw: [-0.2, 0.2]}
  min_distance: 0.1
  park: [block_a, block_b]
success:
  - {predicate: inside_region, body: "{object}", region: chest_top_region}
  - {predicate: not_grasped, body: "{object}"}
