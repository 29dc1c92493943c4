# Both blocks start on the chest top: one goes into drawer {o0}, the other into drawer {o1}.
# The chain puts block_a into {o0} and block_b into {o1}; success accepts either assignment.
id: put_two_in_different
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
  - "put one block in the {o0} drawer and put the other block in the {o1} drawer"
  - "place a block into the {o0} drawer and the second block into the {o1} drawer"
  - "store one block in the {o0} drawer, close it, and store the other block in the {o1} drawer"
chain:
  - {task: open_drawer, o: "{o0}"}
  - {task: put_in_opened_drawer, o: "{o0}", object: block_a}
  - {task: close_drawer, o: "{o0}"}
  - {task: open_drawer, o: "{o1}"}
  - {task: put_in_opened_drawer, o: "{o1}", object: block_b}
initial_state:
  fixtures:
    - {body: chest, x: [0.46, 0.50], y: [-0.08, 0.08], yaw: [2.7489, 3.5343]}
  objects:
    - {body: block_a, region: chest_top_front, margin: 0.02, yaw: [-0.785, 0.785]}
    - {body: block_b, region: chest_top_front, margin: 0.02, yaw: [-0.785, 0.785]}
  min_distance: 0.1
  park: [jello]
success:
  - predicate: one_in_each_region
    bodies: [block_a, block_b]
    regions: ["drawer_{o0}_region", "drawer_{o1}_region"]
  - {predicate: not_grasped, body: block_a}
  - {predicate: not_grasped, body: block_b}
