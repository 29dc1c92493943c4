// The instruction parser: tokens, clause structure (verbs and synonyms, objects, drawers, places,
// relations, connectives, elided verbs), errors naming the word, and grounding against a scene
// (pronouns by the kind of thing the verb needs, "one ... the other", "them", descriptions).
#include <decobench/deco/instruction_parser.h>
#include <decobench/deco/scene_facts.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace decobench::deco {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using Kind = EntityPhrase::Kind;
using Quantity = EntityPhrase::Quantity;
using Role = RelationPhrase::Role;

InstructionParse MustParse(const std::string& text) {
  InstructionParse p = ParseInstruction(text);
  EXPECT_TRUE(p.ok) << text << ": " << p.error;
  return p;
}

TEST(InstructionParserTest, TokenizesWordsPossessivesAndPunctuation) {
  EXPECT_THAT(TokenizeInstruction("Take the block out, and place it on the Drawer's surface."),
              ElementsAre("take", "the", "block", "out", ",", "and", "place", "it", "on", "the",
                          "drawer", "'s", "surface", ","));
  EXPECT_THAT(TokenizeInstruction("the chest\xE2\x80\x99s top; strawberry-jello"),
              ElementsAre("the", "chest", "'s", "top", ",", "strawberry", "jello"));
  EXPECT_TRUE(TokenizeInstruction("  ").empty());
}

TEST(InstructionParserTest, ClausesVerbsObjectsAndRelations) {
  InstructionParse p = MustParse("put the block in the top drawer and close it");
  ASSERT_EQ(p.clauses.size(), 2u);
  EXPECT_EQ(p.clauses[0].verb, VerbClass::kMove);
  ASSERT_EQ(p.clauses[0].objects.size(), 1u);
  EXPECT_EQ(p.clauses[0].objects[0].kind, Kind::kObject);
  EXPECT_EQ(p.clauses[0].objects[0].noun, "block");
  ASSERT_EQ(p.clauses[0].relations.size(), 1u);
  EXPECT_EQ(p.clauses[0].relations[0].role, Role::kAmbiguous);
  EXPECT_EQ(p.clauses[0].relations[0].location.kind, Kind::kDrawer);
  EXPECT_THAT(p.clauses[0].relations[0].location.drawers, ElementsAre("top"));
  EXPECT_EQ(p.clauses[1].verb, VerbClass::kClose);
  EXPECT_EQ(p.clauses[1].objects[0].kind, Kind::kIt);

  p = MustParse(
      "take the block out of the bottom drawer and the block out of the top drawer and place them "
      "on the drawer's surface");
  ASSERT_EQ(p.clauses.size(), 3u);
  EXPECT_EQ(p.clauses[0].relations[0].role, Role::kSource);
  EXPECT_TRUE(p.clauses[1].elided);
  EXPECT_EQ(p.clauses[1].verb, VerbClass::kTake);
  EXPECT_THAT(p.clauses[1].relations[0].location.drawers, ElementsAre("top"));
  EXPECT_EQ(p.clauses[2].objects[0].kind, Kind::kThem);
  EXPECT_EQ(p.clauses[2].relations[0].location.kind, Kind::kPlace);
  EXPECT_EQ(p.clauses[2].relations[0].location.place, "chest_top");

  p = MustParse("move the blocks from the bottom and the top drawers onto the top of the chest");
  ASSERT_EQ(p.clauses.size(), 1u);
  EXPECT_EQ(p.clauses[0].objects[0].quantity, Quantity::kAll);
  EXPECT_THAT(p.clauses[0].relations[0].location.drawers, ElementsAre("bottom", "top"));
  EXPECT_EQ(p.clauses[0].relations[1].role, Role::kDestination);
  EXPECT_EQ(p.clauses[0].relations[1].location.place, "chest_top");

  p = MustParse("exchange the positions of the spam and the sugar");
  ASSERT_EQ(p.clauses.size(), 1u);
  EXPECT_EQ(p.clauses[0].verb, VerbClass::kExchange);
  ASSERT_EQ(p.clauses[0].objects.size(), 2u);
  EXPECT_EQ(p.clauses[0].objects[1].noun, "sugar");

  p = MustParse("swap the sugar in the cupboard with the spam on the table");
  ASSERT_EQ(p.clauses[0].objects.size(), 2u);
  EXPECT_EQ(p.clauses[0].relations[0].after_object, 1);
  EXPECT_EQ(p.clauses[0].relations[1].after_object, 2);

  p = MustParse("clean all the dirt and rubbish into the dustpan");
  EXPECT_EQ(p.clauses[0].verb, VerbClass::kSweep);
  ASSERT_EQ(p.clauses[0].objects.size(), 2u);
  EXPECT_EQ(p.clauses[0].objects[0].noun, "dirt");
  EXPECT_EQ(p.clauses[0].objects[1].noun, "rubbish");

  p = MustParse("use the broom to sweep the dirt into the dust pan");
  ASSERT_EQ(p.clauses.size(), 1u);
  EXPECT_EQ(p.clauses[0].relations[0].location.place, "dustpan");

  p = MustParse("slide the top drawer back into the chest");
  EXPECT_EQ(p.clauses[0].verb, VerbClass::kSlide);
  EXPECT_TRUE(p.clauses[0].direction_in);
  p = MustParse("pull out the middle drawer of the chest");
  EXPECT_TRUE(p.clauses[0].direction_out);
  EXPECT_THAT(p.clauses[0].objects[0].drawers, ElementsAre("middle"));
  p = MustParse("leave the drawer open");
  EXPECT_EQ(p.clauses[0].state, DrawerState::kOpen);
  EXPECT_TRUE(p.clauses[0].objects[0].drawers.empty());

  p = MustParse("take the sugar out of the cupboard and put the spam in");
  EXPECT_EQ(p.clauses[1].relations[0].location.kind, Kind::kImplicit);
  p = MustParse(
      "remove the strawberry jello box from the top drawer and put it on top of the chest");
  EXPECT_EQ(p.clauses[0].objects[0].noun, "strawberry jello");
  EXPECT_EQ(p.clauses[1].relations[0].location.place, "chest_top");
  p = MustParse("open the top drawer, then close it");
  EXPECT_EQ(p.clauses.size(), 2u);
  p = MustParse("Open the top drawer and then close it again.");
  EXPECT_EQ(p.clauses.size(), 2u);
}

