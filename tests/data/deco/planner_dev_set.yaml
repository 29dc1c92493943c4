# Development set of the symbolic planner (issue 13, part 2): instructions written the way a
# person would write them, each with the scene it is planned in and the exact atomic-skill
# sequence a correct planner returns. Written before any tuning of the lexicon or the grammar.
#
# scenes: a name → either `from_task: T` + `variation: V` (the facts read from that task's
#   seeded initial state, seed `seed`, default 1000) or explicit facts:
#   `drawers: {bottom: 0.0, ...}` (openings in metres), `objects: {body: place}`,
#   `dirt_total`, `dirt_in_dustpan`.
# items: `category` (a paper task id, or a composition name in no task file), `text`, and
#   `scene` (a scene name), or `task` + `variation` (the task's own initial state).
#   `expect`: the skill sequence, one step per line "<atomic task> <argument values in the
#   skill's argument order>" (drawer, then object / grocery), e.g. "put_in_opened_drawer top
#   block_a". `expect_status` (default ok): the typed outcome when no plan is correct.
# Conventions a correct plan follows where the words leave a choice: objects the instruction
# names first are handled first; equal candidates go in scene order (block_a before block_b);
# in an exchange, what is inside a container comes out before the other goes in.
# The paper's 12 long-horizon tasks, then compositions (C..), then atomic requests.

scenes:
  chest_one_block: {from_task: put_in_without_close, variation: bottom}
  chest_two_blocks: {from_task: put_two_in_same, variation: bottom}
  block_in_bottom: {from_task: take_out_without_close, variation: bottom}
  block_in_middle: {from_task: take_out_without_close, variation: middle}
  block_in_top: {from_task: take_out_without_close, variation: top}
  two_in_middle: {from_task: take_two_out_of_same, variation: middle}
  groceries_on_table: {from_task: box_in_cupboard, variation: spam}
  sugar_in_cupboard: {from_task: box_exchange, variation: default}
  rubbish_scene: {from_task: sweep_and_drop, variation: default}
  broom_in_cupboard: {from_task: retrieve_and_sweep, variation: default}
  jello_in_top: {from_task: transfer_box, variation: top}
  top_open:
    drawers: {bottom: 0.0, middle: 0.0, top: 0.24}
    objects: {block_a: chest_top}
  middle_open_block_inside:
    drawers: {bottom: 0.0, middle: 0.24, top: 0.0}
    objects: {block_a: "drawer:middle"}
  bottom_ajar:
    drawers: {bottom: 0.08, middle: 0.0, top: 0.0}
    objects: {block_a: chest_top}
  block_chest_block_top:
    drawers: {bottom: 0.0, middle: 0.0, top: 0.0}
    objects: {block_a: chest_top, block_b: "drawer:top"}
  jello_middle_block_chest:
    drawers: {bottom: 0.0, middle: 0.0, top: 0.0}
    objects: {jello: "drawer:middle", block_a: chest_top}
  two_groceries_inside:
    objects: {spam: cupboard, sugar: cupboard, strawberry_jello: table}
  sugar_inside_two_out:
    objects: {sugar: cupboard, spam: table, strawberry_jello: table}

