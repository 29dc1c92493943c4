# Source task: open drawer {o}, take the block out onto the chest top, close the drawer.
id: take_item_out_of_drawer
kind: source
domain: drawer
scene: drawer
variations:
  - {name: bottom, o: bottom}
  - {name: middle, o: middle}
  - {name: top, o: top}
instructions:
  - "take the item out of the {o} drawer and close it"
  - "get the block out of the {o} drawer, put it on the chest and shut the drawer"
  - "remove the block from the {o} drawer and close the {o} drawer afterwards"
chain:
  - {task: open_drawer, o: "{o}"}
  - {task: take_out_of_opened_drawer, o: "{o}", object: block_a}
  - {task: close_drawer, o: "{o}"}
initial_state:
  fixtures:
    - {body: chest, x: [0.46, 0.50], y: [-0.08, 0.08], yaw: [2.7489, 3.5343]}
  objects:
    # Inside the closed drawer: the region moves with the drawer.
    - {body: block_a, region: "drawer_{o}_front", margin: 0.02, yaw: [-0.3, 0.3]}
  min_distance: 0.1
  park: [block_b, jello]
success:
  - {predicate: inside_region, body: block_a, region: chest_top_region}
  - {predicate: joint_below, joint: "drawer_{o}_joint", value: 0.03}