TEST(InstructionParserTest, Quantities) {
  auto q = [](const std::string& text) {
    InstructionParse p = ParseInstruction(text);
    EXPECT_TRUE(p.ok) << p.error;
    return p.ok ? p.clauses[0].objects[0] : EntityPhrase{};
  };
  EXPECT_EQ(q("put two blocks in the top drawer").quantity, Quantity::kCount);
  EXPECT_EQ(q("put two blocks in the top drawer").count, 2);
  EXPECT_EQ(q("put both blocks in the top drawer").quantity, Quantity::kAll);
  EXPECT_EQ(q("put both blocks in the top drawer").count, 2);
  EXPECT_EQ(q("put the two blocks in the top drawer").quantity, Quantity::kAll);
  EXPECT_EQ(q("put the other block in the top drawer").quantity, Quantity::kOther);
  EXPECT_EQ(q("put the second block in the top drawer").quantity, Quantity::kOther);
  EXPECT_EQ(q("put another block in the top drawer").quantity, Quantity::kOther);
  EXPECT_EQ(q("put one block in the top drawer").quantity, Quantity::kIndefinite);
  EXPECT_EQ(q("put a block in the top drawer").quantity, Quantity::kIndefinite);
  EXPECT_EQ(q("put the block in the top drawer").quantity, Quantity::kDefinite);
  EXPECT_EQ(q("put the blocks in the top drawer").quantity, Quantity::kAll);
}

TEST(InstructionParserTest, ErrorsNameTheWord) {
  InstructionParse p = ParseInstruction("frobnicate the block");
  EXPECT_FALSE(p.ok);
  EXPECT_EQ(p.word, "frobnicate");
  EXPECT_THAT(p.error, HasSubstr("unknown word 'frobnicate'"));
  p = ParseInstruction("put the block in the top");
  EXPECT_FALSE(p.ok);
  EXPECT_THAT(p.error, HasSubstr("drawer"));
  p = ParseInstruction("the block in the top drawer");
  EXPECT_FALSE(p.ok);
  EXPECT_THAT(p.error, HasSubstr("verb"));
  p = ParseInstruction("put the block in the top drawer close it");
  EXPECT_FALSE(p.ok);
  EXPECT_EQ(p.word, "close");
  p = ParseInstruction("sweep the dirt with the spoon");
  EXPECT_FALSE(p.ok);
  EXPECT_EQ(p.word, "spoon");
  EXPECT_FALSE(ParseInstruction("").ok);
}

// ---- grounding ----

struct Scene {
  World world;
  SymbolicState state;
  explicit Scene(const SceneFacts& facts)
      : world(World::FromFacts(facts)), state(StateFromFacts(world, facts)) {}
};

Scene DrawerScene(std::map<std::string, std::string> places) {
  SceneFacts f;
  f.drawer_opening = {{"bottom", 0.0}, {"middle", 0.0}, {"top", 0.0}};
  f.object_place = std::move(places);
  return Scene(f);
}

std::string Goal(const std::string& text, const Scene& scene) {
  const GroundedGoal g = GroundInstruction(ParseInstruction(text), scene.world, scene.state);
  if (g.status != PlanStatus::kOk) return std::string(PlanStatusName(g.status)) + ": " + g.detail;
  return DescribeGoal(g.goal, scene.world);
}

