# Source task (decomposed into atomic demonstrations): open drawer {o}, then put the block in;
# the drawer is left open.
id: put_item_in_drawer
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
  - "put the item in the {o} drawer"
  - "open the {o} drawer and place the block inside of it"
  - "leave the block in the {o} drawer"
chain:
  - {task: open_drawer, o: "{o}"}
  - {task: put_in_opened_drawer, o: "{o}", object: "{item}"}
initial_state:
  fixtures:
    - {body: chest, x: [0.46, 0.50], y: [-0.08, 0.08], yaw: [2.7489, 3.5343]}
  objects:
    - {body: "{item}", region: chest_top_front, margin: 0.02, yaw: [-0.785, 0.785]}
  min_distance: 0.1
  park: ["{other}", jello]
success:
  - {predicate: inside_region, body: "{item}", region: "drawer_{o}_region"}
  - {predicate: not_grasped, body: block_a}
