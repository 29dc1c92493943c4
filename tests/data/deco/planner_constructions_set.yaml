# Constructions set of the symbolic planner (issue 13, part 2), same format as
# planner_dev_set.yaml: wordings built around five constructions that ended in a typed error
# before (coordinated modifiers sharing one noun, "respectively", planner-chosen drawers
# "different/separate/the same drawer", repetition "twice/three times/do it again", exclusion
# "not/but/except/other than"), with paraphrases, word order and singular/plural variants.
# Every expected plan was worked out from the task's meaning and the planner's documented
# conventions (docs/planner.md: objects named first are handled first; a drawer the planner
# chooses is the one giving the shortest plan, ties to drawers named elsewhere, then the scene's
# order bottom, middle, top), not copied from the planner's output. Items with
# `expect_status` must end in that typed error, never a plan.

scenes:
  c_two: {from_task: put_two_in_same, variation: bottom}            # block_a (red), block_b (blue) on the chest
  c_one: {from_task: put_in_without_close, variation: bottom}       # block_a on the chest
  c_diff_mt: {from_task: take_two_out_of_different, variation: middle_top}  # block_a middle, block_b top
  c_groc_table: {from_task: box_in_cupboard, variation: spam}       # spam, jello, sugar on the table
  c_groc_in:
    objects: {spam: cupboard, sugar: cupboard, strawberry_jello: table}
  c_top_open_two:
    drawers: {bottom: 0.0, middle: 0.0, top: 0.24}
    objects: {block_a: chest_top, block_b: chest_top}
  c_a_in_middle:
    drawers: {bottom: 0.0, middle: 0.0, top: 0.0}
    objects: {block_a: "drawer:middle", block_b: chest_top}
  c_a_in_top:
    drawers: {bottom: 0.0, middle: 0.0, top: 0.0}
    objects: {block_a: "drawer:top"}
  c_top_open_bottom_ajar:
    drawers: {bottom: 0.08, middle: 0.0, top: 0.24}
    objects: {block_a: chest_top}
  c_top_open:
    drawers: {bottom: 0.0, middle: 0.0, top: 0.24}
    objects: {block_a: chest_top}

