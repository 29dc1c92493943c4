# What each container holds at once, for the planner's preconditions (src/deco/skill_model.cc).
# A container holds one object per placement slot: lateral offsets (metres, along the container's
# width from its centre) spaced so that the open fingers, which reach `finger_reach` to each side
# of the hand, clear a neighbour of half-thickness `neighbour_half_width`, and that keep the
# object inside the container's success region (`region_half_width`). Measured and checked in
# simulation by tests/deco/container_capacity_test.cc: the slots are derived from the scene model
# (region site, object sizes), every slot is filled, physics settles, and every object must end
# inside the region without interpenetration. The scripted skills place into the first free slot
# (src/demo/cupboard_skills.cc, src/demo/drawer_skills.cc).
cupboard:
  region: cupboard_region
  objects: [strawberry_jello, spam, sugar]   # groceries lie top face to the opening
  finger_reach: 0.062          # the horizontal hand's open fingers, from the TCP
  slot_spacing: 0.11
  lateral_slots: [0.0, -0.11, 0.11]
  capacity: 3
drawer:
  region: drawer_top_region    # the three drawers share their interior
  objects: [block_a, block_b]  # blocks are placed top-down
  finger_reach: 0.062
  slot_spacing: 0.08
  lateral_slots: [0.0, 0.08, -0.08]
  capacity: 3
