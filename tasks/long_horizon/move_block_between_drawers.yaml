# A composition of our own (not among the paper's 12): the block starts inside the closed drawer
# {o0}; take it out, close {o0}, open {o1} and put the block in there.
id: move_block_between_drawers
kind: long_horizon
paper_task: false  # tables add an average over the paper's 12 alone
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
  - "move the block from the {o0} drawer to the {o1} drawer"
  - "take the block out of the {o0} drawer and put it in the {o1} drawer"
  - "transfer the block in the {o0} drawer into the {o1} drawer"
chain:
  - {task: open_drawer, o: "{o0}"}
  - {task: take_out_of_opened_drawer, o: "{o0}", object: block_a}
  - {task: close_drawer, o: "{o0}"}
  - {task: open_drawer, o: "{o1}"}
  - {task: put_in_opened_drawer, o: "{o1}", object: block_a}
initial_state:
  fixtures:
    - {body: chest, x: [0.46, 0.50], y: [-0.08, 0.08], yaw: [2.7489, 3.5343]}
  objects:
    - {body: block_a, region: "drawer_{o0}_front", margin: 0.02, yaw: [-0.3, 0.3]}
  min_distance: 0.1
  park: [block_b, jello]
success:
  - {predicate: inside_region, body: block_a, region: "drawer_{o1}_region"}
  - {predicate: not_grasped, body: block_a}
