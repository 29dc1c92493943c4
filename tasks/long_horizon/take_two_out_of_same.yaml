# Both blocks start inside the closed drawer {o}: open it and put both on the chest top.
id: take_two_out_of_same
kind: long_horizon
domain: drawer
scene: drawer
variations:
  - {name: bottom, o: bottom}
  - {name: middle, o: middle}
  - {name: top, o: top}
instructions:
  - "take two blocks out of the {o} drawer and place them on the drawer's surface"
  - "move both blocks from the {o} drawer onto the top of the chest"
  - "open the {o} drawer and put both blocks from it on top of the chest"
chain:
  - {task: open_drawer, o: "{o}"}
  - {task: take_out_of_opened_drawer, o: "{o}", object: block_a}
  - {task: take_out_of_opened_drawer, o: "{o}", object: block_b}
initial_state:
  fixtures:
    - {body: chest, x: [0.46, 0.50], y: [-0.08, 0.08], yaw: [2.7489, 3.5343]}
  objects:
    - {body: block_a, region: "drawer_{o}_front", margin: 0.02, yaw: [-0.3, 0.3]}
    - {body: block_b, region: "drawer_{o}_front", margin: 0.02, yaw: [-0.3, 0.3]}
  min_distance: 0.1
  park: [jello]
success:
  - {predicate: all_inside_region, bodies: [block_a, block_b], region: chest_top_region}
  - {predicate: not_grasped, body: block_a}
  - {predicate: not_grasped, body: block_b}