TEST(InstructionGroundingTest, PronounsFollowWhatTheVerbNeeds) {
  const Scene s = DrawerScene({{"block_a", "chest_top"}});
  EXPECT_EQ(Goal("put the block in the top drawer and close it", s),
            "[block_a in drawer:top] then [drawer top closed]");
  EXPECT_EQ(Goal("open the middle drawer, put the block inside and shut the drawer", s),
            "[drawer middle open] then [block_a in drawer:middle] then [drawer middle closed]");
  EXPECT_EQ(Goal("open the middle drawer and put the block in it", s),
            "[drawer middle open] then [block_a in drawer:middle]");
  EXPECT_EQ(Goal("close it", s).rfind("unparsable", 0), 0u);
}

TEST(InstructionGroundingTest, OneTheOtherTwoBothThem) {
  const Scene two = DrawerScene({{"block_a", "chest_top"}, {"block_b", "chest_top"}});
  EXPECT_EQ(Goal("put one block in the top drawer and the other block in the bottom drawer", two),
            "[?block0 in drawer:top] then [?block1 in drawer:bottom]");
  EXPECT_EQ(Goal("put both blocks in the top drawer", two),
            "[block_a in drawer:top, block_b in drawer:top]");
  EXPECT_EQ(Goal("put two blocks in the top drawer", two),
            "[block_a in drawer:top, block_b in drawer:top]");
  const Scene apart = DrawerScene({{"block_a", "drawer:bottom"}, {"block_b", "drawer:top"}});
  EXPECT_EQ(Goal("take the block out of the top drawer and the block out of the bottom drawer and "
                 "place them on "
                 "the chest",
                 apart),
            "[block_b not in drawer:top] then [block_a not in drawer:bottom] then [block_b in "
            "chest_top, block_a in "
            "chest_top]");
  EXPECT_EQ(
      Goal("get one block out of the top drawer, close it, then get the other block out of the "
           "bottom drawer",
           apart),
      "[block_b not in drawer:top] then [drawer top closed] then [block_a not in drawer:bottom]");
  // The same definite noun again is the same object.
  EXPECT_EQ(Goal("take the block out of the top drawer and place the block on the drawer's surface",
                 apart),
            "[block_b not in drawer:top] then [block_b in chest_top]");
  const Scene three =
      DrawerScene({{"block_a", "chest_top"}, {"block_b", "chest_top"}, {"block_c", "chest_top"}});
  EXPECT_EQ(Goal("put two blocks in the top drawer", three),
            "[?block0 in drawer:top, ?block1 in drawer:top]");
}

TEST(InstructionGroundingTest, DescriptionsSourcesAndDestinations) {
  const Scene s = DrawerScene({{"block_a", "drawer:middle"}, {"jello", "drawer:top"}});
  EXPECT_EQ(Goal("transfer the block in the middle drawer into the bottom drawer", s),
            "[block_a in drawer:bottom]");
  EXPECT_EQ(Goal("pull out the middle drawer and move the block inside it onto the chest", s),
            "[drawer middle open] then [block_a in chest_top]");
  EXPECT_EQ(
      Goal("open the top drawer, take the strawberry jello out and put it on top of the chest", s),
      "[drawer top open] then [jello not in drawer:top] then [jello in chest_top]");
  EXPECT_THAT(Goal("put the block into the chest", s), HasSubstr("name the drawer"));

  SceneFacts cupboard;
  cupboard.object_place = {{"sugar", "cupboard"}, {"spam", "table"}, {"broom", "cupboard"}};
  const Scene c(cupboard);
  EXPECT_EQ(Goal("take the sugar out of the cupboard and put the spam in", c),
            "[sugar not in cupboard] then [spam in cupboard]");
  EXPECT_EQ(Goal("exchange the positions of the spam and the sugar", c),
            "[spam in cupboard, sugar in table]");
  EXPECT_EQ(Goal("get the broom from the cupboard and stand it in the holder on the table", c),
            "[broom not in cupboard] then [broom in holder]");
  EXPECT_EQ(Goal("put the broom on the table", c), "[broom in table|holder]");
  EXPECT_EQ(Goal("pick up the spam and put it in the cupboard", c), "[spam in cupboard]");
  EXPECT_EQ(Goal("pick up the spam", c), "[spam held]");
}

