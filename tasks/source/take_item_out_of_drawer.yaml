# Source task: open drawer {o}, take the block out onto the chest top, close the drawer.
id: take_item_out_of_drawer
kind: source
domain: drawer
scene: drawer
# Variations 0-2 use the red block, 3-5 the blue one: "the block" of the decomposed atomic
# demonstrations is then either block, as the long-horizon tasks with two blocks need.
variations:
  - {name: bottom, o: bottom, item: block_a, other: block_b}
  - {name: middle, o: middle, item: block_a, other: block_b}
  - {name: top, o: top, item: block_a, other: block_b}
  - {name: bottom_blue, o: bottom, item: block_b, other: block_a}
  - {name: middle_blue, o: middle, item: block_b, other: block_a}
  - {name: top_blue, o: top, item: block_b, other: block_a}
instructions:
  - "take the item out of the {o} drawer and close it"
  - "get the block out of the {o} drawer, put it on the chest and shut the drawer"
  - "remove the block from the {o} drawer and close the {o} drawer afterwards"
chain:
  - {task: open_drawer, o: "{o}"}
  - {task: take_out_of_opened_drawer, o: "{o}", object: "{item}"}
  - {task: close_drawer, o: "{o}"}
initial_state:
  fixtures:
    - {body: chest, x: [0.46, 0.50], y: [-0.08, 0.08], yaw: [2.7489, 3.5343]}
  objects:
    # Inside the closed drawer: the region moves with the drawer.
    - {body: "{item}", region: "drawer_{o}_front", margin: 0.02, yaw: [-0.3, 0.3]}
  min_distance: 0.1
  park: ["{other}", jello]
success:
  - {predicate: inside_region, body: "{item}", region: chest_top_region}
  - {predicate: joint_below, joint: "drawer_{o}_joint", value: 0.03}
