# Held-out set of the symbolic planner (issue 13, part 2), same format as planner_dev_set.yaml
# (see there). Written on 2026-12-18 before any of that day's fixes, in the voice of users who
# never saw the lexicon: synonyms, pronouns, "the other", ordinals, participial clauses
# ("closing it afterwards"), generic nouns ("item", "thing", "stuff"), and compositions that are
# in no task file. The first measurement, before any fix, is recorded in docs/planner.md and
# results/planner_accuracy_heldout_before.md; every item keeps its expectation as written.
# Categories: h_drawer (one block, drawers), h_two (two blocks), h_out (taking out), h_generic
# (generic nouns), h_empty ("empty"), h_kitchen (groceries), h_sweep, h_cross (domains mixed),
# h_refuse (no correct plan: the typed status).

scenes:
  h_one: {from_task: put_in_without_close, variation: bottom}
  h_two: {from_task: put_two_in_same, variation: bottom}
  h_inbot: {from_task: take_out_without_close, variation: bottom}
  h_intop: {from_task: take_out_without_close, variation: top}
  h_inmid: {from_task: take_out_without_close, variation: middle}
  h_twomid: {from_task: take_two_out_of_same, variation: middle}
  h_diff_tb: {from_task: take_two_out_of_different, variation: top_bottom}
  h_groc: {from_task: box_in_cupboard, variation: spam}
  h_exch: {from_task: box_exchange, variation: default}
  h_rub: {from_task: sweep_and_drop, variation: default}
  h_broom: {from_task: retrieve_and_sweep, variation: default}
  h_jmid: {from_task: transfer_box, variation: middle}
  h_jtop: {from_task: transfer_box, variation: top}
  h_item_bot: {from_task: take_item_out_of_drawer, variation: bottom}
  h_mid_open_block_in:
    drawers: {bottom: 0.0, middle: 0.24, top: 0.0}
    objects: {block_a: "drawer:middle"}
  h_top_open:
    drawers: {bottom: 0.0, middle: 0.0, top: 0.24}
    objects: {block_a: chest_top}
  h_block_and_jello:
    drawers: {bottom: 0.0, middle: 0.0, top: 0.0}
    objects: {block_a: chest_top, strawberry_jello: table}

