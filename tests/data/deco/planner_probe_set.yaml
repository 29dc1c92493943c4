# A second set of instructions for the symbolic planner, written after the first tuning round on
# planner_dev_set.yaml (same format, see there) to probe wordings that set had not tried; the
# failures it showed were fixed in the second round, so it is a regression set, not a held-out
# one. Categories group requests by domain. Round 3 (p3_, 25 items) was measured before any fix
# for it: 19 / 25 (76 %), every miss a typed error (unknown_word 4, unparsable 2), no wrong plan.
scenes:
  p1_chest_one_block: {from_task: put_in_without_close, variation: bottom}
  p1_chest_two_blocks: {from_task: put_two_in_same, variation: bottom}
  p1_block_in_middle: {from_task: take_out_without_close, variation: middle}
  p1_two_in_top: {from_task: take_two_out_of_same, variation: top}
  p1_diff_bm: {from_task: take_two_out_of_different, variation: bottom_middle}
  p1_groceries: {from_task: box_in_cupboard, variation: spam}
  p1_exch: {from_task: box_exchange, variation: default}
  p1_rub: {from_task: sweep_and_drop, variation: default}
  p1_broom: {from_task: retrieve_and_sweep, variation: default}
  p1_jello_mid: {from_task: transfer_box, variation: middle}
  p1_top_open: {drawers: {bottom: 0.0, middle: 0.0, top: 0.24}, objects: {block_a: chest_top}}
  p2_one: {from_task: put_in_without_close, variation: bottom}
  p2_two: {from_task: put_two_in_same, variation: bottom}
  p2_inmid: {from_task: take_out_without_close, variation: middle}
  p2_intop: {from_task: take_out_without_close, variation: top}
  p2_twotop: {from_task: take_two_out_of_same, variation: top}
  p2_diff: {from_task: take_two_out_of_different, variation: top_bottom}
  p2_groc: {from_task: box_in_cupboard, variation: spam}
  p2_exch: {from_task: box_exchange, variation: default}
  p2_rub: {from_task: sweep_and_drop, variation: default}
  p2_broom: {from_task: retrieve_and_sweep, variation: default}
  p2_jtop: {from_task: transfer_box, variation: top}
  p3_one: {from_task: put_in_without_close, variation: bottom}
  p3_two: {from_task: put_two_in_same, variation: bottom}
  p3_intop: {from_task: take_out_without_close, variation: top}
  p3_inbot: {from_task: take_out_without_close, variation: bottom}
  p3_twomid: {from_task: take_two_out_of_same, variation: middle}
  p3_diff: {from_task: take_two_out_of_different, variation: middle_top}
  p3_groc: {from_task: box_in_cupboard, variation: spam}
  p3_exch: {from_task: box_exchange, variation: default}
  p3_rub: {from_task: sweep_and_drop, variation: default}
  p3_broom: {from_task: retrieve_and_sweep, variation: default}
  p3_jbot: {from_task: transfer_box, variation: bottom}
