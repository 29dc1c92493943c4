# Source task: drop the rubbish into the dustpan, then sweep the dirt after it.
id: sweep_and_drop_rubbish
kind: source
domain: rubbish
scene: rubbish
variations:
  - {name: default}
instructions:
  - "sweep the dirt and drop the rubbish into the dustpan"
  - "put the rubbish in the dustpan and sweep the dirt into it too"
  - "drop the rubbish in the dustpan, then sweep the dirt in"
chain:
  - {task: rubbish_in_dustpan}
  - {task: sweep_to_dustpan}
initial_state:
  fixtures:
    - {body: dustpan, x: [0.17, 0.23], y: [-0.32, -0.28], yaw: [-1.67, -1.47]}
    - {body: broom_holder, x: [0.32, 0.38], y: [0.22, 0.26]}
  objects:
    - {body: broom, region: broom_holder_slot, margin: 0.001, yaw: [0, 0]}
    - {body: rubbish, region: rubbish_spawn_region, margin: 0.0, yaw: [-0.5, 0.5]}
    - {body: dirt_0, region: dirt_spawn_region, margin: 0.006, min_distance: 0.013}
    - {body: dirt_1, region: dirt_spawn_region, margin: 0.006, min_distance: 0.013}
    - {body: dirt_2, region: dirt_spawn_region, margin: 0.006, min_distance: 0.013}
    - {body: dirt_3, region: dirt_spawn_region, margin: 0.006, min_distance: 0.013}
    - {body: dirt_4, region: dirt_spawn_region, margin: 0.006, min_distance: 0.013}
  min_distance: 0.1
success:
  - {predicate: all_inside_region, bodies: [dirt_0, dirt_1, dirt_2, dirt_3, dirt_4, rubbish], region: dustpan_region}
