# Robustness suite (docs/tasks.md, "Perturbations"): the paper task transfer_box, with the drawer pushed
# shut right after the robot opened it.
# Closed-loop DeCo has to notice it and re-plan; open-loop DeCo (the paper's protocol) does not.
id: transfer_box_pushed_shut
kind: long_horizon
suite: robustness
paper_task: false
domain: cross
scene: transfer_box
variations:
  - {name: bottom, o: bottom}
  - {name: middle, o: middle}
  - {name: top, o: top}
instructions:
  - "take the strawberry jello out of the {o} drawer and put the strawberry jello in the cupboard"
  - "move the strawberry jello from the {o} drawer into the cupboard"
  - "get the strawberry jello box out of the {o} drawer and store it in the cupboard"
chain:
  - {task: open_drawer, o: "{o}"}
  - {task: box_out_of_opened_drawer, o: "{o}", object: strawberry_jello}
  - {task: box_in_cupboard, g: strawberry_jello, item: strawberry jello}
initial_state:
  fixtures:
    # The chest to the robot's right, facing its base (see assets/scenes/transfer_box.xml), a
    # little nearer than in the drawer domain: the box on its top is grasped top-down from there.
    - {body: chest, x: [0.255, 0.275], y: [-0.485, -0.465], yaw: [2.3416, 2.5416]}
    - {body: cupboard, x: [0.58, 0.62], y: [0.0, 0.06], yaw: [2.9798, 3.3034]}
  objects:
    # Standing inside the closed drawer (the region moves with the drawer), 3 cm in from the
    # region's sides so that the open fingers clear the drawer's walls.
    - {body: strawberry_jello, region: "drawer_{o}_front", margin: 0.03, yaw: [-0.2, 0.2]}
  park: [spam, sugar]
success:
  - {predicate: inside_region, body: strawberry_jello, region: cupboard_region}
  - {predicate: not_grasped, body: strawberry_jello}
perturbations:
  - after_skill: 1
    set_joint: {joint: "drawer_{o}_joint", value: 0.0}
    description: someone pushes the opened drawer shut
