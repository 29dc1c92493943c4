# Open drawer {o} (all start closed) and put the block from the chest top in; leave it open.
id: put_in_without_close
kind: long_horizon
domain: drawer
scene: drawer
variations:
  - {name: bottom, o: bottom}
  - {name: middle, o: middle}
  - {name: top, o: top}
instructions:
  - "open the {o} drawer and put the block in it"
  - "put the block into the {o} drawer and leave the drawer open"
  - "pull out the {o} drawer and place the block inside"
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
