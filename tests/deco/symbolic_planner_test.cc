// The symbolic planner: every long-horizon task of the registry, every variation and paraphrase,
// planned from facts read off its real seeded initial state, gives the task's declared chain; the
// atomic tasks plan themselves; held-out paraphrases and new compositions plan; impossible or
// unknown instructions fail with a typed reason.
#include <decobench/config.h>
#include <decobench/deco/scene_facts.h>
#include <decobench/deco/symbolic_planner.h>
#include <decobench/task/task_spec.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <iostream>
#include <map>

#include "../support/shipped.h"

namespace decobench::deco {
namespace {

using ::testing::HasSubstr;

const task::TaskRegistry& Registry() { return test::ShippedRegistry(); }

const InstructionLibrary& Library() {
  static const InstructionLibrary library = LibraryFromRegistry(Registry());
  return library;
}

sim::ModelPtr SceneOf(const task::TaskSpec& spec) {
  static std::map<std::string, sim::ModelPtr> cache;
  auto& model = cache[spec.scene];
  if (!model) model = task::LoadSceneModel(spec, kAssetDir);
  return model;
}

// Facts of the seeded initial state of every variation of `spec`.
std::vector<SceneFacts> InitialFacts(const task::TaskSpec& spec, std::uint64_t seed) {
  task::BoundTask bound(spec, SceneOf(spec));
  sim::Simulation sim(bound.model());
  std::vector<SceneFacts> facts;
  for (int v = 0; v < spec.num_variations(); ++v) {
    bound.ApplyInitialState(sim, v, seed);
    facts.push_back(SceneFactsFromSimulation(sim));
  }
  return facts;
}

// The declared chain as planned steps: task, complete fields, the atomic variation's first text.
std::vector<PlannedStep> DeclaredChain(const task::TaskSpec& spec, int v) {
  std::vector<PlannedStep> steps;
  for (const task::AtomicStep& s : Registry().Steps(spec, v)) {
    const task::TaskSpec& atomic = Registry().Get(s.task);
    steps.push_back({s.task, s.fields, atomic.Instructions(s.variation).front()});
  }
  return steps;
}

std::string Describe(const std::vector<PlannedStep>& steps) {
  std::string out;
  for (const PlannedStep& s : steps)
    out += "\n  " + DescribeStep(s.task, s.fields) + " \"" + s.instruction + "\"";
  return out.empty() ? " (none)" : out;
}

PlanResult PlanFor(const std::string& instruction, const SceneFacts& facts,
                   const InstructionLibrary& library = Library()) {
  SymbolicPlanner planner;
  PlannerObservation observation;
  observation.facts = facts;
  return planner.Plan(instruction, observation, library);
}

std::vector<std::string> Tasks(const PlanResult& r) {
  std::vector<std::string> out;
  for (const PlannedStep& s : r.steps) out.push_back(DescribeStep(s.task, s.fields));
  return out;
}

TEST(SymbolicPlannerTest, EveryLongHorizonTaskPlansItsChainFromItsInitialState) {
  int tasks = 0, plans = 0;
  for (const task::TaskSpec& spec : Registry().tasks()) {
    if (spec.kind != task::TaskKind::kLongHorizon) continue;
    ++tasks;
    for (std::uint64_t seed : {0u, 7u}) {
      const std::vector<SceneFacts> facts = InitialFacts(spec, seed);
      for (int v = 0; v < spec.num_variations(); ++v) {
        const std::vector<PlannedStep> expected = DeclaredChain(spec, v);
        ASSERT_FALSE(expected.empty()) << spec.id;
        for (const std::string& instruction : spec.Instructions(v)) {
          SCOPED_TRACE(spec.id + "/" + spec.variations[v].name + " seed " + std::to_string(seed) +
                       ": \"" + instruction + "\"\n  facts: " + DescribeFacts(facts[v]));
          const PlanResult r = PlanFor(instruction, facts[v]);
          ++plans;
          ASSERT_EQ(r.status, PlanStatus::kOk) << PlanStatusName(r.status) << ": " << r.detail;
          EXPECT_EQ(r.steps, expected)
              << "planned:" << Describe(r.steps) << "\ndeclared:" << Describe(expected) << "\n"
              << r.detail;
        }
      }
    }
  }
  EXPECT_GE(tasks, 11);
  EXPECT_GT(plans, 100);
}

// Paraphrases in no task file, written against the task's fields; each must plan the declared
// chain of every variation.
const std::map<std::string, std::vector<std::string>>& HeldOutParaphrases() {
  static const std::map<std::string, std::vector<std::string>> paraphrases = {
      {"put_in_without_close",
       {"put the block in the {o} drawer", "open the {o} drawer, then drop the block into it",
        "slide out the {o} drawer and place the cube in the drawer",
        "Please move the block from the chest into the {o} drawer."}},
      {"put_in_and_close",
       {"put the block in the {o} drawer and then shut it",
        "pull the {o} drawer open, drop the block inside, and push it closed",
        "place the block into the {o} drawer and close the drawer",
        "first open the {o} drawer, next put the block in, finally close it"}},
      {"take_out_without_close",
       {"take the block out of the {o} drawer", "remove the block from the {o} drawer",
        "get the cube from the {o} drawer and set it on top of the chest",
        "open the {o} drawer and take out the block"}},
      {"take_out_and_close",
       {"take the block out of the {o} drawer and close it",
        "remove the block from the {o} drawer, put it on the chest, then shut the drawer",
        "get the block out of the {o} drawer and push the drawer closed"}},
      {"put_two_in_same",
       {"put both blocks into the {o} drawer", "place the two blocks in the {o} drawer",
        "put all the blocks in the {o} drawer", "put 2 blocks in the {o} drawer",
        "put a block in the {o} drawer and another one in it too"}},
      {"take_two_out_of_same",
       {"take both blocks out of the {o} drawer", "remove the two blocks from the {o} drawer",
        "take all blocks out of the {o} drawer and put them on top of the chest"}},
      {"put_two_in_different",
       {"put a block in the {o0} drawer and the other block in the {o1} drawer",
        "place one block into the {o0} drawer, then place the other one into the {o1} drawer",
        "put one cube in the {o0} drawer and another cube in the {o1} drawer"}},
      {"take_two_out_of_different",
       {"take the block out of the {o0} drawer and then the block out of the {o1} drawer",
        "remove the block from the {o0} drawer and the block from the {o1} drawer",
        "take the blocks out of the {o0} and {o1} drawers and put them on the chest"}},
      {"box_exchange",
       {"swap the spam and the sugar", "switch the sugar with the spam",
        "take the sugar out of the cupboard and put the spam in the cupboard",
        "put the sugar on the table and the spam in the cupboard"}},
      {"sweep_and_drop",
       {"put the rubbish and the dirt in the dustpan",
        "drop the trash into the dustpan and sweep the dirt into it",
        "sweep the dirt and the rubbish into the dustpan", "clean the table"}},
      {"move_block_between_drawers",
       {"move the block from the {o0} drawer into the {o1} drawer",
        "take the block out of the {o0} drawer, close it, and put the block in the {o1} drawer",
        "put the block that is in the {o0} drawer into the {o1} drawer"}},
      // Cross-domain tasks as the paper words them, for when their files arrive.
      {"transfer_box",
       {"take the strawberry jello out of the {o} drawer and put it in the cupboard",
        "put the jello from the {o} drawer into the cupboard"}},
      {"retrieve_and_sweep",
       {"sweep the dirt into the dustpan", "clean the dirt into the dustpan"}},
  };
  return paraphrases;
}

TEST(SymbolicPlannerTest, HeldOutParaphrasesOfTheLongHorizonTasksPlanTheirChains) {
  int plans = 0;
  for (const task::TaskSpec& spec : Registry().tasks()) {
    if (spec.kind != task::TaskKind::kLongHorizon) continue;
    auto it = HeldOutParaphrases().find(spec.id);
    if (it == HeldOutParaphrases().end()) continue;
    const std::vector<SceneFacts> facts = InitialFacts(spec, 2);
    for (int v = 0; v < spec.num_variations(); ++v) {
      const std::vector<PlannedStep> expected = DeclaredChain(spec, v);
      for (const std::string& text : it->second) {
        const std::string instruction = task::TrySubstitute(text, spec.FieldsOf(v)).value();
        SCOPED_TRACE(spec.id + "/" + spec.variations[v].name + ": \"" + instruction +
                     "\"\n  facts: " + DescribeFacts(facts[v]));
        const PlanResult r = PlanFor(instruction, facts[v]);
        ++plans;
        EXPECT_EQ(r.status, PlanStatus::kOk) << PlanStatusName(r.status) << ": " << r.detail;
        EXPECT_EQ(r.steps, expected)
            << "planned:" << Describe(r.steps) << "\ndeclared:" << Describe(expected) << "\n"
            << r.detail;
      }
    }
  }
  EXPECT_GT(plans, 80);
}

TEST(SymbolicPlannerTest, EveryAtomicInstructionPlansItselfFromItsInitialState) {
  for (const task::TaskSpec& spec : Registry().tasks()) {
    if (spec.kind != task::TaskKind::kAtomic) continue;
    const std::vector<SceneFacts> facts = InitialFacts(spec, 3);
    for (int v = 0; v < spec.num_variations(); ++v) {
      const std::vector<PlannedStep> expected = {
          {spec.id, spec.FieldsOf(v), spec.Instructions(v).front()}};
      for (const std::string& instruction : spec.Instructions(v)) {
        SCOPED_TRACE(spec.id + "/" + spec.variations[v].name + ": \"" + instruction +
                     "\"\n  facts: " + DescribeFacts(facts[v]));
        const PlanResult r = PlanFor(instruction, facts[v]);
        ASSERT_EQ(r.status, PlanStatus::kOk) << PlanStatusName(r.status) << ": " << r.detail;
        EXPECT_EQ(r.steps, expected) << "planned:" << Describe(r.steps);
      }
    }
  }
}

TEST(SkillModelTest, EveryAtomicTaskHasExactlyOneSkillAndFieldsMatchTheTaskFile) {
  std::map<std::string, int> count;
  for (const SkillSchema& skill : BuiltInSkills()) ++count[skill.task];
  for (const task::TaskSpec& spec : Registry().tasks()) {
    if (spec.kind != task::TaskKind::kAtomic) continue;
    EXPECT_EQ(count[spec.id], 1) << spec.id << " needs one SkillSchema in src/deco/skill_model.cc";
  }
  for (const SkillSchema& skill : BuiltInSkills()) {
    const task::TaskSpec* spec = Registry().Find(skill.task);
    ASSERT_NE(spec, nullptr) << skill.task;
    for (const SkillArg& arg : skill.args) {
      const task::Fields fields = spec->FieldsOf(0);
      EXPECT_TRUE(fields.count(arg.field)) << skill.task << " has no field " << arg.field;
      EXPECT_EQ(spec->params.count(arg.field) > 0, !arg.selects_variation)
          << skill.task << "." << arg.field;
    }
  }
}

TEST(SkillModelTest, GroundedActionsCarryLibraryFieldsAndTexts) {
  SceneFacts f;
  f.drawer_opening = {{"bottom", 0.0}, {"middle", 0.0}, {"top", 0.0}};
  f.object_place = {{"block_a", "chest_top"}, {"block_b", "chest_top"}, {"jello", "drawer:top"}};
  const World world = World::FromFacts(f);
  const std::vector<GroundedAction> actions = GroundActions(world, Library(), BuiltInSkills());
  // open 3, put 3 x 2, take 3 x 2, box out 3 x 1, close 3; nothing of the other domains.
  EXPECT_EQ(actions.size(), 21u);
  bool found = false;
  for (const GroundedAction& a : actions) {
    EXPECT_TRUE(a.in_library) << a.Describe();
    if (a.task == "put_in_opened_drawer" && a.fields.at("o") == "top" &&
        a.fields.at("object") == "block_b") {
      found = true;
      EXPECT_EQ(a.instruction, "put the block in the top drawer");
    }
  }
  EXPECT_TRUE(found);
  EXPECT_EQ(DrawerStateOf(0.2), DrawerState::kOpen);
  EXPECT_EQ(DrawerStateOf(0.1), DrawerState::kAjar);
  EXPECT_EQ(DrawerStateOf(0.01), DrawerState::kClosed);
}

// ---- hand-built scenes ----

SceneFacts DrawerScene(std::map<std::string, std::string> places,
                       std::map<std::string, double> openings = {}) {
  SceneFacts f;
  f.drawer_opening = {{"bottom", 0.0}, {"middle", 0.0}, {"top", 0.0}};
  for (const auto& [d, q] : openings) f.drawer_opening[d] = q;
  f.object_place = std::move(places);
  return f;
}

SceneFacts CupboardScene(std::map<std::string, std::string> places) {
  SceneFacts f;
  f.object_place = std::move(places);
  return f;
}

SceneFacts RubbishScene(bool rubbish_on_table, const std::string& broom_place = "holder") {
  SceneFacts f;
  f.object_place = {{"broom", broom_place}};
  if (rubbish_on_table) f.object_place["rubbish"] = "table";
  f.dirt_total = 5;
  return f;
}

const std::string kOpenTop = "open_drawer {o: top}";
const std::string kOpenMiddle = "open_drawer {o: middle}";
const std::string kOpenBottom = "open_drawer {o: bottom}";
const std::string kCloseTop = "close_drawer {o: top}";
const std::string kCloseMiddle = "close_drawer {o: middle}";
const std::string kCloseBottom = "close_drawer {o: bottom}";

std::string Put(const std::string& o, const std::string& block = "block_a") {
  return "put_in_opened_drawer {o: " + o + ", object: " + block + "}";
}
std::string Take(const std::string& o, const std::string& block = "block_a") {
  return "take_out_of_opened_drawer {o: " + o + ", object: " + block + "}";
}

TEST(SymbolicPlannerTest, HeldOutCompositionsPlan) {
  const SceneFacts one_block = DrawerScene({{"block_a", "chest_top"}});
  EXPECT_EQ(Tasks(PlanFor("open the top drawer and then close it", one_block)),
            (std::vector<std::string>{kOpenTop, kCloseTop}));
  EXPECT_EQ(Tasks(PlanFor("put the block in the middle drawer and shut it", one_block)),
            (std::vector<std::string>{kOpenMiddle, Put("middle"), kCloseMiddle}));
  EXPECT_EQ(Tasks(PlanFor("Pull the bottom drawer open, drop the cube into it and push it shut.",
                          one_block)),
            (std::vector<std::string>{kOpenBottom, Put("bottom"), kCloseBottom}));
  EXPECT_EQ(Tasks(PlanFor(
                "first slide out the middle drawer, then put the block inside, and finally close "
                "the drawer",
                one_block)),
            (std::vector<std::string>{kOpenMiddle, Put("middle"), kCloseMiddle}));

  const SceneFacts in_top = DrawerScene({{"block_a", "drawer:top"}});
  EXPECT_EQ(
      Tasks(
          PlanFor("take the block out of the top drawer and put it in the bottom drawer", in_top)),
      (std::vector<std::string>{kOpenTop, Take("top"), kCloseTop, kOpenBottom, Put("bottom")}));
  EXPECT_EQ(
      Tasks(PlanFor("get the block from the top drawer onto the chest and leave the drawer open",
                    in_top)),
      (std::vector<std::string>{kOpenTop, Take("top")}));

  const SceneFacts two_in_middle =
      DrawerScene({{"block_a", "drawer:middle"}, {"block_b", "drawer:middle"}});
  EXPECT_EQ(Tasks(PlanFor("get both blocks out of the middle drawer and put them on the chest",
                          two_in_middle)),
            (std::vector<std::string>{kOpenMiddle, Take("middle"), Take("middle", "block_b")}));
  EXPECT_EQ(Tasks(PlanFor("take the other block out of the middle drawer", two_in_middle)).size(),
            2u);

  // Mention order decides between equally short plans.
  const SceneFacts two_on_top = DrawerScene({{"block_a", "chest_top"}, {"block_b", "chest_top"}});
  EXPECT_EQ(Tasks(PlanFor("put a block in the top drawer and another one in the bottom drawer",
                          two_on_top)),
            (std::vector<std::string>{kOpenTop, Put("top"), kCloseTop, kOpenBottom,
                                      Put("bottom", "block_b")}));
  // "one ... the other" picks the assignment with the shorter plan: block_a is in the top drawer.
  const SceneFacts a_in_top = DrawerScene({{"block_a", "drawer:top"}, {"block_b", "chest_top"}});
  EXPECT_EQ(
      Tasks(PlanFor("put one block in the bottom drawer and the other block in the top drawer",
                    a_in_top)),
      (std::vector<std::string>{kOpenBottom, Put("bottom", "block_b")}));

  // The jello box comes out by its own skill.
  const SceneFacts jello = DrawerScene({{"jello", "drawer:middle"}, {"block_a", "chest_top"}});
  EXPECT_EQ(
      Tasks(PlanFor("take the jello out of the middle drawer and put the block in the top drawer",
                    jello)),
      (std::vector<std::string>{kOpenMiddle, "box_out_of_opened_drawer {o: middle, object: jello}",
                                kCloseMiddle, kOpenTop, Put("top")}));

  // Cupboard and rubbish paraphrases.
  const SceneFacts groceries = CupboardScene({{"spam", "cupboard"}, {"sugar", "table"}});
  EXPECT_EQ(Tasks(PlanFor("swap the spam and the sugar", groceries)),
            (std::vector<std::string>{"box_out_of_cupboard {g: spam, item: spam}",
                                      "box_in_cupboard {g: sugar, item: sugar}"}));
  EXPECT_EQ(Tasks(PlanFor("drop the rubbish into the dustpan and then sweep up the dirt",
                          RubbishScene(true))),
            (std::vector<std::string>{"rubbish_in_dustpan {}", "sweep_to_dustpan {}"}));
}

TEST(SymbolicPlannerTest, CrossDomainCompositionsPlanWhereTheSceneHasBoth) {
  SceneFacts both = CupboardScene({{"sugar", "table"}, {"spam", "table"}, {"broom", "holder"}});
  both.dirt_total = 5;
  EXPECT_EQ(
      Tasks(PlanFor("put the sugar in the cupboard and sweep the dirt into the dustpan", both)),
      (std::vector<std::string>{"box_in_cupboard {g: sugar, item: sugar}", "sweep_to_dustpan {}"}));
  // Independent goals are reached in the order they are named.
  EXPECT_EQ(
      Tasks(PlanFor("sweep the dirt into the dustpan and put the sugar in the cupboard", both)),
      (std::vector<std::string>{"sweep_to_dustpan {}", "box_in_cupboard {g: sugar, item: sugar}"}));
  // The cupboard has a free slot for each grocery (assets/objects/container_capacity.yaml).
  EXPECT_EQ(Tasks(PlanFor("put the spam and the sugar in the cupboard", both)),
            (std::vector<std::string>{"box_in_cupboard {g: spam, item: spam}",
                                      "box_in_cupboard {g: sugar, item: sugar}"}));
}

TEST(SymbolicPlannerTest, PreconditionsTheInstructionDoesNotSayArePlanned) {
  // retrieve_and_sweep: the broom is in the cupboard.
  EXPECT_EQ(Tasks(PlanFor("sweep dirt to dustpan", RubbishScene(false, "cupboard"))),
            (std::vector<std::string>{"broom_out_of_cupboard {}", "sweep_to_dustpan {}"}));
  // Sweeping needs the table clear of rubbish.
  EXPECT_EQ(Tasks(PlanFor("sweep dirt to dustpan", RubbishScene(true))),
            (std::vector<std::string>{"rubbish_in_dustpan {}", "sweep_to_dustpan {}"}));
  // Only one drawer open at a time.
  const SceneFacts middle_open = DrawerScene({{"block_a", "chest_top"}}, {{"middle", 0.24}});
  EXPECT_EQ(Tasks(PlanFor("put the block in the top drawer", middle_open)),
            (std::vector<std::string>{kCloseMiddle, kOpenTop, Put("top")}));
  // An ajar drawer is neither open nor closed: it is opened, or closed, first.
  const SceneFacts ajar = DrawerScene({{"block_a", "chest_top"}}, {{"top", 0.08}});
  EXPECT_EQ(Tasks(PlanFor("put the block in the top drawer", ajar)),
            (std::vector<std::string>{kOpenTop, Put("top")}));
  EXPECT_EQ(Tasks(PlanFor("open the bottom drawer", ajar)),
            (std::vector<std::string>{kCloseTop, kOpenBottom}));
  // The spam goes into a free slot beside the sugar; with a one-slot cupboard the sugar must
  // leave first.
  const SceneFacts sugar_in = CupboardScene({{"spam", "table"}, {"sugar", "cupboard"}});
  EXPECT_EQ(Tasks(PlanFor("put the spam in the cupboard", sugar_in)),
            (std::vector<std::string>{"box_in_cupboard {g: spam, item: spam}"}));
  {
    ContainerCapacity one;
    SymbolicPlanner small({}, MakeBuiltInSkills(one));
    PlannerObservation observation;
    observation.facts = sugar_in;
    EXPECT_EQ(Tasks(small.Plan("put the spam in the cupboard", observation, Library())),
              (std::vector<std::string>{"box_out_of_cupboard {g: sugar, item: sugar}",
                                        "box_in_cupboard {g: spam, item: spam}"}));
  }
}

TEST(SymbolicPlannerTest, SatisfiedGoalsGiveEmptyPlans) {
  const SceneFacts in_top = DrawerScene({{"block_a", "drawer:top"}});
  for (const char* instruction : {"put the block in the top drawer", "close the bottom drawer",
                                  "take the block out of the middle drawer",
                                  "put the block in the top drawer and close it"}) {
    SCOPED_TRACE(instruction);
    const PlanResult r = PlanFor(instruction, in_top);
    EXPECT_EQ(r.status, PlanStatus::kAlreadySatisfied) << r.detail;
    EXPECT_TRUE(r.ok());
    EXPECT_TRUE(r.steps.empty());
  }
  EXPECT_EQ(PlanFor("put the sugar on the table", CupboardScene({{"sugar", "table"}})).status,
            PlanStatus::kAlreadySatisfied);
  SceneFacts swept = RubbishScene(false);
  swept.dirt_in_dustpan = 5;
  EXPECT_EQ(PlanFor("sweep the dirt into the dustpan", swept).status,
            PlanStatus::kAlreadySatisfied);
}

TEST(SymbolicPlannerTest, UnknownObjectsAndGibberishFailWithAReason) {
  const SceneFacts one_block = DrawerScene({{"block_a", "chest_top"}});
  PlanResult r = PlanFor("put the spam in the cupboard", one_block);
  EXPECT_EQ(r.status, PlanStatus::kUnknownObject);
  EXPECT_THAT(r.detail, HasSubstr("spam"));
  r = PlanFor("put two blocks in the top drawer", one_block);
  EXPECT_EQ(r.status, PlanStatus::kUnknownObject) << r.detail;
  r = PlanFor("put the other block in the top drawer", one_block);
  EXPECT_EQ(r.status, PlanStatus::kUnknownObject) << r.detail;
  r = PlanFor("open the top drawer", CupboardScene({{"spam", "table"}}));
  EXPECT_EQ(r.status, PlanStatus::kUnknownObject);
  EXPECT_THAT(r.detail, HasSubstr("drawer"));
  r = PlanFor("sweep dirt to dustpan", one_block);
  EXPECT_EQ(r.status, PlanStatus::kUnknownObject);

  // Words the lexicon cannot place are kUnknownWord (issue 13: a typed error naming the word).
  r = PlanFor("flibber the wobble", one_block);
  EXPECT_EQ(r.status, PlanStatus::kUnknownWord);
  EXPECT_THAT(r.detail, HasSubstr("flibber"));
  r = PlanFor("put the block in the top drawer and frobnicate it", one_block);
  EXPECT_EQ(r.status, PlanStatus::kUnknownWord);
  EXPECT_THAT(r.detail, HasSubstr("frobnicate"));
  r = PlanFor("put the block in the glorp", one_block);
  EXPECT_EQ(r.status, PlanStatus::kUnknownWord);
  EXPECT_THAT(r.detail, HasSubstr("glorp"));
  EXPECT_EQ(PlanFor("", one_block).status, PlanStatus::kInvalidInput);
  EXPECT_EQ(PlanFor("put the block", one_block).status, PlanStatus::kUnparsable);
  EXPECT_EQ(PlanFor("open the spam", CupboardScene({{"spam", "table"}})).status,
            PlanStatus::kUnparsable);
  EXPECT_FALSE(PlanFor("flibber", one_block).ok());
}

TEST(SymbolicPlannerTest, ImpossibleGoalsAreNoPlan) {
  const SceneFacts one_block = DrawerScene({{"block_a", "chest_top"}});
  PlanResult r = PlanFor("pick up the block", one_block);
  EXPECT_EQ(r.status, PlanStatus::kNoPlan);
  EXPECT_THAT(r.detail, HasSubstr("holding"));
  r = PlanFor("put the block on the table", one_block);  // no skill puts a block on the table
  EXPECT_EQ(r.status, PlanStatus::kNoPlan);
  SceneFacts held = one_block;
  held.held_object = "block_a";
  r = PlanFor("put the block in the top drawer", held);
  EXPECT_EQ(r.status, PlanStatus::kNoPlan);
  EXPECT_THAT(r.detail, HasSubstr("holds block_a"));
  // Two drawers open at once: the detail names the precondition that forbids it.
  r = PlanFor("open two drawers", one_block);
  EXPECT_EQ(r.status, PlanStatus::kNoPlan);
  EXPECT_THAT(r.detail, HasSubstr("drawer bottom open and drawer middle open at once"));
  EXPECT_THAT(r.detail, HasSubstr("open_drawer {o: bottom} cannot run"));
  EXPECT_THAT(r.detail, HasSubstr("every other drawer closed"));
  EXPECT_THAT(r.detail, HasSubstr("demonstrated with the other drawers closed"));
}

TEST(SymbolicPlannerTest, StepsMissingFromTheLibraryAreNamed) {
  InstructionLibrary without_close;
  for (const AtomicInstruction& e : Library().entries) {
    if (e.task != "close_drawer") without_close.entries.push_back(e);
  }
  const SceneFacts middle_open = DrawerScene({{"block_a", "chest_top"}}, {{"middle", 0.24}});
  const PlanResult r = PlanFor("put the block in the top drawer", middle_open, without_close);
  EXPECT_EQ(r.status, PlanStatus::kNoPlan);
  EXPECT_THAT(r.detail, HasSubstr("close_drawer {o: middle}"));
  EXPECT_THAT(r.detail, HasSubstr("not in the instruction library"));
  // Without the library entry the planner takes another way if there is one.
  const SceneFacts closed = DrawerScene({{"block_a", "chest_top"}});
  EXPECT_EQ(Tasks(PlanFor("put the block in the top drawer", closed, without_close)),
            (std::vector<std::string>{kOpenTop, Put("top")}));
}

TEST(SymbolicPlannerTest, PlansAreDeterministicAndCarryLibraryTexts) {
  const task::TaskSpec& spec = Registry().Get("put_two_in_different");
  const std::vector<SceneFacts> facts = InitialFacts(spec, 1);
  const int v = spec.VariationIndex("top_bottom");
  const PlanResult a = PlanFor(spec.Instructions(v)[0], facts[v]);
  const PlanResult b = PlanFor(spec.Instructions(v)[0], facts[v]);
  EXPECT_EQ(a.steps, b.steps);
  ASSERT_EQ(a.steps.size(), 5u);
  EXPECT_EQ(a.steps[0].instruction, "open the top drawer");
  EXPECT_EQ(a.steps[4].instruction, "put the block in the bottom drawer");
  EXPECT_EQ(a.steps[4].fields.at("object"), "block_b");
  SymbolicPlanner planner;
  EXPECT_EQ(planner.Name(), "symbolic");
}

TEST(SymbolicPlannerTest, PlanningIsFast) {
  // Reported, not asserted: the figures go into the report.
  auto measure = [](const std::string& label, const std::string& instruction,
                    const SceneFacts& facts) {
    SymbolicPlanner planner;
    PlannerObservation observation;
    observation.facts = facts;
    const int n = 200;
    PlanResult r;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) r = planner.Plan(instruction, observation, Library());
    const double us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
        n;
    std::cout << "[ perf ] " << label << ": " << us << " us per plan (" << PlanStatusName(r.status)
              << ", " << r.steps.size() << " steps, " << planner.last_states() << " states)\n";
  };
  const task::TaskSpec& spec = Registry().Get("take_two_out_of_different");
  measure("take_two_out_of_different", spec.Instructions(0)[0], InitialFacts(spec, 0)[0]);
  const task::TaskSpec& two = Registry().Get("put_two_in_different");
  measure("put_two_in_different (2 assignments)", two.Instructions(5)[0], InitialFacts(two, 0)[5]);
  // Unreachable: the whole state space is searched twice (library only, then all skills).
  const SceneFacts three = DrawerScene(
      {{"block_a", "chest_top"}, {"block_b", "drawer:top"}, {"jello", "drawer:middle"}});
  measure("unreachable goal, 3 objects", "put the block on the table", three);
}

// A drawer the instruction leaves to the planner is the one giving the shortest plan: an open
// drawer, a drawer already holding an object, one the rest of the instruction needs; ties go to
// the scene's order (bottom, middle, top).
TEST(SymbolicPlannerTest, DrawersLeftToThePlannerAreChosenByTheSearch) {
  const SceneFacts two = DrawerScene({{"block_a", "chest_top"}, {"block_b", "chest_top"}});
  EXPECT_EQ(Tasks(PlanFor("put the blocks in different drawers", two)),
            (std::vector<std::string>{kOpenBottom, Put("bottom"), kCloseBottom, kOpenMiddle,
                                      Put("middle", "block_b")}));
  // The rest of the instruction: the top drawer must end open, so it is the second one.
  EXPECT_EQ(
      Tasks(PlanFor("put the blocks in different drawers and leave the top drawer open", two)),
      (std::vector<std::string>{kOpenBottom, Put("bottom"), kCloseBottom, kOpenTop,
                                Put("top", "block_b")}));
  // The scene: an open drawer is used first, a drawer holding one block takes the other.
  const SceneFacts top_open =
      DrawerScene({{"block_a", "chest_top"}, {"block_b", "chest_top"}}, {{"top", 0.24}});
  EXPECT_EQ(
      Tasks(PlanFor("put the two blocks in separate drawers", top_open)),
      (std::vector<std::string>{Put("top"), kCloseTop, kOpenBottom, Put("bottom", "block_b")}));
  const SceneFacts a_in_middle =
      DrawerScene({{"block_a", "drawer:middle"}, {"block_b", "chest_top"}});
  EXPECT_EQ(Tasks(PlanFor("put both blocks in the same drawer", a_in_middle)),
            (std::vector<std::string>{kOpenMiddle, Put("middle", "block_b")}));
  EXPECT_EQ(Tasks(PlanFor("put the blocks in different drawers", a_in_middle)),
            (std::vector<std::string>{kOpenBottom, Put("bottom", "block_b")}));
  // A full drawer is not chosen: its capacity (3) is the skill's precondition.
  const SceneFacts middle_full = DrawerScene({{"block_a", "chest_top"},
                                              {"block_b", "chest_top"},
                                              {"block_c", "drawer:bottom"},
                                              {"block_d", "drawer:bottom"},
                                              {"block_e", "drawer:bottom"}});
  EXPECT_EQ(Tasks(PlanFor("put the red and the blue block in the same drawer", middle_full)),
            (std::vector<std::string>{kOpenMiddle, Put("middle"), Put("middle", "block_b")}));
}

TEST(SymbolicPlannerTest, RespectivelyRepetitionAndExclusionPlan) {
  const SceneFacts two = DrawerScene({{"block_a", "chest_top"}, {"block_b", "chest_top"}});
  EXPECT_EQ(Tasks(PlanFor(
                "put the red and the blue block in the top and bottom drawers respectively", two)),
            (std::vector<std::string>{kOpenTop, Put("top"), kCloseTop, kOpenBottom,
                                      Put("bottom", "block_b")}));
  const SceneFacts apart = DrawerScene({{"block_a", "drawer:middle"}, {"block_b", "drawer:top"}});
  EXPECT_EQ(Tasks(PlanFor("take the blocks out of the top and middle drawers respectively", apart)),
            (std::vector<std::string>{kOpenTop, Take("top", "block_b"), kCloseTop, kOpenMiddle,
                                      Take("middle")}));
  EXPECT_EQ(Tasks(PlanFor("open and close the top drawer twice", two)),
            (std::vector<std::string>{kOpenTop, kCloseTop, kOpenTop, kCloseTop}));
  EXPECT_EQ(Tasks(PlanFor("put every block but the red one in the bottom drawer", two)),
            (std::vector<std::string>{kOpenBottom, Put("bottom", "block_b")}));
  EXPECT_EQ(Tasks(PlanFor("take the spam out of the cupboard, not the sugar",
                          CupboardScene({{"spam", "cupboard"}, {"sugar", "cupboard"}}))),
            (std::vector<std::string>{"box_out_of_cupboard {g: spam, item: spam}"}));
  const PlanResult mismatch =
      PlanFor("take the blocks out of the middle, top and bottom drawers respectively", apart);
  EXPECT_EQ(mismatch.status, PlanStatus::kUnparsable);
  EXPECT_TRUE(mismatch.steps.empty());
}

}  // namespace
}  // namespace decobench::deco