items:
  # ---------------------------------------------------------------- one block
  - {category: h_drawer, scene: h_one,
     text: "Would you slip the block into the middle drawer and then push it shut?",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, close_drawer middle]}
  - {category: h_drawer, scene: h_one,
     text: "the cube belongs in the top drawer; close it when you're done",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top]}
  - {category: h_drawer, scene: h_one,
     text: "open the middle drawer and leave it open, then put the block in it",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a]}
  - {category: h_drawer, scene: h_one,
     text: "put the block into the lowest drawer, closing it afterwards",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom]}
  - {category: h_drawer, scene: h_one,
     text: "open the second drawer from the top",
     expect: [open_drawer middle]}
  - {category: h_drawer, scene: h_one,
     text: "put the block in the top drawer, then take it out again and put it in the bottom drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a, take_out_of_opened_drawer top block_a, close_drawer top, open_drawer bottom, put_in_opened_drawer bottom block_a]}
  - {category: h_drawer, scene: h_top_open,
     text: "drop the block into the open drawer, then close every drawer",
     expect: [put_in_opened_drawer top block_a, close_drawer top]}
  - {category: h_drawer, scene: h_mid_open_block_in,
     text: "close the drawer that's open",
     expect: [close_drawer middle]}

  # ---------------------------------------------------------------- two blocks
  - {category: h_two, scene: h_two,
     text: "put one block in the bottom drawer, closing it afterwards, and the other one in the middle drawer",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom, open_drawer middle, put_in_opened_drawer middle block_b]}
  - {category: h_two, scene: h_two,
     text: "stash a block in the middle drawer, closing it afterwards, then the other block goes into the top drawer",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, close_drawer middle, open_drawer top, put_in_opened_drawer top block_b]}
  - {category: h_two, scene: h_two,
     text: "put the first block in the top drawer and the second one in the bottom drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top, open_drawer bottom, put_in_opened_drawer bottom block_b]}
  - {category: h_two, scene: h_two,
     text: "place both cubes in the bottom drawer and leave it open",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, put_in_opened_drawer bottom block_b]}
  - {category: h_two, scene: h_two,
     text: "put the red block in the bottom drawer and the blue one in the top drawer, closing both",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom, open_drawer top, put_in_opened_drawer top block_b, close_drawer top]}
  - {category: h_two, scene: h_two,
     text: "put the blue cube into the middle drawer and keep the red one on the chest",
     expect: [open_drawer middle, put_in_opened_drawer middle block_b]}
  - {category: h_two, scene: h_two,
     text: "Put a block in the top drawer. Put the remaining block in the middle drawer. Close both drawers.",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top, open_drawer middle, put_in_opened_drawer middle block_b, close_drawer middle]}
  - {category: h_two, scene: h_two,
     text: "put one of the blocks in the top drawer and shut it, the other one goes in the bottom drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top, open_drawer bottom, put_in_opened_drawer bottom block_b]}

  # ---------------------------------------------------------------- taking out
  - {category: h_out, scene: h_intop,
     text: "move the block from the top drawer to the middle one",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, close_drawer top, open_drawer middle, put_in_opened_drawer middle block_a]}
  - {category: h_out, scene: h_intop,
     text: "take the block out of the top drawer, shut it, and then put the block into the bottom drawer and leave that drawer open",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, close_drawer top, open_drawer bottom, put_in_opened_drawer bottom block_a]}
  - {category: h_out, scene: h_diff_tb,
     text: "remove the block in the top drawer and then the one in the bottom drawer",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, close_drawer top, open_drawer bottom, take_out_of_opened_drawer bottom block_b]}
  - {category: h_out, scene: h_twomid,
     text: "take one block out of the middle drawer and leave the other one in there",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a]}
  - {category: h_out, scene: h_inmid,
     text: "could you shut the middle drawer after taking the block out of it",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, close_drawer middle]}
  - {category: h_out, scene: h_intop,
     text: "take out the block, which is in the top drawer, and set it on top of the chest",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a]}
  - {category: h_out, scene: h_twomid,
     text: "take out both blocks from the middle drawer, put one on the chest and the other in the top drawer",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, take_out_of_opened_drawer middle block_b, close_drawer middle, open_drawer top, put_in_opened_drawer top block_b]}

  # ---------------------------------------------------------------- generic nouns
  - {category: h_generic, scene: h_inbot,
     text: "take the item out of the bottom drawer",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a]}
  - {category: h_generic, scene: h_item_bot,
     text: "take the thing out of the drawer and close it",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a, close_drawer bottom]}
  - {category: h_generic, scene: h_one,
     text: "put the object in the top drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a]}
  - {category: h_generic, scene: h_inbot,
     text: "take the stuff out of the bottom drawer and put it on the chest",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a]}
  - {category: h_generic, scene: h_exch,
     text: "put the thing that is on the table in the cupboard",
     expect: [box_in_cupboard spam]}
  - {category: h_generic, scene: h_jmid,
     text: "take the item out of the drawer and put it in the cupboard",
     expect: [open_drawer middle, box_out_of_opened_drawer middle strawberry_jello, box_in_cupboard strawberry_jello]}
  - {category: h_generic, scene: h_groc,
     text: "put the item in the cupboard",
     expect_status: unparsable}
  - {category: h_generic, scene: h_two,
     text: "put the object in the middle drawer",
     expect_status: unparsable}

  # ---------------------------------------------------------------- empty
  - {category: h_empty, scene: h_inmid,
     text: "empty the middle drawer onto the chest and close it",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, close_drawer middle]}
  - {category: h_empty, scene: h_twomid,
     text: "empty out the middle drawer, then shut it",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, take_out_of_opened_drawer middle block_b, close_drawer middle]}
  - {category: h_empty, scene: h_jtop,
     text: "empty the top drawer into the cupboard",
     expect: [open_drawer top, box_out_of_opened_drawer top strawberry_jello, box_in_cupboard strawberry_jello]}
  - {category: h_empty, scene: h_inbot,
     text: "open the bottom drawer, grab the stuff inside and shut the drawer again",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a, close_drawer bottom]}

  # ---------------------------------------------------------------- groceries
  - {category: h_kitchen, scene: h_groc,
     text: "stow the spam in the cupboard and the sugar as well",
     expect: [box_in_cupboard spam, box_in_cupboard sugar]}
  - {category: h_kitchen, scene: h_groc,
     text: "put the jello into the cupboard, then the spam, and finally the sugar",
     expect: [box_in_cupboard strawberry_jello, box_in_cupboard spam, box_in_cupboard sugar]}
  - {category: h_kitchen, scene: h_groc,
     text: "put every grocery except the sugar into the cupboard",
     expect: [box_in_cupboard spam, box_in_cupboard strawberry_jello]}
  - {category: h_kitchen, scene: h_groc,
     text: "put all three boxes away in the cabinet, starting with the sugar",
     expect: [box_in_cupboard sugar, box_in_cupboard spam, box_in_cupboard strawberry_jello]}
  - {category: h_kitchen, scene: h_groc,
     text: "take the spam and put it in the cupboard; the sugar too",
     expect: [box_in_cupboard spam, box_in_cupboard sugar]}
  - {category: h_kitchen, scene: h_exch,
     text: "swap the positions of the two boxes",
     expect: [box_out_of_cupboard sugar, box_in_cupboard spam]}
  - {category: h_kitchen, scene: h_exch,
     text: "take the sugar out of the cupboard and put the spam in its place",
     expect: [box_out_of_cupboard sugar, box_in_cupboard spam]}
  - {category: h_kitchen, scene: h_exch,
     text: "replace the sugar in the cupboard with the spam",
     expect: [box_out_of_cupboard sugar, box_in_cupboard spam]}

  # ---------------------------------------------------------------- sweeping
  - {category: h_sweep, scene: h_rub,
     text: "throw the trash in the dustpan and then sweep up the dirt",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}
  - {category: h_sweep, scene: h_rub,
     text: "sweep the crumbs into the dustpan, but get rid of the rubbish first",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}
  - {category: h_sweep, scene: h_rub,
     text: "pick up the rubbish and drop it into the dustpan, leaving the dirt where it is",
     expect: [rubbish_in_dustpan]}
  - {category: h_sweep, scene: h_broom,
     text: "fetch the broom from the cupboard and use it to sweep the dirt into the dustpan",
     expect: [broom_out_of_cupboard, sweep_to_dustpan]}
  - {category: h_sweep, scene: h_broom,
     text: "clean up the dirt on the table",
     expect: [broom_out_of_cupboard, sweep_to_dustpan]}

  # ---------------------------------------------------------------- domains mixed
  - {category: h_cross, scene: h_jmid,
     text: "move the jello from the middle drawer into the cupboard and close the drawer",
     expect: [open_drawer middle, box_out_of_opened_drawer middle strawberry_jello, box_in_cupboard strawberry_jello, close_drawer middle]}
  - {category: h_cross, scene: h_jmid,
     text: "get the strawberry jello out of the middle drawer and onto the chest, and leave the drawer open",
     expect: [open_drawer middle, box_out_of_opened_drawer middle strawberry_jello]}
  - {category: h_cross, scene: h_block_and_jello,
     text: "put the block in the top drawer and the jello in the cupboard",
     expect: [open_drawer top, put_in_opened_drawer top block_a, box_in_cupboard strawberry_jello]}
  - {category: h_cross, scene: h_block_and_jello,
     text: "first put the jello away in the cupboard, then tuck the cube into the bottom drawer and close it",
     expect: [box_in_cupboard strawberry_jello, open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom]}

  # ---------------------------------------------------------------- no correct plan
  - {category: h_refuse, scene: h_one,
     text: "open two drawers",
     expect_status: no_plan}
  - {category: h_refuse, scene: h_one,
     text: "pull out the top drawer and the middle drawer and leave them both open",
     expect_status: no_plan}
  - {category: h_refuse, scene: h_groc,
     text: "put the spam in the top drawer",
     expect_status: unknown_object}
