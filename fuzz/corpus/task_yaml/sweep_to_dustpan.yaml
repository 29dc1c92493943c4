# Atomic task: pick the broom up from its holder and sweep the five dirt pieces into the dustpan.
id: sweep_to_dustpan
kind: atomic
domain: rubbish
scene: rubbish
skill: sweep_to_dustpan
variations:
  - {name: default}
instructions:
  - "sweep dirt to dustpan"
  - "use the broom to sweep the dirt into the dustpan"
  - "brush the dirt on the table into the dustpan"
half_instructions:
  - "pick up the broom on the table"
  - "sweep dirt to dustpan"
initial_state:
  fixtures:
    - {body: dustpan, x: [0.17, 0.23], y: [-0.32, -0.28], yaw: [-1.67, -1.47]}
    - {body: broom_holder, x: [0.32, 0.38], y: [0.22, 0.26]}
  objects:
    - {body: broom, region: broom_holder_slot, margin: 0.001, yaw: [0, 0]}
    - {body: dirt_0, region: dirt_spawn_region, margin: 0.006, min_distance: 0.013}
    - {body: dirt_1, region: dirt_spawn_region, margin: 0.006, min_distance: 0.013}
    - {body: dirt_2, region: dirt_spawn_region, margin: 0.006, min_distance: 0.013}
    - {body: dirt_3, region: dirt_spawn_region, margin: 0.006, min_distance: 0.013}
    - {body: dirt_4, region: dirt_spawn_region, margin: 0.006, min_distance: 0.013}
  min_distance: 0.1
  park: [rubbish]
success:
  - {predicate: all_inside_region, bodies: [dirt_0, dirt_1, dirt_2, dirt_3, dirt_4], region: dustpan_region}