TEST(InstructionGroundingTest, SweepAndRubbish) {
  SceneFacts f;
  f.object_place = {{"broom", "holder"}, {"rubbish", "table"}};
  f.dirt_total = 5;
  const Scene s(f);
  EXPECT_EQ(Goal("clean all the dirt and rubbish into the dustpan", s),
            "[all dirt in dustpan, rubbish in dustpan]");
  EXPECT_EQ(Goal("put the rubbish in the dustpan and sweep the dirt into it too", s),
            "[rubbish in dustpan] then [all dirt in dustpan]");
  EXPECT_EQ(Goal("drop the rubbish in the dustpan, then sweep the dirt in", s),
            "[rubbish in dustpan] then [all dirt in dustpan]");
  EXPECT_EQ(Goal("sweep the table", s), "[all dirt in dustpan]");
  EXPECT_EQ(Goal("brush the dirt on the table into the dustpan", s), "[all dirt in dustpan]");
  EXPECT_THAT(Goal("sweep the dirt into the cupboard", s), HasSubstr("no_plan"));
  EXPECT_THAT(Goal("put the block in the top drawer", s), HasSubstr("unknown_object"));
}

// No part of an instruction is dropped: a phrase the grounding does not use is an error naming
// its words, whatever the grammar made of it.
TEST(InstructionGroundingTest, EveryPhraseMustBeUsedOrTheInstructionIsRefused) {
  const Scene two = DrawerScene({{"block_a", "chest_top"}, {"block_b", "chest_top"}});
  // A location phrase added to a drawer clause (built by hand, independent of the grammar).
  InstructionParse parse = MustParse("close the top drawer");
  RelationPhrase extra;
  extra.role = Role::kAmbiguous;
  extra.preposition = "in";
  extra.location.kind = Kind::kDrawer;
  extra.location.drawers = {"middle"};
  parse.tokens.insert(parse.tokens.end(), {"in", "the", "middle", "drawer"});
  extra.tokens = {4};
  extra.location.tokens = {5, 6, 7};
  parse.clauses[0].relations.push_back(extra);
  const GroundedGoal g = GroundInstruction(parse, two.world, two.state);
  EXPECT_EQ(g.status, PlanStatus::kUnparsable);
  EXPECT_THAT(g.detail, HasSubstr("'in the middle drawer' (word 5)"));
  // Through the grammar: a drawer verb carried over to a place it cannot use.
  EXPECT_THAT(
      Goal("put the block in the top drawer and close the other one in the middle drawer", two),
      HasSubstr("could not use 'in the middle drawer'"));
  SceneFacts kitchen;
  kitchen.object_place = {{"sugar", "cupboard"}, {"spam", "table"}};
  EXPECT_THAT(Goal("swap the spam with the sugar into the cupboard", Scene(kitchen)),
              HasSubstr("could not use 'into the cupboard'"));
}

// An elided clause takes the last verb that can act on what it names, not a participle about a
// drawer in between ("closing it afterwards").
TEST(InstructionGroundingTest, ElidedClauseTakesTheVerbThatFitsItsWords) {
  const Scene two = DrawerScene({{"block_a", "chest_top"}, {"block_b", "chest_top"}});
  EXPECT_EQ(Goal("put one block in the bottom drawer, closing it afterwards, and the other one in "
                 "the middle drawer",
                 two),
            "[?block0 in drawer:bottom] then [drawer bottom closed] then [?block1 in "
            "drawer:middle]");
  EXPECT_EQ(Goal("open the top drawer, close it, and then the bottom one", two),
            "[drawer top open] then [drawer top closed] then [drawer bottom closed]");
}

// Generic nouns name any movable object, resolved by the context; an ambiguous one names the
// candidates instead of picking one.
TEST(InstructionGroundingTest, GenericNounsAreResolvedByContextOrNameTheCandidates) {
  const Scene hidden = DrawerScene({{"block_a", "drawer:bottom"}});
  EXPECT_EQ(Goal("take the item out of the bottom drawer", hidden),
            "[block_a not in drawer:bottom]");
  EXPECT_EQ(Goal("take the thing out of the drawer and close it", hidden),
            "[block_a not in drawer:bottom] then [drawer bottom closed]");
  const Scene two = DrawerScene({{"block_a", "chest_top"}, {"block_b", "chest_top"}});
  EXPECT_THAT(Goal("put the object in the top drawer", two),
              HasSubstr("'the object' is ambiguous: it could be block_a or block_b"));
  EXPECT_EQ(Goal("put something in the top drawer", two), "[?thing0 in drawer:top]");
  SceneFacts mixed;
  mixed.drawer_opening = {{"bottom", 0.0}, {"middle", 0.0}, {"top", 0.0}};
  mixed.object_place = {{"block_a", "chest_top"}, {"strawberry_jello", "table"}};
  // Only the block goes into a drawer, only the jello into the cupboard.
  EXPECT_EQ(Goal("put the thing in the top drawer", Scene(mixed)), "[block_a in drawer:top]");
  EXPECT_EQ(Goal("put the item in the cupboard", Scene(mixed)), "[strawberry_jello in cupboard]");
  EXPECT_THAT(Goal("put everything in the cupboard", Scene(mixed)),
              HasSubstr("no_plan: 'everything': no skill puts block_a there"));
  SceneFacts kitchen;
  kitchen.object_place = {{"spam", "table"}, {"sugar", "table"}, {"strawberry_jello", "table"}};
  EXPECT_THAT(Goal("put the item in the cupboard", Scene(kitchen)),
              HasSubstr("it could be spam, strawberry_jello or sugar"));
  kitchen.object_place["sugar"] = "cupboard";
  kitchen.object_place.erase("strawberry_jello");
  EXPECT_EQ(Goal("put the thing that is on the table in the cupboard", Scene(kitchen)),
            "[spam in cupboard]");
}

