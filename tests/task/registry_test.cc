// The shipped task files (tasks/**/*.yaml): they load, ids are unique and match their files,
// chains resolve, instructions follow the benchmark's wording, and every task binds against its
// scene. The tests loop over the registry, so a new task file is tested the day it is added.
#include <decobench/config.h>
#include <decobench/task/task_spec.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

#include "../support/shipped.h"

namespace decobench::task {
namespace {

namespace fs = std::filesystem;

const TaskRegistry& Registry() { return test::ShippedRegistry(); }

sim::ModelPtr SceneOf(const TaskSpec& spec) {
  static std::map<std::string, sim::ModelPtr> cache;
  auto& model = cache[spec.scene];
  if (!model) model = LoadSceneModel(spec, kAssetDir);
  return model;
}

TEST(ShippedTasksTest, LoadsEveryFile) {
  size_t files = 0;
  for (const auto& entry : fs::recursive_directory_iterator(kTaskDir)) {
    if (entry.path().extension() == ".yaml") ++files;
  }
  EXPECT_EQ(Registry().tasks().size(), files);
  const std::set<std::string> expected = {
      "open_drawer", "close_drawer", "put_in_opened_drawer", "take_out_of_opened_drawer",
      "box_out_of_opened_drawer", "put_item_in_drawer", "take_item_out_of_drawer",
      "put_in_without_close", "put_in_and_close", "take_out_without_close",
      "take_out_and_close", "put_two_in_same", "take_two_out_of_same", "put_two_in_different",
      "take_two_out_of_different"};
  for (const std::string& id : expected) EXPECT_NE(Registry().Find(id), nullptr) << id;
  EXPECT_THROW(Registry().Get("open_drawr"), TaskSpecError);
}

TEST(ShippedTasksTest, IdsAreUniqueAndMatchFileAndKindFolder) {
  std::set<std::string> ids;
  for (const TaskSpec& spec : Registry().tasks()) {
    EXPECT_TRUE(ids.insert(spec.id).second) << "duplicate id " << spec.id;
    EXPECT_EQ(spec.file.stem().string(), spec.id);
    // tasks/<kind>/ for the main benchmark, tasks/<suite>/ for a suite's tasks.
    const std::string folder = spec.suite.empty() ? TaskKindName(spec.kind) : spec.suite;
    EXPECT_EQ(spec.file.parent_path().filename().string(), folder) << spec.id;
  }
}

TEST(ShippedTasksTest, SelectExpandsIdsKindsAllAndSuitesOnceEach) {
  const TaskRegistry& registry = Registry();
  std::vector<std::string> main, long_horizon, suite;
  for (const TaskSpec& spec : registry.tasks()) {
    (spec.suite.empty() ? main : suite).push_back(spec.id);
    if (spec.suite.empty() && spec.kind == TaskKind::kLongHorizon) long_horizon.push_back(spec.id);
  }
  ASSERT_FALSE(suite.empty());
  EXPECT_EQ(registry.Select({"all"}), main);  // the main benchmark: no suite's task
  EXPECT_EQ(registry.Select({"long_horizon"}), long_horizon);
  EXPECT_EQ(registry.Select({"robustness"}), suite);
  EXPECT_EQ(registry.Select({suite.front()}), (std::vector<std::string>{suite.front()}));
  // In the order given, each task once.
  EXPECT_EQ(registry.Select({"close_drawer", "open_drawer", "close_drawer"}),
            (std::vector<std::string>{"close_drawer", "open_drawer"}));
  const std::vector<std::string> atomic = registry.Select({"open_drawer", "atomic"});
  EXPECT_EQ(atomic.front(), "open_drawer");
  EXPECT_EQ(std::count(atomic.begin(), atomic.end(), "open_drawer"), 1);
  try {
    registry.Select({"open_drawr"}, "--task");
    FAIL() << "an unknown name was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), testing::HasSubstr("--task: 'open_drawr' is neither a task id (did you "
                                             "mean 'open_drawer'?)"));
    EXPECT_THAT(e.what(), testing::HasSubstr("(robustness)"));
  }
}

TEST(ShippedTasksTest, TheRobustnessSuitePerturbsPaperTasksAndIsNotAPaperTask) {
  int suite = 0;
  for (const TaskSpec& spec : Registry().tasks()) {
    if (spec.suite != "robustness") {
      EXPECT_TRUE(spec.detail->perturbations.empty()) << spec.id << ": perturbed but in no suite";
      continue;
    }
    ++suite;
    SCOPED_TRACE(spec.id);
    EXPECT_FALSE(spec.paper_task);
    EXPECT_EQ(spec.kind, TaskKind::kLongHorizon);
    EXPECT_FALSE(spec.detail->perturbations.empty());
    // Every variant is one of the paper's long-horizon tasks (its chain and success) plus events.
    const TaskSpec* base = nullptr;
    for (const TaskSpec& other : Registry().tasks()) {
      if (other.paper_task && other.kind == TaskKind::kLongHorizon &&
          spec.id.rfind(other.id + "_", 0) == 0) {
        base = &other;
      }
    }
    ASSERT_NE(base, nullptr) << "names no paper task it perturbs";
    EXPECT_EQ(spec.num_variations(), base->num_variations());
    for (int v = 0; v < spec.num_variations(); ++v) {
      EXPECT_EQ(spec.Chain(v), base->Chain(v));
      EXPECT_EQ(spec.Instructions(v), base->Instructions(v));
    }
    BoundTask bound(spec, SceneOf(spec));
    for (int v = 0; v < spec.num_variations(); ++v) {
      for (const BoundPerturbation& p : bound.Perturbations(v)) {
        EXPECT_FALSE(p.description.empty());
        if (p.trigger == PerturbationSpec::Trigger::kAfterSkill) {
          // It fires during the plan: before the chain's last step has completed, or right
          // after it (a scene changed once the robot is done).
          EXPECT_LE(p.after_skill, static_cast<int>(base->chain.size()));
        }
      }
    }
  }
  EXPECT_GE(suite, 8);
}

TEST(ShippedTasksTest, VariationCountsFollowTheBenchmark) {
  // The facts sheet's task set (§1); tasks of our own (new compositions) are not listed.
  const std::map<std::string, int> benchmark = {
      {"open_drawer", 3}, {"close_drawer", 3}, {"put_in_opened_drawer", 3},
      {"take_out_of_opened_drawer", 3}, {"box_out_of_opened_drawer", 3}, {"box_in_cupboard", 3},
      {"box_out_of_cupboard", 3}, {"broom_out_of_cupboard", 1}, {"sweep_to_dustpan", 1},
      {"rubbish_in_dustpan", 1}, {"put_in_without_close", 3}, {"put_in_and_close", 3},
      {"take_out_without_close", 3}, {"take_out_and_close", 3}, {"put_two_in_same", 3},
      {"take_two_out_of_same", 3}, {"put_two_in_different", 6}, {"take_two_out_of_different", 6},
      {"box_exchange", 1}, {"transfer_box", 3}, {"sweep_and_drop", 1}, {"retrieve_and_sweep", 1}};
  int paper_long_horizon = 0, paper_long_horizon_variations = 0;
  for (const TaskSpec& spec : Registry().tasks()) {
    auto it = benchmark.find(spec.id);
    if (it != benchmark.end()) EXPECT_EQ(spec.num_variations(), it->second) << spec.id;
    if (spec.domain == "drawer" && spec.num_variations() == 3) {
      // Drawer variations are always ordered bottom, middle, top.
      EXPECT_EQ(spec.variations[0].name, "bottom") << spec.id;
      EXPECT_EQ(spec.variations[2].name, "top") << spec.id;
    }
    if (spec.kind == TaskKind::kLongHorizon && it != benchmark.end()) {
      ++paper_long_horizon;
      paper_long_horizon_variations += spec.num_variations();
    }
    // Tasks of our own say so, for the tables' average over the paper's tasks.
    if (spec.kind != TaskKind::kSource) {
      EXPECT_EQ(spec.paper_task, it != benchmark.end()) << spec.id << ": paper_task";
    }
  }
  if (paper_long_horizon == 12) EXPECT_EQ(paper_long_horizon_variations, 36);
}

TEST(ShippedTasksTest, FirstInstructionIsTheBenchmarksWording) {
  const std::map<std::string, std::string> wording = {
      {"open_drawer", "open the bottom drawer"},
      {"close_drawer", "close the bottom drawer"},
      {"put_in_opened_drawer", "put the block in the bottom drawer"},
      {"take_out_of_opened_drawer",
       "take the block out of the bottom drawer and place the block on the drawer's surface"},
      {"box_out_of_opened_drawer",
       "take the strawberry jello out of the bottom drawer and place the strawberry jello on "
       "the drawer's surface"},
      {"put_in_and_close", "put the block in the bottom drawer and close it"},
      {"put_two_in_same", "put two blocks in the bottom drawer"},
      {"put_two_in_different",
       "put one block in the bottom drawer and put the other block in the middle drawer"},
      {"take_two_out_of_same",
       "take two blocks out of the bottom drawer and place them on the drawer's surface"},
      {"take_out_and_close",
       "take the block out of the bottom drawer, place the block on the drawer's surface, and "
       "then close the bottom drawer"},
      {"sweep_to_dustpan", "sweep dirt to dustpan"},
      {"rubbish_in_dustpan", "drop the rubbish into the dustpan"},
      {"sweep_and_drop", "clean all the dirt and rubbish into the dustpan"},
  };
  for (const auto& [id, text] : wording) {
    EXPECT_EQ(Registry().Get(id).Instructions(0).front(), text) << id;
  }
}

TEST(ShippedTasksTest, EveryTaskHasParaphrasesAndAtomicTasksHaveHalves) {
  for (const TaskSpec& spec : Registry().tasks()) {
    EXPECT_GE(spec.instructions.size(), 3u) << spec.id;
    for (int v = 0; v < spec.num_variations(); ++v) {
      for (const std::string& text : spec.Instructions(v)) {
        EXPECT_EQ(text.find('{'), std::string::npos) << spec.id << ": " << text;
      }
    }
    if (spec.kind == TaskKind::kAtomic) {
      EXPECT_EQ(spec.half_instructions.size(), 2u) << spec.id;
      EXPECT_FALSE(spec.skill.empty());
      EXPECT_TRUE(spec.chain.empty());
    } else {
      EXPECT_TRUE(spec.skill.empty());
      EXPECT_FALSE(spec.chain.empty()) << spec.id;
    }
  }
}

TEST(ShippedTasksTest, EveryChainStepResolvesToAnAtomicVariationWithBoundFields) {
  for (const TaskSpec& spec : Registry().tasks()) {
    if (spec.kind == TaskKind::kAtomic) {
      EXPECT_TRUE(Registry().Steps(spec, 0).empty());
      continue;
    }
    sim::ModelPtr model = SceneOf(spec);
    for (int v = 0; v < spec.num_variations(); ++v) {
      SCOPED_TRACE(spec.id + "/" + spec.variations[v].name);
      std::vector<AtomicStep> steps = Registry().Steps(spec, v);
      ASSERT_EQ(steps.size(), spec.chain.size());
      for (const AtomicStep& step : steps) {
        const TaskSpec& atomic = Registry().Get(step.task);
        EXPECT_EQ(atomic.kind, TaskKind::kAtomic);
        ASSERT_GE(step.variation, 0);
        for (const auto& [key, value] : atomic.variations[step.variation].fields) {
          EXPECT_EQ(step.fields.at(key), value);
        }
        // Every template of the atomic task is bound by the step's fields.
        EXPECT_NO_THROW(atomic.InstructionsFor(step.fields));
        EXPECT_NO_THROW(atomic.HalfInstructionsFor(step.fields));
        // The step's own success (a subtask signal) binds in the long-horizon task's scene,
        // which for cross-domain tasks is not the atomic task's own scene.
        EXPECT_NO_THROW(BindSuccessIn(atomic, *model, step.fields));
      }
    }
  }
}

TEST(ShippedTasksTest, ChainsNameTheirObjects) {
  const TaskSpec& spec = Registry().Get("put_two_in_different");
  std::vector<AtomicStep> steps = Registry().Steps(spec, spec.VariationIndex("bottom_top"));
  ASSERT_EQ(steps.size(), 5u);
  EXPECT_EQ(steps[0].task, "open_drawer");
  EXPECT_EQ(steps[0].fields, (Fields{{"o", "bottom"}}));
  EXPECT_EQ(steps[1].task, "put_in_opened_drawer");
  EXPECT_EQ(steps[1].fields, (Fields{{"o", "bottom"}, {"object", "block_a"}}));
  EXPECT_EQ(steps[2].task, "close_drawer");
  EXPECT_EQ(steps[3].fields, (Fields{{"o", "top"}}));
  EXPECT_EQ(steps[4].fields, (Fields{{"o", "top"}, {"object", "block_b"}}));
  EXPECT_EQ(steps[4].variation, Registry().Get("put_in_opened_drawer").VariationIndex("top"));
  // Defaults apply when a step does not override a param.
  EXPECT_EQ(Registry().Get("put_in_opened_drawer").FieldsOf(0).at("object"), "block_a");
}

TEST(ShippedTasksTest, EveryTaskBindsAgainstItsScene) {
  for (const TaskSpec& spec : Registry().tasks()) {
    SCOPED_TRACE(spec.id);
    sim::ModelPtr model = SceneOf(spec);
    BoundTask bound(spec, model);
    for (int v = 0; v < spec.num_variations(); ++v) {
      EXPECT_FALSE(bound.Success(v).empty());
    }
  }
}

}  // namespace
}  // namespace decobench::task
