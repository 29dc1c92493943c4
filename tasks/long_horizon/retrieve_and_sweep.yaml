# Cross-domain long-horizon task: the broom starts in the cupboard, not on the table; take it out
# to its holder, then sweep the five dirt pieces into the dustpan. Worded like the atomic sweep.
id: retrieve_and_sweep
kind: long_horizon
domain: cross
scene: retrieve_and_sweep
variations:
  - {name: default}
instructions:
  - "sweep dirt to dustpan"
  - "sweep the dirt into the dustpan"
  - "clean the dirt on the table into the dustpan"
chain:
  - {task: broom_out_of_cupboard}
  - {task: sweep_to_dustpan}
initial_state:
  fixtures:
    - {body: cupboard, x: [0.57, 0.63], y: [-0.04, 0.04], yaw: [2.8798, 3.4034]}
    - {body: broom_holder, x: [0.32, 0.38], y: [0.22, 0.26], yaw: [-0.2, 0.2]}
    - {body: dustpan, x: [0.17, 0.23], y: [-0.32, -0.28], yaw: [-1.67, -1.47]}
  objects:
    - {body: broom, region: cupboard_spot_broom, margin: 0.001, yaw: [-0.026, 0.026]}
    - {body: dirt_0, region: dirt_spawn_region, margin: 0.006, min_distance: 0.013}
    - {body: dirt_1, region: dirt_spawn_region, margin: 0.006, min_distance: 0.013}
    - {body: dirt_2, region: dirt_spawn_region, margin: 0.006, min_distance: 0.013}
    - {body: dirt_3, region: dirt_spawn_region, margin: 0.006, min_distance: 0.013}
    - {body: dirt_4, region: dirt_spawn_region, margin: 0.006, min_distance: 0.013}
  min_distance: 0.1
  park: [rubbish]
success:
  - {predicate: all_inside_region, bodies: [dirt_0, dirt_1, dirt_2, dirt_3, dirt_4], region: dustpan_region}