TEST(InstructionGroundingTest, EmptyADrawerOntoOrIntoAPlace) {
  const Scene s = DrawerScene({{"block_a", "drawer:middle"}});
  EXPECT_EQ(Goal("empty the middle drawer onto the chest and close it", s),
            "[block_a in chest_top] then [drawer middle closed]");
  EXPECT_EQ(Goal("empty the middle drawer", s), "[block_a not in drawer:middle]");
  SceneFacts jello;
  jello.drawer_opening = {{"bottom", 0.0}, {"middle", 0.0}, {"top", 0.0}};
  jello.object_place = {{"strawberry_jello", "drawer:top"}};
  EXPECT_EQ(Goal("empty the top drawer into the cupboard", Scene(jello)),
            "[strawberry_jello in cupboard]");
}

// Wordings of the held-out sets: each construction as the grammar now takes it.
TEST(InstructionGroundingTest, ClausesPeopleWriteThatTheGrammarTakes) {
  EXPECT_THAT(TokenizeInstruction("when you're done"), ElementsAre("when", "you", "are", "done"));
  const Scene one = DrawerScene({{"block_a", "chest_top"}});
  EXPECT_EQ(Goal("open the second drawer from the top", one), "[drawer middle open]");
  EXPECT_EQ(Goal("open the first drawer from the bottom", one), "[drawer bottom open]");
  const Scene top = DrawerScene({{"block_a", "drawer:top"}});
  // A relative clause between commas describes; it does not start a clause.
  EXPECT_EQ(
      Goal("take out the block, which is in the top drawer, and set it on top of the chest", top),
      "[block_a not in drawer:top] then [block_a in chest_top]");
  const Scene two = DrawerScene({{"block_a", "chest_top"}, {"block_b", "chest_top"}});
  // A subject with its own verb after a comma is a new clause, not a second object.
  EXPECT_EQ(Goal("put one of the blocks in the top drawer and shut it, the other one goes in the "
                 "bottom drawer",
                 two),
            "[?block0 in drawer:top] then [drawer top closed] then [?block1 in drawer:bottom]");
  EXPECT_THAT(Goal("open the top drawer and the middle drawer and leave them both open", two),
              HasSubstr("[drawer top open, drawer middle open]"));
  // "one ... the other" split a group named before.
  const Scene twomid = DrawerScene({{"block_a", "drawer:middle"}, {"block_b", "drawer:middle"}});
  EXPECT_THAT(Goal("take out both blocks from the middle drawer, put one on the chest and the "
                   "other in the top drawer",
                   twomid),
              HasSubstr("then [?block0 in chest_top] then [?block1 in drawer:top]"));
  SceneFacts kitchen;
  kitchen.object_place = {{"spam", "table"}, {"sugar", "table"}, {"strawberry_jello", "table"}};
  EXPECT_EQ(Goal("put every grocery except the sugar into the cupboard", Scene(kitchen)),
            "[spam in cupboard, strawberry_jello in cupboard]");
  // An exclusion makes a set of any phrase; groceries are put away into the cupboard.
  EXPECT_EQ(Goal("put away the groceries except the spam and the jello", Scene(kitchen)),
            "[sugar in cupboard]");
  const Scene k(kitchen);
  const GroundedGoal lead = GroundInstruction(
      ParseInstruction("put all three boxes away in the cabinet, starting with the sugar"), k.world,
      k.state);
  ASSERT_EQ(lead.status, PlanStatus::kOk) << lead.detail;
  const int sugar = k.world.ObjectIndex("sugar");
  for (size_t o = 0; o < k.world.objects().size(); ++o) {
    if (static_cast<int>(o) != sugar)
      EXPECT_LT(lead.goal.object_rank[sugar], lead.goal.object_rank[o]);
  }
  SceneFacts sweep;
  sweep.object_place = {{"broom", "cupboard"}, {"rubbish", "table"}};
  sweep.dirt_total = 5;
  EXPECT_EQ(Goal("pick up the rubbish and drop it into the dustpan, leaving the dirt where it is",
                 Scene(sweep)),
            "[rubbish in dustpan]");
  EXPECT_EQ(
      Goal("sweep the crumbs into the dustpan, but get rid of the rubbish first", Scene(sweep)),
      "[rubbish in dustpan] then [all dirt in dustpan]");
  // A move with a source and no destination takes the object out.
  EXPECT_EQ(Goal("bring the broom out of the cabinet", Scene(sweep)), "[broom not in cupboard]");
  SceneFacts open_mid;
  open_mid.drawer_opening = {{"bottom", 0.0}, {"middle", 0.24}, {"top", 0.0}};
  open_mid.object_place = {{"block_a", "drawer:middle"}};
  EXPECT_EQ(Goal("lift the cube out of there and push the drawer closed", Scene(open_mid)),
            "[block_a not in drawer:middle] then [drawer middle closed]");
  EXPECT_EQ(Goal("remove whatever is in the middle drawer", Scene(open_mid)),
            "[block_a not in drawer:middle]");
  SceneFacts jello;
  jello.drawer_opening = {{"bottom", 0.0}, {"middle", 0.0}, {"top", 0.0}};
  jello.object_place = {{"strawberry_jello", "drawer:top"}};
  EXPECT_EQ(Goal("open the top drawer, take the box out, and leave it on the chest with the "
                 "drawer open",
                 Scene(jello)),
            "[drawer top open] then [strawberry_jello not in drawer:top] then [strawberry_jello "
            "in chest_top, drawer top open]");
}