items:
  # ------------------------------------------------ 1. coordinated modifiers sharing one noun
  - {category: coordination, scene: c_two,
     text: "put the red and the blue block in the top drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a, put_in_opened_drawer top block_b]}
  - {category: coordination, scene: c_two,
     text: "put the red and blue blocks into the middle drawer and close it",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, put_in_opened_drawer middle block_b, close_drawer middle]}
  - {category: coordination, scene: c_two,
     text: "place the blue and the red cube in the bottom drawer",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_b, put_in_opened_drawer bottom block_a]}
  - {category: coordination, scene: c_two,
     text: "put the red and the blue ones in the top drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a, put_in_opened_drawer top block_b]}
  - {category: coordination, scene: c_top_open_bottom_ajar,
     text: "close the top and the bottom drawer",
     expect: [close_drawer top, close_drawer bottom]}
  - {category: coordination, scene: c_diff_mt,
     text: "take the red and the blue block out of the middle and top drawers",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, close_drawer middle, open_drawer top, take_out_of_opened_drawer top block_b]}
  - {category: coordination, scene: c_two,
     text: "put the red and blue blocks in the top and the bottom drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top, open_drawer bottom, put_in_opened_drawer bottom block_b]}
  - {category: coordination, scene: c_two,
     text: "put the red and the green block in the top drawer",
     expect_status: unknown_word}
  # ------------------------------------------------ 2. respectively
  - {category: respectively, scene: c_two,
     text: "put the red and the blue block in the top and bottom drawers respectively",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top, open_drawer bottom, put_in_opened_drawer bottom block_b]}
  - {category: respectively, scene: c_two,
     text: "put the blue block and the red block in the middle and top drawers, respectively",
     expect: [open_drawer middle, put_in_opened_drawer middle block_b, close_drawer middle, open_drawer top, put_in_opened_drawer top block_a]}
  - {category: respectively, scene: c_two,
     text: "respectively, put the red and blue cubes into the bottom and middle drawers",
     expect_status: unparsable}
  - {category: respectively, scene: c_two,
     text: "move the red and the blue block to the bottom drawer and the top drawer respectively",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom, open_drawer top, put_in_opened_drawer top block_b]}
  - {category: respectively, scene: c_two,
     text: "put the blocks in the top and middle drawers respectively and close them",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top, open_drawer middle, put_in_opened_drawer middle block_b, close_drawer middle]}
  - {category: respectively, scene: c_two,
     text: "put the red block and the blue block in the top and bottom drawer respectively",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top, open_drawer bottom, put_in_opened_drawer bottom block_b]}
  - {category: respectively, scene: c_two,
     text: "put both the red and the blue block respectively in the top and bottom drawers",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top, open_drawer bottom, put_in_opened_drawer bottom block_b]}
  - {category: respectively, scene: c_diff_mt,
     text: "take the red block and the blue block out of the middle and the top drawer, respectively, and put them on the chest",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, close_drawer middle, open_drawer top, take_out_of_opened_drawer top block_b]}
  - {category: respectively, scene: c_diff_mt,
     text: "take the blocks out of the middle and top drawers respectively",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, close_drawer middle, open_drawer top, take_out_of_opened_drawer top block_b]}
  - {category: respectively, scene: c_diff_mt,
     text: "take the blocks out of the top and middle drawers respectively",
     expect: [open_drawer top, take_out_of_opened_drawer top block_b, close_drawer top, open_drawer middle, take_out_of_opened_drawer middle block_a]}
  - {category: respectively, scene: c_diff_mt,
     text: "take the blocks out of the middle, top and bottom drawers respectively",
     expect_status: unparsable}
  - {category: respectively, scene: c_two,
     text: "put the red and the blue block in the top drawer respectively",
     expect_status: unparsable}
  # ------------------------------------------------ 3. planner-chosen drawers
  - {category: chosen_drawers, scene: c_two,
     text: "put the blocks in different drawers",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom, open_drawer middle, put_in_opened_drawer middle block_b]}
  - {category: chosen_drawers, scene: c_two,
     text: "put the two blocks into two different drawers",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom, open_drawer middle, put_in_opened_drawer middle block_b]}
  - {category: chosen_drawers, scene: c_two,
     text: "store both cubes in separate drawers",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom, open_drawer middle, put_in_opened_drawer middle block_b]}
  - {category: chosen_drawers, scene: c_top_open_two,
     text: "put each block in a different drawer",
     expect: [put_in_opened_drawer top block_a, close_drawer top, open_drawer bottom, put_in_opened_drawer bottom block_b]}
  - {category: chosen_drawers, scene: c_a_in_middle,
     text: "put the blocks in different drawers",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_b]}
  - {category: chosen_drawers, scene: c_a_in_middle,
     text: "put both blocks in the same drawer",
     expect: [open_drawer middle, put_in_opened_drawer middle block_b]}
  - {category: chosen_drawers, scene: c_two,
     text: "put both blocks in the same drawer",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, put_in_opened_drawer bottom block_b]}
  - {category: chosen_drawers, scene: c_two,
     text: "put the blocks in one drawer and close it",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, put_in_opened_drawer bottom block_b, close_drawer bottom]}
  - {category: chosen_drawers, scene: c_two,
     text: "put the red block in the top drawer and the blue one in a different drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top, open_drawer bottom, put_in_opened_drawer bottom block_b]}
  - {category: chosen_drawers, scene: c_a_in_top,
     text: "take the block out of the top drawer and put it in another drawer",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, close_drawer top, open_drawer bottom, put_in_opened_drawer bottom block_a]}
  - {category: chosen_drawers, scene: c_two,
     text: "put the blocks in different drawers, not the bottom one",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, close_drawer middle, open_drawer top, put_in_opened_drawer top block_b]}
  - {category: chosen_drawers, scene: c_two,
     text: "place each cube in its own drawer",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom, open_drawer middle, put_in_opened_drawer middle block_b]}
  - {category: chosen_drawers, scene: c_two,
     text: "put the red one and the blue one in different drawers and close them",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom, open_drawer middle, put_in_opened_drawer middle block_b, close_drawer middle]}
  - {category: chosen_drawers, scene: c_two,
     text: "put both blocks in different drawers then close all drawers",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom, open_drawer middle, put_in_opened_drawer middle block_b, close_drawer middle]}
  - {category: chosen_drawers, scene: c_two,
     text: "put the blocks into the same drawer, the top one",
     expect: [open_drawer top, put_in_opened_drawer top block_a, put_in_opened_drawer top block_b]}
  - {category: chosen_drawers, scene: c_two,
     text: "put the red block in a drawer and the blue one in the same drawer",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, put_in_opened_drawer bottom block_b]}
  - {category: chosen_drawers, scene: c_two,
     text: "put the red block in a drawer and the blue one in a different drawer",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom, open_drawer middle, put_in_opened_drawer middle block_b]}
  - {category: chosen_drawers, scene: c_one,
     text: "put the block in different drawers",
     expect_status: unparsable}
  # ------------------------------------------------ 4. repetition
  - {category: repetition, scene: c_two,
     text: "open and close the top drawer twice",
     expect: [open_drawer top, close_drawer top, open_drawer top, close_drawer top]}
  - {category: repetition, scene: c_two,
     text: "open the middle drawer and shut it, two times",
     expect: [open_drawer middle, close_drawer middle, open_drawer middle, close_drawer middle]}
  - {category: repetition, scene: c_two,
     text: "open the bottom drawer, close it, then do it again",
     expect: [open_drawer bottom, close_drawer bottom, open_drawer bottom, close_drawer bottom]}
  - {category: repetition, scene: c_two,
     text: "open the top drawer and close it three times",
     expect: [open_drawer top, close_drawer top, open_drawer top, close_drawer top, open_drawer top, close_drawer top]}
  - {category: repetition, scene: c_one,
     text: "put the block in the top drawer, take it out again and repeat that",
     expect: [open_drawer top, put_in_opened_drawer top block_a, take_out_of_opened_drawer top block_a, put_in_opened_drawer top block_a, take_out_of_opened_drawer top block_a]}
  - {category: repetition, scene: c_top_open,
     text: "close the top drawer once",
     expect: [close_drawer top]}
  - {category: repetition, scene: c_two,
     text: "open the top drawer and close it, and do that once more",
     expect: [open_drawer top, close_drawer top, open_drawer top, close_drawer top]}
  - {category: repetition, scene: c_two,
     text: "open and then close the bottom drawer two times",
     expect: [open_drawer bottom, close_drawer bottom, open_drawer bottom, close_drawer bottom]}
  - {category: repetition, scene: c_two,
     text: "open the top drawer twice",
     expect_status: unparsable}
  - {category: repetition, scene: c_one,
     text: "put the block in the top drawer twice",
     expect_status: unparsable}
  - {category: repetition, scene: c_two,
     text: "open the top drawer and close it, then repeat it twice",
     expect_status: unparsable}
  # ------------------------------------------------ 5. exclusion
  - {category: exclusion, scene: c_groc_in,
     text: "take the spam out of the cupboard, not the sugar",
     expect: [box_out_of_cupboard spam]}
  - {category: exclusion, scene: c_two,
     text: "put every block but the red one in the bottom drawer",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_b]}
  - {category: exclusion, scene: c_groc_table,
     text: "put all the groceries except the sugar in the cupboard",
     expect: [box_in_cupboard spam, box_in_cupboard strawberry_jello]}
  - {category: exclusion, scene: c_groc_table,
     text: "put the groceries in the cupboard, but not the sugar",
     expect: [box_in_cupboard spam, box_in_cupboard strawberry_jello]}
  - {category: exclusion, scene: c_groc_table,
     text: "put everything except the sugar into the cupboard",
     expect: [box_in_cupboard spam, box_in_cupboard strawberry_jello]}
  - {category: exclusion, scene: c_two,
     text: "put both blocks except the blue one in the top drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a]}
  - {category: exclusion, scene: c_groc_in,
     text: "take all the groceries out of the cupboard except the spam",
     expect: [box_out_of_cupboard sugar]}
  - {category: exclusion, scene: c_groc_in,
     text: "take everything out of the cupboard but the sugar",
     expect: [box_out_of_cupboard spam]}
  - {category: exclusion, scene: c_two,
     text: "put all blocks other than the red one in the middle drawer",
     expect: [open_drawer middle, put_in_opened_drawer middle block_b]}
  - {category: exclusion, scene: c_two,
     text: "put the blocks in the top drawer, except the red one",
     expect: [open_drawer top, put_in_opened_drawer top block_b]}
  - {category: exclusion, scene: c_groc_table,
     text: "put the spam and the jello in the cupboard, not the sugar",
     expect: [box_in_cupboard spam, box_in_cupboard strawberry_jello]}
  - {category: exclusion, scene: c_two,
     text: "put the red block in the top drawer, not the bottom one",
     expect: [open_drawer top, put_in_opened_drawer top block_a]}
  - {category: exclusion, scene: c_groc_table,
     text: "put the groceries but the spam in the cupboard",
     expect: [box_in_cupboard strawberry_jello, box_in_cupboard sugar]}
  - {category: exclusion, scene: c_two,
     text: "put every block but the red and the blue one in the top drawer",
     expect_status: unknown_object}
  - {category: exclusion, scene: c_one,
     text: "put the block in the top drawer, not the top drawer",
     expect_status: unparsable}