items:
  - {category: put_in, scene: p1_chest_one_block, text: "Can you place the block into the top drawer and then close the drawer?",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top]}
  - {category: put_in, scene: p1_chest_one_block, text: "I want the cube inside the bottom drawer",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a]}
  - {category: put_in, scene: p1_chest_one_block, text: "put the red block in the middle drawer",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a]}
  - {category: put_in, scene: p1_chest_one_block, text: "move the block into the top drawer, then shut the top drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top]}
  - {category: put_in, scene: p1_chest_one_block, text: "Open the middle drawer. Put the block in. Close it.",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, close_drawer middle]}
  - {category: put_in, scene: p1_chest_one_block, text: "put the block in the drawer at the bottom",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a]}
  - {category: put_in, scene: p1_chest_one_block, text: "drop the block in the bottom drawer and close the drawer afterwards",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom]}
  - {category: put_in, scene: p1_chest_one_block, text: "deposit the cube into the uppermost drawer and close it up again",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top]}
  - {category: put_in, scene: p1_chest_one_block, text: "put the block into the top drawer, but leave the drawer open",
     expect: [open_drawer top, put_in_opened_drawer top block_a]}
  - {category: take_out, scene: p1_block_in_middle, text: "get the block from the middle drawer and close the drawer",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, close_drawer middle]}
  - {category: take_out, scene: p1_block_in_middle, text: "take out the block that's in the middle drawer",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a]}
  - {category: take_out, scene: p1_block_in_middle, text: "Pull the block out of the middle drawer and put it on the chest.",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a]}
  - {category: take_out, scene: p1_block_in_middle, text: "remove the cube from the middle drawer and place it in the bottom drawer",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, close_drawer middle, open_drawer bottom, put_in_opened_drawer bottom block_a]}
  - {category: take_out, scene: p1_two_in_top, text: "take every block out of the top drawer",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, take_out_of_opened_drawer top block_b]}
  - {category: take_out, scene: p1_two_in_top, text: "clear out the top drawer and close it",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, take_out_of_opened_drawer top block_b, close_drawer top]}
  - {category: take_out, scene: p1_diff_bm, text: "take the blocks out of the bottom drawer and the middle drawer",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a, close_drawer bottom, open_drawer middle, take_out_of_opened_drawer middle block_b]}
  - {category: two_blocks, scene: p1_chest_two_blocks, text: "put the two cubes into the top drawer and close it",
     expect: [open_drawer top, put_in_opened_drawer top block_a, put_in_opened_drawer top block_b, close_drawer top]}
  - {category: two_blocks, scene: p1_chest_two_blocks, text: "put one block in the middle drawer and one in the bottom drawer",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, close_drawer middle, open_drawer bottom, put_in_opened_drawer bottom block_b]}
  - {category: two_blocks, scene: p1_chest_two_blocks, text: "store a cube in the top drawer, and the other cube in the bottom drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top, open_drawer bottom, put_in_opened_drawer bottom block_b]}
  - {category: two_blocks, scene: p1_chest_two_blocks, text: "place both of the blocks into the middle drawer",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, put_in_opened_drawer middle block_b]}
  - {category: cupboard, scene: p1_groceries, text: "put the sugar and the spam into the cupboard",
     expect: [box_in_cupboard sugar, box_in_cupboard spam]}
  - {category: cupboard, scene: p1_groceries, text: "stow the strawberry jello in the cabinet",
     expect: [box_in_cupboard strawberry_jello]}
  - {category: cupboard, scene: p1_groceries, text: "place the spam on the shelf and the sugar beside it",
     expect: [box_in_cupboard spam, box_in_cupboard sugar]}
  - {category: cupboard, scene: p1_exch, text: "swap the spam with the sugar",
     expect: [box_out_of_cupboard sugar, box_in_cupboard spam]}
  - {category: cupboard, scene: p1_exch, text: "take the sugar out and put the spam in the cupboard",
     expect: [box_out_of_cupboard sugar, box_in_cupboard spam]}
  - {category: cupboard, scene: p1_exch, text: "put the spam in the cupboard and take the sugar out",
     expect: [box_in_cupboard spam, box_out_of_cupboard sugar]}
  - {category: rubbish_broom, scene: p1_rub, text: "throw away the trash and sweep the dirt into the dustpan",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}
  - {category: rubbish_broom, scene: p1_rub, text: "sweep up all the dirt",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}
  - {category: rubbish_broom, scene: p1_rub, text: "put the rubbish into the dust pan",
     expect: [rubbish_in_dustpan]}
  - {category: rubbish_broom, scene: p1_rub, text: "clean the table please, rubbish first and then the dirt",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}
  - {category: rubbish_broom, scene: p1_broom, text: "get the broom out of the cupboard and sweep up the dust",
     expect: [broom_out_of_cupboard, sweep_to_dustpan]}
  - {category: rubbish_broom, scene: p1_broom, text: "sweep the table",
     expect: [broom_out_of_cupboard, sweep_to_dustpan]}
  - {category: jello_transfer, scene: p1_jello_mid, text: "put the strawberry jello from the middle drawer in the cupboard",
     expect: [open_drawer middle, box_out_of_opened_drawer middle strawberry_jello, box_in_cupboard strawberry_jello]}
  - {category: jello_transfer, scene: p1_jello_mid, text: "move the jello box into the cupboard",
     expect: [open_drawer middle, box_out_of_opened_drawer middle strawberry_jello, box_in_cupboard strawberry_jello]}
  - {category: jello_transfer, scene: p1_jello_mid, text: "take out the jello from the middle drawer, close the drawer, and put the jello in the cupboard",
     expect: [open_drawer middle, box_out_of_opened_drawer middle strawberry_jello, close_drawer middle, box_in_cupboard strawberry_jello]}
  - {category: drawers_only, scene: p1_top_open, text: "close the top drawer",
     expect: [close_drawer top]}
  - {category: drawers_only, scene: p1_top_open, text: "shut the drawer that is open",
     expect: [close_drawer top]}
  - {category: drawers_only, scene: p1_top_open, text: "push all the drawers shut",
     expect: [close_drawer top]}
  - {category: drawers_only, scene: p1_top_open, text: "put the block in the open drawer and close it",
     expect: [put_in_opened_drawer top block_a, close_drawer top]}
  - {category: drawers_only, scene: p1_chest_one_block, text: "open the bottom drawer then close it and open the middle one",
     expect: [open_drawer bottom, close_drawer bottom, open_drawer middle]}
  - {category: drawers_only, scene: p1_chest_one_block, text: "please open the top drawer for me",
     expect: [open_drawer top]}
  - {category: drawers_only, scene: p1_chest_one_block, text: "Opening the top drawer and placing the block inside",
     expect: [open_drawer top, put_in_opened_drawer top block_a]}
  - {category: put_in, scene: p2_one, text: "Would you mind putting the block in the top drawer?",
     expect: [open_drawer top, put_in_opened_drawer top block_a]}
  - {category: put_in, scene: p2_one, text: "Put the block inside the lower drawer then shut the drawer",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom]}
  - {category: put_in, scene: p2_one, text: "place the cube into the central drawer and close that drawer",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, close_drawer middle]}
  - {category: put_in, scene: p2_one, text: "the block should go into the top drawer, and the drawer should be closed afterwards",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top]}
  - {category: put_in, scene: p2_one, text: "Open the bottom drawer, insert the cube and close the drawer.",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom]}
  - {category: put_in, scene: p2_one, text: "set the block down inside the middle drawer",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a]}
  - {category: put_in, scene: p2_one, text: "put the block from the chest in the top drawer and keep it open",
     expect: [open_drawer top, put_in_opened_drawer top block_a]}
  - {category: take_out, scene: p2_inmid, text: "take the block out of the middle drawer, then close the middle drawer",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, close_drawer middle]}
  - {category: take_out, scene: p2_intop, text: "remove the block from the top drawer and set it on top of the chest, then close the drawer",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, close_drawer top]}
  - {category: take_out, scene: p2_intop, text: "pick up the block from the top drawer and place it on the chest",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a]}
  - {category: take_out, scene: p2_intop, text: "could you open the top drawer and take the cube out of it, then close it",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, close_drawer top]}
  - {category: take_out, scene: p2_twotop, text: "remove both blocks from the top drawer, then close it",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, take_out_of_opened_drawer top block_b, close_drawer top]}
  - {category: take_out, scene: p2_twotop, text: "take the red block and the blue block out of the top drawer",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, take_out_of_opened_drawer top block_b]}
  - {category: take_out, scene: p2_twotop, text: "take the blue block out of the top drawer",
     expect: [open_drawer top, take_out_of_opened_drawer top block_b]}
  - {category: take_out, scene: p2_diff, text: "empty both the top and the bottom drawers",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, close_drawer top, open_drawer bottom, take_out_of_opened_drawer bottom block_b]}
  - {category: take_out, scene: p2_diff, text: "get the block out of the top drawer and then the one out of the bottom drawer",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, close_drawer top, open_drawer bottom, take_out_of_opened_drawer bottom block_b]}
  - {category: two_blocks, scene: p2_two, text: "put the red block in the top drawer and the blue one in the bottom drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top, open_drawer bottom, put_in_opened_drawer bottom block_b]}
  - {category: two_blocks, scene: p2_two, text: "put the blue block in the middle drawer",
     expect: [open_drawer middle, put_in_opened_drawer middle block_b]}
  - {category: two_blocks, scene: p2_two, text: "put both blocks in the bottom drawer, then close it",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, put_in_opened_drawer bottom block_b, close_drawer bottom]}
  - {category: two_blocks, scene: p2_two, text: "put the blocks away in the top drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a, put_in_opened_drawer top block_b]}
  - {category: cupboard, scene: p2_groc, text: "put the spam in the cupboard, then the sugar, then the jello",
     expect: [box_in_cupboard spam, box_in_cupboard sugar, box_in_cupboard strawberry_jello]}
  - {category: cupboard, scene: p2_groc, text: "store the yellow box in the cupboard",
     expect: [box_in_cupboard sugar]}
  - {category: cupboard, scene: p2_groc, text: "load the spam and the sugar into the cupboard",
     expect: [box_in_cupboard spam, box_in_cupboard sugar]}
  - {category: cupboard, scene: p2_exch, text: "switch the sugar and the spam around",
     expect: [box_out_of_cupboard sugar, box_in_cupboard spam]}
  - {category: cupboard, scene: p2_exch, text: "take out the sugar and put it on the table",
     expect: [box_out_of_cupboard sugar]}
  - {category: cupboard, scene: p2_exch, text: "put the spam into the cupboard too",
     expect: [box_in_cupboard spam]}
  - {category: rubbish_broom, scene: p2_rub, text: "dispose of the rubbish in the dustpan, then sweep the dirt into it",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}
  - {category: rubbish_broom, scene: p2_rub, text: "pick up the trash and put it in the dustpan",
     expect: [rubbish_in_dustpan]}
  - {category: rubbish_broom, scene: p2_rub, text: "sweep the dust into the pan",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}
  - {category: rubbish_broom, scene: p2_broom, text: "retrieve the broom from the cupboard, then sweep the table",
     expect: [broom_out_of_cupboard, sweep_to_dustpan]}
  - {category: rubbish_broom, scene: p2_broom, text: "brush the dirt into the dustpan",
     expect: [broom_out_of_cupboard, sweep_to_dustpan]}
  - {category: jello_transfer, scene: p2_jtop, text: "get the jello out of the top drawer and store it in the cabinet",
     expect: [open_drawer top, box_out_of_opened_drawer top strawberry_jello, box_in_cupboard strawberry_jello]}
  - {category: jello_transfer, scene: p2_jtop, text: "the strawberry jello needs to go from the top drawer to the cupboard",
     expect: [open_drawer top, box_out_of_opened_drawer top strawberry_jello, box_in_cupboard strawberry_jello]}
  - {category: jello_transfer, scene: p2_jtop, text: "move the jello from the drawer into the cupboard",
     expect: [open_drawer top, box_out_of_opened_drawer top strawberry_jello, box_in_cupboard strawberry_jello]}
  - {category: drawers_only, scene: p2_one, text: "open the top drawer and close it again",
     expect: [open_drawer top, close_drawer top]}
  - {category: drawers_only, scene: p2_one, text: "open and close the middle drawer",
     expect: [open_drawer middle, close_drawer middle]}
  - {category: drawers_only, scene: p2_one, text: "pull out the bottom drawer",
     expect: [open_drawer bottom]}
  - {category: round3, scene: p3_one, text: "hey robot, put that block in the top drawer please",
     expect: [open_drawer top, put_in_opened_drawer top block_a]}
  - {category: round3, scene: p3_one, text: "place the block in the bottom drawer and make sure to close it",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom]}
  - {category: round3, scene: p3_one, text: "Open the top drawer, put the cube inside, and shut the drawer when finished.",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top]}
  - {category: round3, scene: p3_one, text: "store the block in the middle drawer without closing it",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a]}
  - {category: round3, scene: p3_intop, text: "grab the cube out of the top drawer and leave it on top of the chest",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a]}
  - {category: round3, scene: p3_intop, text: "take the block from the top drawer and close the drawer behind you",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, close_drawer top]}
  - {category: round3, scene: p3_inbot, text: "I need the block out of the bottom drawer",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a]}
  - {category: round3, scene: p3_inbot, text: "move the block that is in the bottom drawer up to the top drawer",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a, close_drawer bottom, open_drawer top, put_in_opened_drawer top block_a]}
  - {category: round3, scene: p3_twomid, text: "take both of the cubes out of the middle drawer and shut it",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, take_out_of_opened_drawer middle block_b, close_drawer middle]}
  - {category: round3, scene: p3_twomid, text: "take the blocks out of the middle drawer one at a time",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, take_out_of_opened_drawer middle block_b]}
  - {category: round3, scene: p3_diff, text: "empty the middle drawer, close it, then empty the top drawer",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, close_drawer middle, open_drawer top, take_out_of_opened_drawer top block_b]}
  - {category: round3, scene: p3_diff, text: "take the red block out of the middle drawer and the blue block out of the top drawer",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, close_drawer middle, open_drawer top, take_out_of_opened_drawer top block_b]}
  - {category: round3, scene: p3_two, text: "put the blue block in the top drawer and the red one in the middle drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_b, close_drawer top, open_drawer middle, put_in_opened_drawer middle block_a]}
  - {category: round3, scene: p3_two, text: "stash both cubes in the lowest drawer and close it",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, put_in_opened_drawer bottom block_b, close_drawer bottom]}
  - {category: round3, scene: p3_groc, text: "put away all three groceries in the cupboard",
     expect: [box_in_cupboard spam, box_in_cupboard strawberry_jello, box_in_cupboard sugar]}
  - {category: round3, scene: p3_groc, text: "put the spam in the cabinet and then place the sugar next to the spam",
     expect: [box_in_cupboard spam, box_in_cupboard sugar]}
  - {category: round3, scene: p3_groc, text: "first the sugar goes into the cupboard, then the spam",
     expect: [box_in_cupboard sugar, box_in_cupboard spam]}
  - {category: round3, scene: p3_exch, text: "swap the box in the cupboard with the spam",
     expect: [box_out_of_cupboard sugar, box_in_cupboard spam]}
  - {category: round3, scene: p3_exch, text: "get the sugar out of the cupboard",
     expect: [box_out_of_cupboard sugar]}
  - {category: round3, scene: p3_rub, text: "drop the rubbish into the dustpan and sweep up",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}
  - {category: round3, scene: p3_rub, text: "sweep all the dust and the trash into the dustpan",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}
  - {category: round3, scene: p3_broom, text: "take out the broom and sweep",
     expect: [broom_out_of_cupboard, sweep_to_dustpan]}
  - {category: round3, scene: p3_broom, text: "sweep the dirt on the table into the dustpan with the broom",
     expect: [broom_out_of_cupboard, sweep_to_dustpan]}
  - {category: round3, scene: p3_jbot, text: "bring the jello from the bottom drawer over to the cupboard",
     expect: [open_drawer bottom, box_out_of_opened_drawer bottom strawberry_jello, box_in_cupboard strawberry_jello]}
  - {category: round3, scene: p3_jbot, text: "open the lowest drawer, remove the jello, put it in the cupboard, and close the drawer",
     expect: [open_drawer bottom, box_out_of_opened_drawer bottom strawberry_jello, box_in_cupboard strawberry_jello, close_drawer bottom]}