// Readings that used to give a plan the words do not ask for now give the intended goal or a
// typed error.
TEST(InstructionGroundingTest, NoPlanOtherThanTheWordsAskFor) {
  const Scene two = DrawerScene({{"block_a", "chest_top"}, {"block_b", "chest_top"}});
  EXPECT_THAT(Goal("put a block in the middle drawer and then put another one on top of it", two),
              HasSubstr("unparsable: 'on top of it' may mean on top of an object"));
  EXPECT_EQ(Goal("open the top drawer and put the block on top of it",
                 DrawerScene({{"block_a", "drawer:top"}})),
            "[drawer top open] then [block_a in chest_top]");
  SceneFacts kitchen;
  kitchen.object_place = {{"spam", "table"}, {"sugar", "table"}};
  EXPECT_THAT(Goal("put the spam in the cupboard, then swap it with the sugar", Scene(kitchen)),
              HasSubstr("both at table now; there is nothing to exchange"));
  SceneFacts sweep;
  sweep.object_place = {{"broom", "holder"}, {"rubbish", "table"}};
  sweep.dirt_total = 3;
  EXPECT_EQ(Goal("sweep the dirt into the dustpan and then put the broom back", Scene(sweep)),
            "[all dirt in dustpan] then [broom in holder]");
}

// ---- constructions: coordination, respectively, chosen drawers, repetition, exclusion ----

TEST(InstructionParserTest, CoordinatedColoursShareOneNoun) {
  for (const char* text : {"put the red and the blue block in the top drawer",
                           "put the red and blue blocks in the top drawer",
                           "put the red, and the blue cube in the top drawer"}) {
    SCOPED_TRACE(text);
    const InstructionParse p = MustParse(text);
    ASSERT_EQ(p.clauses.size(), 1u);
    ASSERT_EQ(p.clauses[0].objects.size(), 2u);
    EXPECT_EQ(p.clauses[0].objects[0].attribute, "red");
    EXPECT_EQ(p.clauses[0].objects[1].attribute, "blue");
    for (const EntityPhrase& o : p.clauses[0].objects) {
      EXPECT_EQ(o.noun, "block");
      EXPECT_EQ(o.quantity, Quantity::kDefinite);  // one object per colour, not a set
      EXPECT_FALSE(o.plural);
    }
  }
  // A colour the lexicon lacks is named as an unknown word.
  const InstructionParse green = ParseInstruction("put the red and the green block in the drawer");
  EXPECT_EQ(green.status, PlanStatus::kUnknownWord);
  EXPECT_EQ(green.word, "green");
  // Colours do not coordinate places.
  EXPECT_FALSE(ParseInstruction("put the block next to the red and blue blocks").ok);
}

