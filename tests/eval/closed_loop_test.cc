// Closed-loop DeCo against perturbed episodes (tasks/robustness): open-loop DeCo runs its first
// plan to the end and fails; closed-loop DeCo perceives the change after the skill, re-plans and
// succeeds. The records log what was perturbed and why DeCo re-planned.
#include <decobench/config.h>
#include <decobench/deco/symbolic_planner.h>
#include <decobench/demo/generator.h>
#include <decobench/eval/episode_runner.h>
#include <decobench/eval/evaluator.h>
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "../support/shipped.h"

namespace decobench::eval {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

const task::TaskRegistry& Registry() { return test::ShippedRegistry(); }

EpisodeRecord RunOracle(const task::TaskRegistry& registry, const std::string& task,
                        bool closed_loop, int episode = 0) {
  deco::SymbolicPlanner planner;
  RunnerOptions options;
  options.deco = true;
  options.closed_loop = closed_loop;
  options.max_replans = closed_loop ? 3 : 0;
  const task::TaskSpec& spec = registry.Get(task);
  const deco::InstructionLibrary library = deco::LibraryFromRegistry(registry);
  EpisodeRunner runner(registry, spec, library, MakePolicyFactory("oracle", registry, library),
                       &planner, options);
  const demo::EpisodePlan plan = demo::PlanEpisode(spec, episode, 1000);
  return runner.Run(plan.variation, plan.init_seed,
                    spec.Instructions(plan.variation).at(plan.instruction_index));
}

TEST(ClosedLoopTest, ADrawerPushedShutIsReopenedOnlyClosedLoop) {
  const EpisodeRecord open = RunOracle(Registry(), "put_in_and_close_pushed_shut", false);
  EXPECT_FALSE(open.success);
  EXPECT_FALSE(open.closed_loop);
  EXPECT_EQ(open.replans, 0);
  ASSERT_EQ(open.perturbations.size(), 1u);
  EXPECT_EQ(open.perturbations[0].skills_completed, 1);
  EXPECT_EQ(open.perturbations[0].error, "");
  EXPECT_THAT(open.perturbations[0].description, HasSubstr("after skill 1: set drawer_"));

  const EpisodeRecord closed = RunOracle(Registry(), "put_in_and_close_pushed_shut", true);
  EXPECT_TRUE(closed.success) << closed.failure_reason;
  EXPECT_TRUE(closed.closed_loop);
  EXPECT_EQ(closed.replans, 1);
  ASSERT_EQ(closed.replan_reasons.size(), 1u);
  EXPECT_THAT(closed.replan_reasons[0], HasSubstr("after skill 0 (open_drawer)"));
  EXPECT_THAT(closed.replan_reasons[0], HasSubstr("expected open, perceived closed"));
  // open, (pushed shut) open again, put, close.
  ASSERT_EQ(closed.skills.size(), 4u);
  EXPECT_EQ(closed.skills[0].task, "open_drawer");
  EXPECT_EQ(closed.skills[1].task, "open_drawer");
  EXPECT_EQ(closed.skills[3].task, "close_drawer");
}

TEST(ClosedLoopTest, AnObjectPutBackIsTakenAgain) {
  const EpisodeRecord closed = RunOracle(Registry(), "take_out_and_close_block_returned", true);
  EXPECT_TRUE(closed.success) << closed.failure_reason;
  ASSERT_EQ(closed.replan_reasons.size(), 1u);
  EXPECT_THAT(closed.replan_reasons[0],
              HasSubstr("block_a: expected chest_top, perceived drawer:"));
  EXPECT_FALSE(RunOracle(Registry(), "take_out_and_close_block_returned", false).success);
}

TEST(ClosedLoopTest, WithoutPerturbationsClosedLoopChangesNothing) {
  const EpisodeRecord open = RunOracle(Registry(), "put_in_and_close", false);
  const EpisodeRecord closed = RunOracle(Registry(), "put_in_and_close", true);
  EXPECT_TRUE(open.success) << open.failure_reason;
  EXPECT_TRUE(closed.success) << closed.failure_reason;
  EXPECT_EQ(closed.replans, 0) << closed.replan_reasons.front();
  EXPECT_EQ(closed.plan, open.plan);
  EXPECT_EQ(closed.skills.size(), open.skills.size());
  EXPECT_TRUE(open.perturbations.empty());
}

// A task file of the test's own: the shipped put_in_and_close with `perturbations` appended.
fs::path PerturbedTask(const std::string& id, const std::string& perturbations) {
  std::ifstream in(fs::path(kTaskDir) / "long_horizon" / "put_in_and_close.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("id: put_in_and_close"), 20, "id: " + id);
  text.replace(text.find("kind: long_horizon"), 18,
               "kind: long_horizon\nsuite: test_suite\npaper_task: false");
  const fs::path dir = fs::path(testing::TempDir()) / "closed_loop_test" / "test_suite";
  fs::create_directories(dir);
  const fs::path file = dir / (id + ".yaml");
  std::ofstream(file) << text << "perturbations:\n" << perturbations;
  return file;
}

TEST(ClosedLoopTest, ATimedPerturbationFiresOnceAtTheFirstKeyframeAfterItsTime) {
  // 1 s into the episode someone holds the closed top drawer shut (nothing changes): the event
  // fires once, during the first skill, and closed-loop DeCo sees no reason to re-plan.
  const fs::path file = PerturbedTask(
      "timed_test", "  - at_time: 1.0\n    set_joint: {joint: drawer_top_joint, value: 0.0}\n");
  const task::TaskRegistry registry = task::TaskRegistry::Load({fs::path(kTaskDir), file});
  const EpisodeRecord r = RunOracle(registry, "timed_test", true);
  ASSERT_EQ(r.perturbations.size(), 1u);
  EXPECT_GE(r.perturbations[0].sim_seconds, 1.0);
  EXPECT_LT(r.perturbations[0].sim_seconds, 4.0);  // within the first skill's keyframes
  EXPECT_EQ(r.perturbations[0].skills_completed, 0);
  EXPECT_EQ(r.perturbations[0].error, "");
  EXPECT_TRUE(r.success) << r.failure_reason;
  EXPECT_EQ(r.replans, 0);
}

TEST(ClosedLoopTest, AnUnknownPerturbationJointFailsWhenTheRegistryLoads) {
  const fs::path file =
      PerturbedTask("bad_joint_test",
                    "  - after_skill: 1\n    set_joint: {joint: drawer_side_joint, value: 0}\n");
  try {
    task::TaskRegistry::Load({fs::path(kTaskDir), file});
    FAIL() << "loaded";
  } catch (const task::TaskSpecError& e) {
    EXPECT_EQ(e.field(), "perturbations[0].set_joint.joint");
    EXPECT_THAT(e.what(), HasSubstr("bad_joint_test.yaml"));
    EXPECT_THAT(e.what(), HasSubstr("unknown joint 'drawer_side_joint'"));
  }
}

TEST(ClosedLoopTest, TheRobustnessSuiteIsSelectedByNameAndKindsLeaveItOut) {
  const std::vector<std::string> suite = Registry().Select({"robustness"});
  EXPECT_GE(suite.size(), 8u);
  for (const std::string& id : suite) EXPECT_EQ(Registry().Get(id).suite, "robustness");
  for (const std::string& id : Registry().Select({"long_horizon"})) {
    EXPECT_EQ(Registry().Get(id).suite, "") << id;
  }
  try {
    Registry().Select({"robustnes"});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("(robustness)"));
  }
}

}  // namespace
}  // namespace decobench::eval
