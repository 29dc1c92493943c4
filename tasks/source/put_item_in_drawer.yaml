# Source task (decomposed into atomic demonstrations): open drawer {o}, then put the block in;
# the drawer is left open.
id: put_item_in_drawer
kind: source
domain: drawer
scene: drawer
variations:
  - {name: bottom, o: bottom}
  - {name: middle, o: middle}
  - {name: top, o: top}
instructions:
  - "put the item in the {o} drawer"
  - "open the {o} drawer and place the block inside of it"
  - "leave the block in the {o} drawer"
chain:
  - {task: open_drawer, o: "{o}"}
  - {task: put_in_opened_drawer, o: "{o}", object: block_a}
initial_state:
  fixtures:
    - {body: chest, x: [0.46, 0.50], y: [-0.08, 0.08], yaw: [2.7489, 3.5343]}
  objects:
    - {body: block_a, region: chest_top_front, margin: 0.02, yaw: [-0.785, 0.785]}
  min_distance: 0.1
  park: [block_b, jello]
success:
  - {predicate: inside_region, body: block_a, region: "drawer_{o}_region"}
  - {predicate: not_grasped, body: block_a}