TEST(InstructionParserTest, RespectivelyRepetitionAndExclusionsAreRecorded) {
  InstructionParse p =
      MustParse("put the red and the blue block in the top and bottom drawers, respectively");
  ASSERT_EQ(p.clauses.size(), 1u);
  EXPECT_TRUE(p.clauses[0].respectively);
  EXPECT_THAT(p.clauses[0].relations[0].location.drawers, ElementsAre("top", "bottom"));

  p = MustParse("open and close the top drawer twice");
  ASSERT_EQ(p.clauses.size(), 2u);
  EXPECT_EQ(p.clauses[1].repeat, 2);
  EXPECT_EQ(MustParse("open the top drawer and close it three times").clauses[1].repeat, 3);
  EXPECT_EQ(MustParse("close the top drawer once").clauses[0].repeat, 1);
  p = MustParse("open the top drawer, close it, then do it again");
  ASSERT_EQ(p.clauses.size(), 3u);
  EXPECT_TRUE(p.clauses[2].repeat_previous);
  EXPECT_EQ(p.clauses[2].repeat, 2);
  EXPECT_TRUE(MustParse("open the drawer and shut it, two times").clauses.back().repeat_previous);
  const InstructionParse twice_more = ParseInstruction("open the top drawer, then repeat it twice");
  EXPECT_EQ(twice_more.status, PlanStatus::kUnparsable);
  EXPECT_THAT(twice_more.error, HasSubstr("does not say how often in all"));

  p = MustParse("take the spam out of the cupboard, not the sugar");
  ASSERT_EQ(p.clauses.size(), 1u);
  ASSERT_EQ(p.clauses[0].objects[0].excluded.size(), 1u);
  EXPECT_EQ(p.clauses[0].objects[0].excluded[0].noun, "sugar");
  p = MustParse("put every block but the red one in the bottom drawer");
  ASSERT_EQ(p.clauses.size(), 1u);  // "but" excludes, it does not start a clause
  EXPECT_EQ(p.clauses[0].objects[0].excluded[0].attribute, "red");
  p = MustParse("put the blocks in different drawers, not the top one");
  EXPECT_TRUE(p.clauses[0].relations[0].location.different);
  ASSERT_EQ(p.clauses[0].excluded_places.size(), 1u);
  EXPECT_THAT(p.clauses[0].excluded_places[0].drawers, ElementsAre("top"));
  EXPECT_TRUE(
      MustParse("put both blocks in the same drawer").clauses[0].relations[0].location.same);
  // "but" followed by a clause of its own still joins clauses.
  EXPECT_EQ(MustParse("put the red block in the top drawer, but the blue one in the bottom drawer")
                .clauses.size(),
            2u);
}

TEST(InstructionGroundingTest, CoordinationAndRespectivelyPairObjectsWithPlaces) {
  const Scene two = DrawerScene({{"block_a", "chest_top"}, {"block_b", "chest_top"}});
  EXPECT_EQ(Goal("put the blue and the red block in the bottom drawer", two),
            "[block_b in drawer:bottom, block_a in drawer:bottom]");
  EXPECT_EQ(Goal("put the red and the blue block in the top and bottom drawers respectively", two),
            "[block_a in drawer:top, block_b in drawer:bottom]");
  EXPECT_EQ(Goal("move the blue block and the red block to the middle drawer and the top drawer, "
                 "respectively",
                 two),
            "[block_b in drawer:middle, block_a in drawer:top]");
  const Scene apart = DrawerScene({{"block_a", "drawer:middle"}, {"block_b", "drawer:top"}});
  // A set comes out of the places by where each one is, in the order the places are named.
  EXPECT_EQ(Goal("take the blocks out of the top and middle drawers respectively", apart),
            "[block_b not in drawer:top, block_a not in drawer:middle]");
  EXPECT_THAT(Goal("take the blocks out of the middle, top and bottom drawers respectively", apart),
              HasSubstr("unparsable: 'respectively' pairs each object with one place, in order, "
                        "but 'take the blocks out of the middle, top and bottom drawers "
                        "respectively' names 2 objects (that fit its description) and 3 places"));
  EXPECT_THAT(Goal("put the red and the blue block in the top drawer respectively", two),
              HasSubstr("names 2 objects (that fit its description) and 1 place"));
  EXPECT_THAT(Goal("take the blocks out of the top and bottom drawers respectively", apart),
              HasSubstr("names 1 object (that fit its description) and 2 places"));
}

