# block_a starts inside the closed drawer {o0}, block_b inside the closed drawer {o1}: take both
# out onto the chest top (closing {o0} before opening {o1}).
id: take_two_out_of_different
kind: long_horizon
domain: drawer
scene: drawer
variations:
  - {name: bottom_middle, o0: bottom, o1: middle}
  - {name: bottom_top, o0: bottom, o1: top}
  - {name: middle_bottom, o0: middle, o1: bottom}
  - {name: middle_top, o0: middle, o1: top}
  - {name: top_bottom, o0: top, o1: bottom}
  - {name: top_middle, o0: top, o1: middle}
instructions:
  - "take the block out of the {o0} drawer and the block out of the {o1} drawer and place them on the drawer's surface"
  - "move the blocks from the {o0} and the {o1} drawers onto the top of the chest"
  - "get one block out of the {o0} drawer, close it, then get the other block out of the {o1} drawer"
chain:
  - {task: open_drawer, o: "{o0}"}
  - {task: take_out_of_opened_drawer, o: "{o0}", object: block_a}
  - {task: close_drawer, o: "{o0}"}
  - {task: open_drawer, o: "{o1}"}
  - {task: take_out_of_opened_drawer, o: "{o1}", object: block_b}
initial_state:
  fixtures:
    - {body: chest, x: [0.46, 0.50], y: [-0.08, 0.08], yaw: [2.7489, 3.5343]}
  objects:
    - {body: block_a, region: "drawer_{o0}_front", margin: 0.02, yaw: [-0.3, 0.3]}
    - {body: block_b, region: "drawer_{o1}_front", margin: 0.02, yaw: [-0.3, 0.3]}
  min_distance: 0.1
  park: [jello]
success:
  - {predicate: all_inside_region, bodies: [block_a, block_b], region: chest_top_region}
  - {predicate: not_grasped, body: block_a}
  - {predicate: not_grasped, body: block_b}
