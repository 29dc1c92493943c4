# Second held-out set of the symbolic planner (issue 13, part 2), same format as
# planner_dev_set.yaml. Written on 2026-12-18 after the fixes that planner_heldout_set.yaml
# guided (that set is no longer held out: it was measured before the fixes, 34 / 55, and then
# used to find the causes), and measured once before any change for it: the figure in
# docs/planner.md is this set's first, cold measurement.

scenes:
  g_one: {from_task: put_in_without_close, variation: bottom}
  g_two: {from_task: put_two_in_same, variation: bottom}
  g_inbot: {from_task: take_out_without_close, variation: bottom}
  g_inmid: {from_task: take_out_without_close, variation: middle}
  g_twomid: {from_task: take_two_out_of_same, variation: middle}
  g_diff_tb: {from_task: take_two_out_of_different, variation: top_bottom}
  g_groc: {from_task: box_in_cupboard, variation: spam}
  g_exch: {from_task: box_exchange, variation: default}
  g_rub: {from_task: sweep_and_drop, variation: default}
  g_broom: {from_task: retrieve_and_sweep, variation: default}
  g_jmid: {from_task: transfer_box, variation: middle}
  g_jtop: {from_task: transfer_box, variation: top}
  g_mid_open_block_in:
    drawers: {bottom: 0.0, middle: 0.24, top: 0.0}
    objects: {block_a: "drawer:middle"}
  g_block_and_jello:
    drawers: {bottom: 0.0, middle: 0.0, top: 0.0}
    objects: {block_a: chest_top, strawberry_jello: table}

items:
  - {category: g_drawer, scene: g_one,
     text: "Please tuck the cube away in the upper drawer and shut it afterwards.",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top]}
  - {category: g_drawer, scene: g_one,
     text: "pop the block into the bottom drawer but don't close the drawer",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a]}
  - {category: g_drawer, scene: g_one,
     text: "open the third drawer from the top and place the block inside",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a]}
  - {category: g_two, scene: g_two,
     text: "put a block into each of the top and middle drawers",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top, open_drawer middle, put_in_opened_drawer middle block_b]}
  - {category: g_two, scene: g_two,
     text: "put the blue block into the lowest drawer and close it, then put the red block in the top drawer",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_b, close_drawer bottom, open_drawer top, put_in_opened_drawer top block_a]}
  - {category: g_two, scene: g_two,
     text: "move both cubes into the middle drawer, one after the other, then close it",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, put_in_opened_drawer middle block_b, close_drawer middle]}
  - {category: g_out, scene: g_inbot,
     text: "grab the item from the bottom drawer and leave it on the chest, then shut the drawer",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a, close_drawer bottom]}
  - {category: g_out, scene: g_inmid,
     text: "remove whatever is in the middle drawer",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a]}
  - {category: g_out, scene: g_twomid,
     text: "empty the middle drawer and leave it open",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, take_out_of_opened_drawer middle block_b]}
  - {category: g_out, scene: g_diff_tb,
     text: "take out the block from the bottom drawer first, then the one from the top drawer",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_b, close_drawer bottom, open_drawer top, take_out_of_opened_drawer top block_a]}
  - {category: g_out, scene: g_mid_open_block_in,
     text: "lift the cube out of there and push the drawer closed",
     expect: [take_out_of_opened_drawer middle block_a, close_drawer middle]}
  - {category: g_out, scene: g_inbot,
     text: "open the bottom drawer, take everything out of it and close it again",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a, close_drawer bottom]}
  - {category: g_kitchen, scene: g_groc,
     text: "put the sugar and the spam away in the cupboard, sugar first",
     expect: [box_in_cupboard sugar, box_in_cupboard spam]}
  - {category: g_kitchen, scene: g_groc,
     text: "could you store every item in the cupboard",
     expect: [box_in_cupboard spam, box_in_cupboard strawberry_jello, box_in_cupboard sugar]}
  - {category: g_kitchen, scene: g_groc,
     text: "put the yellow box in the cupboard and the blue one too",
     expect: [box_in_cupboard sugar, box_in_cupboard spam]}
  - {category: g_kitchen, scene: g_exch,
     text: "trade the spam and the sugar",
     expect: [box_out_of_cupboard sugar, box_in_cupboard spam]}
  - {category: g_kitchen, scene: g_exch,
     text: "put the spam into the cupboard after taking the sugar out",
     expect: [box_out_of_cupboard sugar, box_in_cupboard spam]}
  - {category: g_sweep, scene: g_rub,
     text: "clear the rubbish off the table into the dustpan and brush up the dust",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}
  - {category: g_sweep, scene: g_rub,
     text: "get rid of the trash",
     expect: [rubbish_in_dustpan]}
  - {category: g_sweep, scene: g_broom,
     text: "bring the broom out of the cabinet",
     expect: [broom_out_of_cupboard]}
  - {category: g_cross, scene: g_jmid,
     text: "transfer the jello box from the middle drawer to the cabinet, then close the drawer",
     expect: [open_drawer middle, box_out_of_opened_drawer middle strawberry_jello, box_in_cupboard strawberry_jello, close_drawer middle]}
  - {category: g_cross, scene: g_jtop,
     text: "open the top drawer, take the box out, and leave it on the chest with the drawer open",
     expect: [open_drawer top, box_out_of_opened_drawer top strawberry_jello]}
  - {category: g_cross, scene: g_block_and_jello,
     text: "store the cube in the middle drawer and the jello in the cabinet, then shut the drawer",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, box_in_cupboard strawberry_jello, close_drawer middle]}
  - {category: g_refuse, scene: g_one,
     text: "open the top drawer and the bottom drawer",
     expect_status: no_plan}
  - {category: g_refuse, scene: g_one,
     text: "put the block in the fourth drawer",
     expect_status: unknown_word}