TEST(InstructionGroundingTest, DrawersThePlannerChooses) {
  const Scene two = DrawerScene({{"block_a", "chest_top"}, {"block_b", "chest_top"}});
  const std::string any = "drawer:bottom|drawer:middle|drawer:top";
  const std::string apart =
      "[block_a in " + any + ", block_b in " + any + ", block_b apart from block_a]";
  EXPECT_EQ(Goal("put the blocks in different drawers", two), apart);
  EXPECT_EQ(Goal("put the two blocks into two separate drawers", two), apart);
  EXPECT_EQ(Goal("put each block in a different drawer", two), apart);
  const std::string together =
      "[block_a in " + any + ", block_b in " + any + ", block_b with block_a]";
  EXPECT_EQ(Goal("put both blocks in the same drawer", two), together);
  EXPECT_EQ(Goal("put both blocks in one drawer", two), together);
  // As many named drawers as objects: one each, the planner pairs them.
  EXPECT_EQ(Goal("put the blocks in the top and bottom drawers", two),
            "[block_a in drawer:top|drawer:bottom, block_b in drawer:top|drawer:bottom, block_b "
            "apart from block_a]");
  // "the same drawer" after a drawer was named is that drawer; "another drawer" is not it.
  EXPECT_EQ(Goal("put one block in the top drawer and the other in the same drawer", two),
            "[?block0 in drawer:top] then [?block1 in drawer:top]");
  EXPECT_EQ(Goal("put the red block in the top drawer and the blue one in another drawer", two),
            "[block_a in drawer:top] then [block_b in drawer:bottom|drawer:middle]");
  EXPECT_EQ(Goal("put the blocks in different drawers, not the bottom one", two),
            "[block_a in drawer:middle|drawer:top, block_b in drawer:middle|drawer:top, block_b "
            "apart from block_a]");
  // "the same drawer" / "a different drawer" after a drawer the planner chose: relative to the
  // objects put there.
  EXPECT_EQ(Goal("put the red block in a drawer and the blue one in the same drawer", two),
            "[block_a in " + any + "] then [block_b in " + any + ", block_b with block_a]");
  EXPECT_EQ(Goal("put the red block in a drawer and the blue one in a different drawer", two),
            "[block_a in " + any + "] then [block_b in " + any + ", block_b apart from block_a]");
  EXPECT_EQ(Goal("place each cube in its own drawer", two), apart);
  // Failures name why.
  const Scene one = DrawerScene({{"block_a", "chest_top"}});
  EXPECT_THAT(Goal("put the block in different drawers", one),
              HasSubstr("unparsable: 'put the block in different drawers': different drawers "
                        "need two or more objects"));
  EXPECT_THAT(Goal("put the blocks in three different drawers", two),
              HasSubstr("3 drawers for 2 objects"));
  const Scene three =
      DrawerScene({{"block_a", "chest_top"}, {"block_b", "chest_top"}, {"block_c", "chest_top"}});
  EXPECT_THAT(Goal("put the blocks in different drawers, not the top one", three),
              HasSubstr("no_plan: 'put the blocks in different drawers, not the top one': 3 "
                        "objects cannot go into 2 different drawers"));
  EXPECT_THAT(Goal("put the block in the top drawer, not the top drawer", one),
              HasSubstr("excluding 'the top drawer' leaves nowhere to put it"));
}

TEST(InstructionGroundingTest, RepetitionRepeatsTheShortestRunThatUndoesItself) {
  const Scene one = DrawerScene({{"block_a", "chest_top"}});
  const std::string cycle = "[drawer top open] then [drawer top closed]";
  EXPECT_EQ(Goal("open and close the top drawer twice", one), cycle + " then " + cycle);
  EXPECT_EQ(Goal("open the top drawer and close it, then do it again", one),
            cycle + " then " + cycle);
  EXPECT_EQ(Goal("open the top drawer and close it three times", one),
            cycle + " then " + cycle + " then " + cycle);
  EXPECT_EQ(Goal("put the block in the top drawer, take it out again and repeat that", one),
            "[block_a in drawer:top] then [block_a not in drawer:top] then [block_a in drawer:top] "
            "then [block_a not in drawer:top]");
  EXPECT_EQ(Goal("close the top drawer once", one), "[drawer top closed]");
  EXPECT_THAT(Goal("put the block in the top drawer twice", one),
              HasSubstr("unparsable: 'twice': doing 'put the block in the top drawer twice' again "
                        "changes nothing"));
  EXPECT_THAT(Goal("do it again", one), HasSubstr("there is nothing before it to repeat"));
}

TEST(InstructionGroundingTest, ExclusionsRemoveObjectsFromTheSet) {
  const Scene two = DrawerScene({{"block_a", "chest_top"}, {"block_b", "chest_top"}});
  EXPECT_EQ(Goal("put every block but the red one in the bottom drawer", two),
            "[block_b in drawer:bottom]");
  EXPECT_EQ(Goal("put both blocks except the blue one in the top drawer", two),
            "[block_a in drawer:top]");
  EXPECT_EQ(Goal("put all blocks other than the red one in the middle drawer", two),
            "[block_b in drawer:middle]");
  EXPECT_EQ(Goal("put the blocks in the top drawer, except the red one", two),
            "[block_b in drawer:top]");
  SceneFacts kitchen;
  kitchen.object_place = {
      {"spam", "cupboard"}, {"sugar", "cupboard"}, {"strawberry_jello", "table"}};
  EXPECT_EQ(Goal("take the spam out of the cupboard, not the sugar", Scene(kitchen)),
            "[spam not in cupboard]");
  EXPECT_EQ(Goal("take all the groceries out of the cupboard except the spam", Scene(kitchen)),
            "[sugar not in cupboard]");
  EXPECT_EQ(Goal("take everything out of the cupboard but the sugar", Scene(kitchen)),
            "[spam not in cupboard]");
  EXPECT_THAT(Goal("put every block but the red and the blue one in the top drawer", two),
              HasSubstr("unknown_object: 'every block but the red and the blue one': nothing is "
                        "left"));
  EXPECT_THAT(Goal("take the spam out of the cupboard, not the table", Scene(kitchen)),
              HasSubstr("unparsable"));
}

}  // namespace
}  // namespace decobench::deco
