# Put the block that lies on top of the chest into the open drawer {o}.
# `object` is a param: chain steps override it to act on another block (object: block_b).
id: put_in_opened_drawer
kind: atomic
domain: drawer
scene: drawer
skill: put_in_opened_drawer
params: {object: block_a}
variations:
  - {name: bottom, o: bottom}
  - {name: middle, o: middle}
  - {name: top, o: top}
instructions:
  - "put the block in the {o} drawer"
  - "place the block into the open {o} drawer"
  - "move the block from the top of the chest into the {o} drawer"
half_instructions:
  - "pick up the block on the drawer's surface"
  - "place the block in the {o} drawer"
initial_state:
  fixtures:
    - {body: chest, x: [0.46, 0.50], y: [-0.08, 0.08], yaw: [2.7489, 3.5343]}
  joints:
    - {joint: "drawer_{o}_joint", value: 0.24}
  objects:
    - {body: "{object}", region: chest_top_front, margin: 0.02, yaw: [-0.785, 0.785]}
  min_distance: 0.1
  park: [block_b, jello]
success:
  - {predicate: inside_region, body: "{object}", region: "drawer_{o}_region"}
  - {predicate: not_grasped, body: "{object}"}
