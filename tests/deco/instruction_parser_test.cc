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

}  // namespace
}  // namespace decobench::deco