items:
  # ---------------------------------------------------------------- put_in_without_close
  - {category: put_in_without_close, task: put_in_without_close, variation: bottom,
     text: "stow the block in the bottom drawer",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a]}
  - {category: put_in_without_close, task: put_in_without_close, variation: middle,
     text: "Could you please put the cube into the middle drawer? Leave it open.",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a]}
  - {category: put_in_without_close, task: put_in_without_close, variation: top,
     text: "open up the top drawer and drop the block in",
     expect: [open_drawer top, put_in_opened_drawer top block_a]}
  - {category: put_in_without_close, task: put_in_without_close, variation: top,
     text: "the block goes in the top drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a]}
  - {category: put_in_without_close, task: put_in_without_close, variation: middle,
     text: "pulling the middle drawer open, place the block inside it and leave the drawer open",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a]}
  - {category: put_in_without_close, task: put_in_without_close, variation: bottom,
     text: "Put the block away in the lowest drawer, don't close it",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a]}
  - {category: put_in_without_close, task: put_in_without_close, variation: top,
     text: "I'd like the block placed in the uppermost drawer, please",
     expect: [open_drawer top, put_in_opened_drawer top block_a]}
  - {category: put_in_without_close, task: put_in_without_close, variation: middle,
     text: "move the cube from the top of the chest into the centre drawer",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a]}
  - {category: put_in_without_close, task: put_in_without_close, variation: bottom,
     text: "Opening the bottom drawer, insert the block.",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a]}
  - {category: put_in_without_close, task: put_in_without_close, variation: top,
     text: "pick the block up and stash it inside the top drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a]}
  - {category: put_in_without_close, task: put_in_without_close, variation: middle,
     text: "put the block in the middle drawer and keep the drawer open",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a]}

  # ---------------------------------------------------------------- put_in_and_close
  - {category: put_in_and_close, task: put_in_and_close, variation: bottom,
     text: "put the block in the bottom drawer and shut it afterwards",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom]}
  - {category: put_in_and_close, task: put_in_and_close, variation: middle,
     text: "Please store the cube in the middle drawer, closing the drawer when you are done.",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, close_drawer middle]}
  - {category: put_in_and_close, task: put_in_and_close, variation: top,
     text: "stow the block in the top drawer and close it",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top]}
  - {category: put_in_and_close, task: put_in_and_close, variation: top,
     text: "open the top drawer, drop the block inside, then push the drawer shut",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top]}
  - {category: put_in_and_close, task: put_in_and_close, variation: bottom,
     text: "Put the block into the lowest drawer and make sure the drawer is closed",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom]}
  - {category: put_in_and_close, task: put_in_and_close, variation: middle,
     text: "place the cube in the middle drawer. Then close the middle drawer.",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, close_drawer middle]}
  - {category: put_in_and_close, task: put_in_and_close, variation: top,
     text: "put away the block in the upper drawer and close the drawer again",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top]}
  - {category: put_in_and_close, task: put_in_and_close, variation: bottom,
     text: "slide the bottom drawer out, put the block in it and slide it back in",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom]}
  - {category: put_in_and_close, task: put_in_and_close, variation: middle,
     text: "stores the block in the middle drawer and closes it",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, close_drawer middle]}
  - {category: put_in_and_close, task: put_in_and_close, variation: top,
     text: "after putting the block in the top drawer, shut the drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top]}
  - {category: put_in_and_close, task: put_in_and_close, variation: bottom,
     text: "tuck the block into the bottom drawer and close it up",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom]}

  # ---------------------------------------------------------------- take_out_without_close
  - {category: take_out_without_close, task: take_out_without_close, variation: bottom,
     text: "take the block out of the bottom drawer and leave it open",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a]}
  - {category: take_out_without_close, task: take_out_without_close, variation: middle,
     text: "Grab the cube from the middle drawer and set it down on the chest",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a]}
  - {category: take_out_without_close, task: take_out_without_close, variation: top,
     text: "empty the top drawer",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a]}
  - {category: take_out_without_close, task: take_out_without_close, variation: top,
     text: "could you fetch the block that is inside the top drawer and place it on top of the chest?",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a]}
  - {category: take_out_without_close, task: take_out_without_close, variation: bottom,
     text: "pull open the bottom drawer and lift the block out of it",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a]}
  - {category: take_out_without_close, task: take_out_without_close, variation: middle,
     text: "retrieve the block from the centre drawer, no need to close it",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a]}
  - {category: take_out_without_close, task: take_out_without_close, variation: top,
     text: "Remove the cube from the highest drawer and put it on the chest's top.",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a]}
  - {category: take_out_without_close, task: take_out_without_close, variation: bottom,
     text: "the block in the bottom drawer should end up on the chest",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a]}
  - {category: take_out_without_close, task: take_out_without_close, variation: middle,
     text: "open the middle drawer and take out the block, keeping the drawer open",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a]}
  - {category: take_out_without_close, task: take_out_without_close, variation: top,
     text: "get the block out from the top drawer onto the surface of the chest",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a]}
  - {category: take_out_without_close, task: take_out_without_close, variation: bottom,
     text: "unload the bottom drawer",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a]}

  # ---------------------------------------------------------------- take_out_and_close
  - {category: take_out_and_close, task: take_out_and_close, variation: bottom,
     text: "take the block out of the bottom drawer and then close the drawer",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a, close_drawer bottom]}
  - {category: take_out_and_close, task: take_out_and_close, variation: middle,
     text: "Remove the cube from the middle drawer, set it on the chest and shut the drawer.",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, close_drawer middle]}
  - {category: take_out_and_close, task: take_out_and_close, variation: top,
     text: "empty the top drawer and close it",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, close_drawer top]}
  - {category: take_out_and_close, task: take_out_and_close, variation: top,
     text: "grab the block from the top drawer, put it on top of the chest, then close the top drawer",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, close_drawer top]}
  - {category: take_out_and_close, task: take_out_and_close, variation: bottom,
     text: "get the cube out of the lowest drawer and push the drawer back in",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a, close_drawer bottom]}
  - {category: take_out_and_close, task: take_out_and_close, variation: middle,
     text: "please take out the block from the middle drawer and close it afterwards",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, close_drawer middle]}
  - {category: take_out_and_close, task: take_out_and_close, variation: top,
     text: "fetch the block in the top drawer, then shut the drawer",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, close_drawer top]}
  - {category: take_out_and_close, task: take_out_and_close, variation: bottom,
     text: "lift the block out of the bottom drawer and leave the drawer closed",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a, close_drawer bottom]}
  - {category: take_out_and_close, task: take_out_and_close, variation: middle,
     text: "open the middle drawer, take the block out, and close the drawer once it is on the chest",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, close_drawer middle]}
  - {category: take_out_and_close, task: take_out_and_close, variation: top,
     text: "retrieving the block from the top drawer, close the drawer",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, close_drawer top]}
  - {category: take_out_and_close, task: take_out_and_close, variation: bottom,
     text: "Take the block out of the bottom drawer. Afterwards shut it.",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a, close_drawer bottom]}

  # ---------------------------------------------------------------- put_two_in_same
  - {category: put_two_in_same, task: put_two_in_same, variation: bottom,
     text: "put both cubes into the bottom drawer",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, put_in_opened_drawer bottom block_b]}
  - {category: put_two_in_same, task: put_two_in_same, variation: middle,
     text: "stow the two blocks in the middle drawer",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, put_in_opened_drawer middle block_b]}
  - {category: put_two_in_same, task: put_two_in_same, variation: top,
     text: "open the top drawer and drop both of the blocks in it",
     expect: [open_drawer top, put_in_opened_drawer top block_a, put_in_opened_drawer top block_b]}
  - {category: put_two_in_same, task: put_two_in_same, variation: top,
     text: "put one block in the top drawer and then the other one in the same drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a, put_in_opened_drawer top block_b]}
  - {category: put_two_in_same, task: put_two_in_same, variation: bottom,
     text: "Please place the blocks inside the lowest drawer.",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, put_in_opened_drawer bottom block_b]}
  - {category: put_two_in_same, task: put_two_in_same, variation: middle,
     text: "put the first block in the middle drawer and the second block in the middle drawer too",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, put_in_opened_drawer middle block_b]}
  - {category: put_two_in_same, task: put_two_in_same, variation: top,
     text: "move all the cubes from the chest into the top drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a, put_in_opened_drawer top block_b]}
  - {category: put_two_in_same, task: put_two_in_same, variation: bottom,
     text: "pick up each block and put it in the bottom drawer",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, put_in_opened_drawer bottom block_b]}
  - {category: put_two_in_same, task: put_two_in_same, variation: middle,
     text: "put a block into the middle drawer, then put another one in as well",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, put_in_opened_drawer middle block_b]}
  - {category: put_two_in_same, task: put_two_in_same, variation: top,
     text: "both blocks go into the top drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a, put_in_opened_drawer top block_b]}
  - {category: put_two_in_same, task: put_two_in_same, variation: bottom,
     text: "could you store the two cubes in the bottom drawer, leaving it open",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, put_in_opened_drawer bottom block_b]}

  # ---------------------------------------------------------------- take_two_out_of_same
  - {category: take_two_out_of_same, task: take_two_out_of_same, variation: bottom,
     text: "empty the bottom drawer",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a, take_out_of_opened_drawer bottom block_b]}
  - {category: take_two_out_of_same, task: take_two_out_of_same, variation: middle,
     text: "take both cubes out of the middle drawer",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, take_out_of_opened_drawer middle block_b]}
  - {category: take_two_out_of_same, task: take_two_out_of_same, variation: top,
     text: "remove the blocks from the top drawer and set them on the chest",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, take_out_of_opened_drawer top block_b]}
  - {category: take_two_out_of_same, task: take_two_out_of_same, variation: top,
     text: "take one block out of the top drawer, then take the other one out as well",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, take_out_of_opened_drawer top block_b]}
  - {category: take_two_out_of_same, task: take_two_out_of_same, variation: bottom,
     text: "Open the lowest drawer and grab both blocks out of it.",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a, take_out_of_opened_drawer bottom block_b]}
  - {category: take_two_out_of_same, task: take_two_out_of_same, variation: middle,
     text: "get all of the blocks out of the middle drawer and onto the chest",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, take_out_of_opened_drawer middle block_b]}
  - {category: take_two_out_of_same, task: take_two_out_of_same, variation: top,
     text: "fetch the two cubes in the top drawer",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, take_out_of_opened_drawer top block_b]}
  - {category: take_two_out_of_same, task: take_two_out_of_same, variation: bottom,
     text: "lift each block out of the bottom drawer",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a, take_out_of_opened_drawer bottom block_b]}
  - {category: take_two_out_of_same, task: take_two_out_of_same, variation: middle,
     text: "please unload both blocks from the centre drawer",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, take_out_of_opened_drawer middle block_b]}
  - {category: take_two_out_of_same, task: take_two_out_of_same, variation: top,
     text: "the two blocks in the top drawer should go on top of the chest",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, take_out_of_opened_drawer top block_b]}

  # ---------------------------------------------------------------- put_two_in_different
  - {category: put_two_in_different, task: put_two_in_different, variation: bottom_middle,
     text: "put one cube in the bottom drawer and the other cube in the middle drawer",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom, open_drawer middle, put_in_opened_drawer middle block_b]}
  - {category: put_two_in_different, task: put_two_in_different, variation: bottom_top,
     text: "stow a block in the bottom drawer and the second one in the top drawer",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom, open_drawer top, put_in_opened_drawer top block_b]}
  - {category: put_two_in_different, task: put_two_in_different, variation: middle_bottom,
     text: "first put a block into the middle drawer, close it, then put the other block into the bottom drawer",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, close_drawer middle, open_drawer bottom, put_in_opened_drawer bottom block_b]}
  - {category: put_two_in_different, task: put_two_in_different, variation: middle_top,
     text: "Place one of the blocks in the middle drawer and the remaining one in the top drawer.",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, close_drawer middle, open_drawer top, put_in_opened_drawer top block_b]}
  - {category: put_two_in_different, task: put_two_in_different, variation: top_bottom,
     text: "put a block in the top drawer and another block in the bottom drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top, open_drawer bottom, put_in_opened_drawer bottom block_b]}
  - {category: put_two_in_different, task: put_two_in_different, variation: top_middle,
     text: "one block goes in the top drawer, the other goes in the middle drawer",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top, open_drawer middle, put_in_opened_drawer middle block_b]}
  - {category: put_two_in_different, task: put_two_in_different, variation: bottom_middle,
     text: "drop the first block into the lowest drawer and the second block into the centre drawer",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom, open_drawer middle, put_in_opened_drawer middle block_b]}
  - {category: put_two_in_different, task: put_two_in_different, variation: top_bottom,
     text: "open the top drawer and put a cube in it, shut it, then open the bottom drawer and put the other cube in there",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top, open_drawer bottom, put_in_opened_drawer bottom block_b]}
  - {category: put_two_in_different, task: put_two_in_different, variation: middle_top,
     text: "put one block in each of the middle and top drawers",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, close_drawer middle, open_drawer top, put_in_opened_drawer top block_b]}
  - {category: put_two_in_different, task: put_two_in_different, variation: bottom_top,
     text: "Please store a block in the bottom drawer, and then store the other block in the top one.",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a, close_drawer bottom, open_drawer top, put_in_opened_drawer top block_b]}
  - {category: put_two_in_different, task: put_two_in_different, variation: middle_bottom,
     text: "put a cube in the middle drawer and put another in the bottom drawer",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, close_drawer middle, open_drawer bottom, put_in_opened_drawer bottom block_b]}

  # ---------------------------------------------------------------- take_two_out_of_different
  - {category: take_two_out_of_different, task: take_two_out_of_different, variation: bottom_middle,
     text: "take the block out of the bottom drawer and the one in the middle drawer too",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a, close_drawer bottom, open_drawer middle, take_out_of_opened_drawer middle block_b]}
  - {category: take_two_out_of_different, task: take_two_out_of_different, variation: bottom_top,
     text: "empty the bottom and the top drawers",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a, close_drawer bottom, open_drawer top, take_out_of_opened_drawer top block_b]}
  - {category: take_two_out_of_different, task: take_two_out_of_different, variation: middle_bottom,
     text: "get the cube from the middle drawer, close it, and then get the cube from the bottom drawer",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, close_drawer middle, open_drawer bottom, take_out_of_opened_drawer bottom block_b]}
  - {category: take_two_out_of_different, task: take_two_out_of_different, variation: middle_top,
     text: "Remove the blocks from the middle and top drawers and put them on the chest.",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, close_drawer middle, open_drawer top, take_out_of_opened_drawer top block_b]}
  - {category: take_two_out_of_different, task: take_two_out_of_different, variation: top_bottom,
     text: "fetch the block in the top drawer, then the block in the bottom drawer",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, close_drawer top, open_drawer bottom, take_out_of_opened_drawer bottom block_b]}
  - {category: take_two_out_of_different, task: take_two_out_of_different, variation: top_middle,
     text: "take out the cube from the top drawer and the other cube from the middle drawer, placing both on top of the chest",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, close_drawer top, open_drawer middle, take_out_of_opened_drawer middle block_b]}
  - {category: take_two_out_of_different, task: take_two_out_of_different, variation: bottom_middle,
     text: "retrieve both blocks, the one from the bottom drawer first and then the one from the middle drawer",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a, close_drawer bottom, open_drawer middle, take_out_of_opened_drawer middle block_b]}
  - {category: take_two_out_of_different, task: take_two_out_of_different, variation: top_bottom,
     text: "grab the block from the highest drawer and the block from the lowest drawer",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, close_drawer top, open_drawer bottom, take_out_of_opened_drawer bottom block_b]}
  - {category: take_two_out_of_different, task: take_two_out_of_different, variation: middle_top,
     text: "open the middle drawer, take the block out and shut it; then open the top drawer and take that block out",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, close_drawer middle, open_drawer top, take_out_of_opened_drawer top block_b]}
  - {category: take_two_out_of_different, task: take_two_out_of_different, variation: bottom_top,
     text: "lift the cube out of the bottom drawer, then lift the cube out of the top drawer",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a, close_drawer bottom, open_drawer top, take_out_of_opened_drawer top block_b]}
  - {category: take_two_out_of_different, task: take_two_out_of_different, variation: middle_bottom,
     text: "please move the blocks from the middle and bottom drawers onto the chest",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, close_drawer middle, open_drawer bottom, take_out_of_opened_drawer bottom block_b]}

  # ---------------------------------------------------------------- box_exchange
  - {category: box_exchange, task: box_exchange, variation: default,
     text: "swap the sugar and the spam",
     expect: [box_out_of_cupboard sugar, box_in_cupboard spam]}
  - {category: box_exchange, task: box_exchange, variation: default,
     text: "Please trade places between the spam and the sugar.",
     expect: [box_out_of_cupboard sugar, box_in_cupboard spam]}
  - {category: box_exchange, task: box_exchange, variation: default,
     text: "take the sugar out of the cupboard and put the spam in its place",
     expect: [box_out_of_cupboard sugar, box_in_cupboard spam]}
  - {category: box_exchange, task: box_exchange, variation: default,
     text: "replace the sugar in the cupboard with the spam",
     expect: [box_out_of_cupboard sugar, box_in_cupboard spam]}
  - {category: box_exchange, task: box_exchange, variation: default,
     text: "get the sugar out of the cabinet, then put the spam inside",
     expect: [box_out_of_cupboard sugar, box_in_cupboard spam]}
  - {category: box_exchange, task: box_exchange, variation: default,
     text: "switch the positions of the spam can and the sugar box",
     expect: [box_out_of_cupboard sugar, box_in_cupboard spam]}
  - {category: box_exchange, task: box_exchange, variation: default,
     text: "put the sugar on the table and the spam into the cupboard",
     expect: [box_out_of_cupboard sugar, box_in_cupboard spam]}
  - {category: box_exchange, task: box_exchange, variation: default,
     text: "remove the sugar from the cupboard; store the spam there instead",
     expect: [box_out_of_cupboard sugar, box_in_cupboard spam]}
  - {category: box_exchange, task: box_exchange, variation: default,
     text: "exchange the spam on the table with the sugar in the cupboard",
     expect: [box_out_of_cupboard sugar, box_in_cupboard spam]}
  - {category: box_exchange, task: box_exchange, variation: default,
     text: "swapping the spam and the sugar, please",
     expect: [box_out_of_cupboard sugar, box_in_cupboard spam]}

  # ---------------------------------------------------------------- sweep_and_drop
  - {category: sweep_and_drop, task: sweep_and_drop, variation: default,
     text: "throw the rubbish in the dustpan, then sweep up the dust",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}
  - {category: sweep_and_drop, task: sweep_and_drop, variation: default,
     text: "clean up the table: rubbish and dirt into the dustpan",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}
  - {category: sweep_and_drop, task: sweep_and_drop, variation: default,
     text: "Please tidy the table by putting the trash and the dirt in the dust pan.",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}
  - {category: sweep_and_drop, task: sweep_and_drop, variation: default,
     text: "sweep the dirt into the dustpan after dropping the rubbish in it",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}
  - {category: sweep_and_drop, task: sweep_and_drop, variation: default,
     text: "pick up the garbage and drop it in the pan, then brush the dirt in as well",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}
  - {category: sweep_and_drop, task: sweep_and_drop, variation: default,
     text: "sweep then drop the rubbish",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}
  - {category: sweep_and_drop, task: sweep_and_drop, variation: default,
     text: "get all the dirt and the rubbish into the dustpan",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}
  - {category: sweep_and_drop, task: sweep_and_drop, variation: default,
     text: "dump the litter into the dustpan and sweep the crumbs after it",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}
  - {category: sweep_and_drop, task: sweep_and_drop, variation: default,
     text: "clean the table",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}
  - {category: sweep_and_drop, task: sweep_and_drop, variation: default,
     text: "toss the rubbish into the dustpan and sweeps the dirt into it",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}

  # ---------------------------------------------------------------- retrieve_and_sweep
  - {category: retrieve_and_sweep, task: retrieve_and_sweep, variation: default,
     text: "sweep the dust into the dustpan",
     expect: [broom_out_of_cupboard, sweep_to_dustpan]}
  - {category: retrieve_and_sweep, task: retrieve_and_sweep, variation: default,
     text: "take the broom out of the cupboard and sweep the dirt into the dustpan",
     expect: [broom_out_of_cupboard, sweep_to_dustpan]}
  - {category: retrieve_and_sweep, task: retrieve_and_sweep, variation: default,
     text: "Grab the broom from the cabinet, then brush the dirt into the pan.",
     expect: [broom_out_of_cupboard, sweep_to_dustpan]}
  - {category: retrieve_and_sweep, task: retrieve_and_sweep, variation: default,
     text: "clean up the dirt on the table",
     expect: [broom_out_of_cupboard, sweep_to_dustpan]}
  - {category: retrieve_and_sweep, task: retrieve_and_sweep, variation: default,
     text: "get the broom out and use it to sweep the dirt into the dustpan",
     expect: [broom_out_of_cupboard, sweep_to_dustpan]}
  - {category: retrieve_and_sweep, task: retrieve_and_sweep, variation: default,
     text: "please sweep all of the dirt into the dust pan",
     expect: [broom_out_of_cupboard, sweep_to_dustpan]}
  - {category: retrieve_and_sweep, task: retrieve_and_sweep, variation: default,
     text: "fetch the broom and clean the dirt up",
     expect: [broom_out_of_cupboard, sweep_to_dustpan]}
  - {category: retrieve_and_sweep, task: retrieve_and_sweep, variation: default,
     text: "put the broom in its holder and sweep the dirt with it",
     expect: [broom_out_of_cupboard, sweep_to_dustpan]}
  - {category: retrieve_and_sweep, task: retrieve_and_sweep, variation: default,
     text: "sweeping the dirt into the dustpan",
     expect: [broom_out_of_cupboard, sweep_to_dustpan]}
  - {category: retrieve_and_sweep, task: retrieve_and_sweep, variation: default,
     text: "brush the crumbs into the dustpan using the broom",
     expect: [broom_out_of_cupboard, sweep_to_dustpan]}

  # ---------------------------------------------------------------- transfer_box
  - {category: transfer_box, task: transfer_box, variation: bottom,
     text: "move the jello from the bottom drawer to the cupboard",
     expect: [open_drawer bottom, box_out_of_opened_drawer bottom strawberry_jello, box_in_cupboard strawberry_jello]}
  - {category: transfer_box, task: transfer_box, variation: middle,
     text: "take the strawberry jello out of the middle drawer and stow it in the cupboard",
     expect: [open_drawer middle, box_out_of_opened_drawer middle strawberry_jello, box_in_cupboard strawberry_jello]}
  - {category: transfer_box, task: transfer_box, variation: top,
     text: "Put the jello box that is in the top drawer into the cabinet.",
     expect: [open_drawer top, box_out_of_opened_drawer top strawberry_jello, box_in_cupboard strawberry_jello]}
  - {category: transfer_box, task: transfer_box, variation: top,
     text: "open the top drawer, get the jello out and place it in the cupboard",
     expect: [open_drawer top, box_out_of_opened_drawer top strawberry_jello, box_in_cupboard strawberry_jello]}
  - {category: transfer_box, task: transfer_box, variation: bottom,
     text: "please transfer the strawberry jello from the lowest drawer into the cupboard",
     expect: [open_drawer bottom, box_out_of_opened_drawer bottom strawberry_jello, box_in_cupboard strawberry_jello]}
  - {category: transfer_box, task: transfer_box, variation: middle,
     text: "the jello in the middle drawer belongs in the cupboard",
     expect: [open_drawer middle, box_out_of_opened_drawer middle strawberry_jello, box_in_cupboard strawberry_jello]}
  - {category: transfer_box, task: transfer_box, variation: top,
     text: "fetch the box from the top drawer and put it away in the cupboard",
     expect: [open_drawer top, box_out_of_opened_drawer top strawberry_jello, box_in_cupboard strawberry_jello]}
  - {category: transfer_box, task: transfer_box, variation: bottom,
     text: "put the jello in the cupboard",
     expect: [open_drawer bottom, box_out_of_opened_drawer bottom strawberry_jello, box_in_cupboard strawberry_jello]}
  - {category: transfer_box, task: transfer_box, variation: middle,
     text: "remove the jello from the centre drawer, then store it in the cupboard",
     expect: [open_drawer middle, box_out_of_opened_drawer middle strawberry_jello, box_in_cupboard strawberry_jello]}
  - {category: transfer_box, task: transfer_box, variation: top,
     text: "get the jelly out of the top drawer and put it into the cupboard",
     expect: [open_drawer top, box_out_of_opened_drawer top strawberry_jello, box_in_cupboard strawberry_jello]}

  # ---------------------------------------------------------------- move_block_between_drawers
  # (a task file with paper_task: false)
  - {category: move_block_between_drawers, task: move_block_between_drawers, variation: bottom_top,
     text: "take the block out of the bottom drawer and put it in another drawer, the top one",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a, close_drawer bottom, open_drawer top, put_in_opened_drawer top block_a]}
  - {category: move_block_between_drawers, task: move_block_between_drawers, variation: middle_bottom,
     text: "move the cube from the middle drawer into the bottom drawer",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, close_drawer middle, open_drawer bottom, put_in_opened_drawer bottom block_a]}
  - {category: move_block_between_drawers, task: move_block_between_drawers, variation: top_middle,
     text: "transfer the block from the top drawer to the middle one",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, close_drawer top, open_drawer middle, put_in_opened_drawer middle block_a]}
  - {category: move_block_between_drawers, task: move_block_between_drawers, variation: bottom_middle,
     text: "relocate the block in the bottom drawer to the middle drawer",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a, close_drawer bottom, open_drawer middle, put_in_opened_drawer middle block_a]}
  - {category: move_block_between_drawers, task: move_block_between_drawers, variation: top_bottom,
     text: "Take the cube out of the top drawer, close that drawer, and stow the cube in the bottom drawer.",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, close_drawer top, open_drawer bottom, put_in_opened_drawer bottom block_a]}

  # ---------------------------------------------------------------- C01 open then close
  - {category: C01_open_then_close, scene: chest_one_block,
     text: "open the top drawer and then close it",
     expect: [open_drawer top, close_drawer top]}
  - {category: C01_open_then_close, scene: chest_one_block,
     text: "pull out the middle drawer, then push it back in",
     expect: [open_drawer middle, close_drawer middle]}
  - {category: C01_open_then_close, scene: chest_one_block,
     text: "open the bottom drawer, close it again, and then open the top drawer",
     expect: [open_drawer bottom, close_drawer bottom, open_drawer top]}
  - {category: C01_open_then_close, scene: chest_one_block,
     text: "Open the lowest drawer and the top drawer, one after the other, closing each one",
     expect: [open_drawer bottom, close_drawer bottom, open_drawer top, close_drawer top]}
  - {category: C01_open_then_close, scene: top_open,
     text: "shut the top drawer and open the bottom one",
     expect: [close_drawer top, open_drawer bottom]}

  # ---------------------------------------------------------------- C02 close all drawers
  - {category: C02_close_all, scene: top_open,
     text: "close all the drawers",
     expect: [close_drawer top]}
  - {category: C02_close_all, scene: middle_open_block_inside,
     text: "please shut every drawer",
     expect: [close_drawer middle]}
  - {category: C02_close_all, scene: bottom_ajar,
     text: "close the open drawer",
     expect: [close_drawer bottom]}
  - {category: C02_close_all, scene: bottom_ajar,
     text: "make sure all drawers are closed",
     expect: [close_drawer bottom]}
  - {category: C02_close_all, scene: top_open,
     text: "close the drawer",
     expect: [close_drawer top]}

  # ---------------------------------------------------------------- C03 two groceries into the cupboard
  - {category: C03_two_groceries_in, scene: groceries_on_table,
     text: "put the spam and then the sugar in the cupboard",
     expect: [box_in_cupboard spam, box_in_cupboard sugar]}
  - {category: C03_two_groceries_in, scene: groceries_on_table,
     text: "stow the sugar in the cupboard, then the spam",
     expect: [box_in_cupboard sugar, box_in_cupboard spam]}
  - {category: C03_two_groceries_in, scene: groceries_on_table,
     text: "Place the jello in the cabinet and then put the spam next to it.",
     expect: [box_in_cupboard strawberry_jello, box_in_cupboard spam]}
  - {category: C03_two_groceries_in, scene: groceries_on_table,
     text: "put the spam in the cupboard. After that, put the sugar in too.",
     expect: [box_in_cupboard spam, box_in_cupboard sugar]}
  - {category: C03_two_groceries_in, scene: groceries_on_table,
     text: "put away the sugar and the strawberry jello in the cupboard",
     expect: [box_in_cupboard sugar, box_in_cupboard strawberry_jello]}
  - {category: C03_two_groceries_in, scene: sugar_in_cupboard,
     text: "put the spam in the cupboard next to the sugar",
     expect: [box_in_cupboard spam]}
  - {category: C03_two_groceries_in, scene: sugar_inside_two_out,
     text: "put the spam and the jello into the cupboard as well",
     expect: [box_in_cupboard spam, box_in_cupboard strawberry_jello]}

  # ---------------------------------------------------------------- C04 all groceries in
  - {category: C04_all_groceries_in, scene: groceries_on_table,
     text: "put all the groceries in the cupboard",
     expect: [box_in_cupboard spam, box_in_cupboard strawberry_jello, box_in_cupboard sugar]}
  - {category: C04_all_groceries_in, scene: groceries_on_table,
     text: "put the spam, the sugar and the jello into the cupboard",
     expect: [box_in_cupboard spam, box_in_cupboard sugar, box_in_cupboard strawberry_jello]}
  - {category: C04_all_groceries_in, scene: groceries_on_table,
     text: "Please store every box in the cupboard",
     expect: [box_in_cupboard spam, box_in_cupboard strawberry_jello, box_in_cupboard sugar]}

  # ---------------------------------------------------------------- C05 groceries out
  - {category: C05_groceries_out, scene: two_groceries_inside,
     text: "take the spam and the sugar out of the cupboard",
     expect: [box_out_of_cupboard spam, box_out_of_cupboard sugar]}
  - {category: C05_groceries_out, scene: two_groceries_inside,
     text: "empty the cupboard",
     expect: [box_out_of_cupboard spam, box_out_of_cupboard sugar]}
  - {category: C05_groceries_out, scene: two_groceries_inside,
     text: "get the sugar out of the cupboard, then the spam, and put them on the table",
     expect: [box_out_of_cupboard sugar, box_out_of_cupboard spam]}
  - {category: C05_groceries_out, scene: two_groceries_inside,
     text: "remove the spam from the cupboard and put the jello in",
     expect: [box_out_of_cupboard spam, box_in_cupboard strawberry_jello]}
  - {category: C05_groceries_out, scene: sugar_inside_two_out,
     text: "take out the sugar, then put the spam in the cupboard and the jello too",
     expect: [box_out_of_cupboard sugar, box_in_cupboard spam, box_in_cupboard strawberry_jello]}

  # ---------------------------------------------------------------- C06 sweep then drop
  - {category: C06_sweep_then_drop, scene: rubbish_scene,
     text: "sweep the dirt into the dustpan and then drop the rubbish in",
     expect: [rubbish_in_dustpan, sweep_to_dustpan]}
  - {category: C06_sweep_then_drop, scene: rubbish_scene,
     text: "only throw away the rubbish",
     expect: [rubbish_in_dustpan]}
  - {category: C06_sweep_then_drop, scene: rubbish_scene,
     text: "put the trash in the dustpan",
     expect: [rubbish_in_dustpan]}
  - {category: C06_sweep_then_drop, scene: broom_in_cupboard,
     text: "take the broom out of the cupboard",
     expect: [broom_out_of_cupboard]}

  # ---------------------------------------------------------------- C07 block swap between chest and drawer
  - {category: C07_swap_blocks, scene: block_chest_block_top,
     text: "swap the block on the chest with the one in the top drawer",
     expect: [open_drawer top, take_out_of_opened_drawer top block_b, put_in_opened_drawer top block_a]}
  - {category: C07_swap_blocks, scene: block_chest_block_top,
     text: "take the block out of the top drawer and put the other block in",
     expect: [open_drawer top, take_out_of_opened_drawer top block_b, put_in_opened_drawer top block_a]}
  - {category: C07_swap_blocks, scene: block_chest_block_top,
     text: "put the block from the chest into the top drawer too, then close it",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top]}
  - {category: C07_swap_blocks, scene: block_chest_block_top,
     text: "put the block that is on the chest in the bottom drawer",
     expect: [open_drawer bottom, put_in_opened_drawer bottom block_a]}

  # ---------------------------------------------------------------- C08 put in, close all, several drawers
  - {category: C08_two_drawers_closing_both, scene: chest_two_blocks,
     text: "put one block in the top drawer and the other in the bottom drawer, closing both drawers",
     expect: [open_drawer top, put_in_opened_drawer top block_a, close_drawer top, open_drawer bottom, put_in_opened_drawer bottom block_b, close_drawer bottom]}
  - {category: C08_two_drawers_closing_both, scene: chest_two_blocks,
     text: "stow a block in the middle drawer and shut it, then stow the second block in the bottom drawer and shut that one too",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, close_drawer middle, open_drawer bottom, put_in_opened_drawer bottom block_b, close_drawer bottom]}
  - {category: C08_two_drawers_closing_both, scene: chest_two_blocks,
     text: "put both blocks in the top drawer and close it",
     expect: [open_drawer top, put_in_opened_drawer top block_a, put_in_opened_drawer top block_b, close_drawer top]}
  - {category: C08_two_drawers_closing_both, scene: chest_two_blocks,
     text: "put the blocks into the middle drawer, and leave it open",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a, put_in_opened_drawer middle block_b]}

  # ---------------------------------------------------------------- C09 put it back
  - {category: C09_take_out_and_return, scene: block_in_bottom,
     text: "take the block out of the bottom drawer and put it into the middle drawer, then close it",
     expect: [open_drawer bottom, take_out_of_opened_drawer bottom block_a, close_drawer bottom, open_drawer middle, put_in_opened_drawer middle block_a, close_drawer middle]}
  - {category: C09_take_out_and_return, scene: block_in_top,
     text: "take out the block from the top drawer, close the drawer, and then open the bottom drawer",
     expect: [open_drawer top, take_out_of_opened_drawer top block_a, close_drawer top, open_drawer bottom]}
  - {category: C09_take_out_and_return, scene: middle_open_block_inside,
     text: "take the block out and close the drawer",
     expect: [take_out_of_opened_drawer middle block_a, close_drawer middle]}
  - {category: C09_take_out_and_return, scene: block_in_middle,
     text: "take the block out of the middle drawer and put it back in the top drawer",
     expect: [open_drawer middle, take_out_of_opened_drawer middle block_a, close_drawer middle, open_drawer top, put_in_opened_drawer top block_a]}

  # ---------------------------------------------------------------- C10 jello and a block
  - {category: C10_jello_and_block, scene: jello_middle_block_chest,
     text: "take the jello out of the middle drawer and put the block in the top drawer",
     expect: [open_drawer middle, box_out_of_opened_drawer middle jello, close_drawer middle, open_drawer top, put_in_opened_drawer top block_a]}
  - {category: C10_jello_and_block, scene: jello_middle_block_chest,
     text: "get the jello box out of the middle drawer and put the cube inside instead",
     expect: [open_drawer middle, box_out_of_opened_drawer middle jello, put_in_opened_drawer middle block_a]}
  - {category: C10_jello_and_block, scene: jello_middle_block_chest,
     text: "put the block in the middle drawer with the jello",
     expect: [open_drawer middle, put_in_opened_drawer middle block_a]}
  - {category: C10_jello_and_block, scene: jello_middle_block_chest,
     text: "remove the jello from the middle drawer and close the drawer",
     expect: [open_drawer middle, box_out_of_opened_drawer middle jello, close_drawer middle]}

  # ---------------------------------------------------------------- C11 open two drawers
  # Every atomic drawer skill was demonstrated with the other drawers closed, so the model opens
  # one drawer at a time: two drawers open at once has no plan.
  - {category: C11_open_two_drawers, scene: chest_one_block,
     text: "open the top and the bottom drawers",
     expect_status: no_plan}
  - {category: C11_open_two_drawers, scene: chest_one_block,
     text: "open two drawers",
     expect_status: no_plan}
  - {category: C11_open_two_drawers, scene: chest_one_block,
     text: "open the middle drawer, then open the top drawer and leave both open",
     expect_status: no_plan}

  # ---------------------------------------------------------------- C12 cross domain
  - {category: C12_cross_domain, scene: jello_in_top,
     text: "open the top drawer, put the jello in the cupboard and close the drawer",
     expect: [open_drawer top, box_out_of_opened_drawer top strawberry_jello, box_in_cupboard strawberry_jello, close_drawer top]}
  - {category: C12_cross_domain, scene: jello_in_top,
     text: "take the jello out of the top drawer and leave it on the chest",
     expect: [open_drawer top, box_out_of_opened_drawer top strawberry_jello]}
  - {category: C12_cross_domain, scene: broom_in_cupboard,
     text: "get the broom from the cupboard, sweep the dirt, and put the broom back in its holder",
     expect: [broom_out_of_cupboard, sweep_to_dustpan]}

  # ---------------------------------------------------------------- atomic requests
  - {category: atomic, scene: chest_one_block,
     text: "could you open the middle drawer for me",
     expect: [open_drawer middle]}
  - {category: atomic, scene: top_open,
     text: "shove the top drawer closed",
     expect: [close_drawer top]}
  - {category: atomic, scene: groceries_on_table,
     text: "stow the sugar in the cupboard",
     expect: [box_in_cupboard sugar]}
  - {category: atomic, scene: sugar_in_cupboard,
     text: "take the sugar out of the cupboard",
     expect: [box_out_of_cupboard sugar]}
  - {category: atomic, scene: rubbish_scene,
     text: "chuck the garbage into the dustpan",
     expect: [rubbish_in_dustpan]}
  - {category: atomic, scene: top_open,
     text: "drop the block into the open drawer",
     expect: [put_in_opened_drawer top block_a]}
  - {category: atomic, scene: middle_open_block_inside,
     text: "lift the block out of the open drawer",
     expect: [take_out_of_opened_drawer middle block_a]}
  - {category: atomic, scene: bottom_ajar,
     text: "open the bottom drawer all the way",
     expect: [open_drawer bottom]}
