# The symbolic planner's lexicon: the domain's concepts and the seed words that name them.
# Inflections of every word ("stores", "shutting", "took", "groceries") come from WordNet's
# morphology (exception lists + detachment rules); words listed nowhere here are placed through
# WordNet (src/deco/lexicon.cc): a verb or noun whose synset, or a hypernym of it within
# `wordnet.max_depth` steps, among its first `wordnet.max_senses` senses, contains a seed word of
# exactly one concept of the same kind ("stow" -> pack -> put, "tuck" = insert, "tidy" = clean
# up, "trash" = rubbish, "jelly" is a hypernym of jello). Function words (articles,
# prepositions, pronouns) belong to the grammar (src/deco/instruction_grammar.cc), not here.
#
# To add a word: put it under its concept. To add a concept, the grammar or the grounding must
# know what it means (its verb class, object class or place).

wordnet:
  max_senses: 4  # senses of a word looked at, most frequent first
  max_depth: 3   # hypernym steps from a word's synset to a seed's
  # Words never placed through WordNet: their senses lead to a concept they do not mean here.
  blocked: [be, have, do, make, see, want, like, need, go_forth, leave_behind, let, say, tell]

# Verb concepts: the verb classes of instruction_parser.h.
verbs:
  move: [put, place, move, drop, store, set, stand, transfer, insert, lay, bring, deposit, throw,
         toss, dump, carry, relocate, return, pack, go, belong, stack, load, position,
         end up, wind up, get rid]
  take: [take, remove, get, lift, pick, grab, retrieve, fetch, extract, withdraw, collect]
  open: [open, unclose]
  close: [close, shut]
  exchange: [exchange, swap, switch, interchange]
  replace: [replace, substitute]
  sweep: [sweep, clean, brush, wipe]
  leave: [leave, keep]
  pull: [pull, draw]
  push: [push]
  slide: [slide]
  empty: [empty, unload, clear, vacate]

# Object concepts: `class` is the body class the skills act on (skill_model.h); `seeds` are
# nouns naming it; `default_destination` is where "throw away"/"drop" without a place puts it.
objects:
  block: {class: block, seeds: [block, cube, brick]}
  strawberry jello: {class: jello, seeds: [jello, jell-o]}
  spam: {class: spam, seeds: [spam], default_destination: cupboard}
  sugar: {class: sugar, seeds: [sugar], default_destination: cupboard}
  box: {class: box, seeds: [box, package, carton, packet]}
  grocery: {class: grocery, seeds: [grocery, groceries, foodstuff], default_destination: cupboard}
  broom: {class: broom, seeds: [broom, brush]}
  rubbish: {class: rubbish, seeds: [rubbish, trash, garbage, litter, waste, refuse, junk],
            default_destination: dustpan}
  dirt: {class: dirt, seeds: [dirt, dust, debris, crumb, crumbs, grime, speck], plural: true,
         default_destination: dustpan}
  # Generic nouns: any movable object of the scene, resolved by the context (what the named
  # drawer holds, the only object on the table); an ambiguous one is an error naming the
  # candidates. `generic: true` keeps WordNet from leading other nouns here ("toy" -> object).
  thing: {class: any, seeds: [item, thing, object, stuff, article, belonging, something,
                                    anything, everything, whatever],
          generic: true}

# Attributes (colours of the shipped bodies, assets/objects/*.xml rgba): "the red block" is a
# block among `bodies`.
attributes:
  red: {seeds: [red, reddish], bodies: [block_a, jello, strawberry_jello]}
  blue: {seeds: [blue, bluish], bodies: [block_b, spam]}
  yellow: {seeds: [yellow, yellowish], bodies: [sugar]}

# Words after an object noun that add nothing ("the strawberry jello box", "the spam can").
noun_tails: [box, boxes, can, tin, bag, packet, piece, pieces, particles, cube, carton, jar,
             container, bit, bits]

# Place concepts (scene_facts.h names).
places:
  table: [table, tabletop, desk, counter, worktop]
  cupboard: [cupboard, cabinet, shelf, closet, pantry, locker]
  dustpan: [dustpan, pan]
  holder: [holder, stand, rack]
  chest: [chest, dresser]
  chest_top: [surface]

# The chest's drawers by position; adjectives' comparatives come from WordNet ("highest").
drawer_names:
  top: [top, upper, uppermost, topmost, upmost, high, highest]
  middle: [middle, center, centre, central, mid, midmost, midway]
  bottom: [bottom, lower, lowermost, lowest, low, bottommost, nethermost]

# Adjectives of a drawer phrase that give each object its own drawer, chosen by the planner
# ("put the blocks in different drawers"); "the same drawer" is the grammar's.
apart_words: [different, separate, distinct, individual]

# Words between clauses.
connectives: [and, then, but, also, hey, hi, hello, robot, next, finally, afterwards, afterward, lastly, first, please, now,
              subsequently, thereafter, later, meanwhile, ok, okay, so]

# Words inside a clause that add nothing the planner uses.
fillers: [up, down, again, too, please, carefully, gently, slowly, quickly, now, just, also,
          away, there, completely, fully, all, instead, well, only, simply, kindly, safely,
          neatly, properly, right, around, whole, entire, over]
