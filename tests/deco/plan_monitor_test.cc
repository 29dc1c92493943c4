// The plan monitor of closed-loop DeCo: the skill model's prediction of each step's outcome,
// compared with perceived facts.
#include <decobench/deco/plan_monitor.h>
#include <decobench/deco/symbolic_planner.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../support/shipped.h"

namespace decobench::deco {
namespace {

using ::testing::HasSubstr;

SceneFacts DrawerScene() {
  SceneFacts facts;
  facts.drawer_opening = {{"bottom", 0.0}, {"middle", 0.0}, {"top", 0.0}};
  facts.object_place = {{"block_a", "chest_top"}};
  return facts;
}

std::vector<PlannedStep> PlanFor(const std::string& instruction, const SceneFacts& facts) {
  SymbolicPlanner planner;
  PlannerObservation observation;
  observation.facts = facts;
  const PlanResult plan = planner.Plan(instruction, observation, test::ShippedLibrary());
  EXPECT_TRUE(plan.ok()) << plan.detail;
  return plan.steps;
}

TEST(PlanMonitorTest, PredictsEveryStepAndAcceptsTheFactsItPredicted) {
  const SceneFacts start = DrawerScene();
  const auto steps = PlanFor("put the block in the bottom drawer and close it", start);
  ASSERT_EQ(steps.size(), 3u);
  const PlanMonitor monitor(start, steps, test::ShippedLibrary());
  EXPECT_EQ(monitor.predicted_steps(), 3);
  SceneFacts after_open = start;
  after_open.drawer_opening["bottom"] = 0.2;
  EXPECT_EQ(monitor.Mismatch(0, after_open), "");
  SceneFacts after_put = after_open;
  after_put.object_place["block_a"] = "drawer:bottom";
  EXPECT_EQ(monitor.Mismatch(1, after_put), "");
  SceneFacts after_close = after_put;
  after_close.drawer_opening["bottom"] = 0.0;
  EXPECT_EQ(monitor.Mismatch(2, after_close), "");
  EXPECT_EQ(monitor.Mismatch(3, start), "");  // beyond the plan: nothing to check
}

TEST(PlanMonitorTest, NamesEveryFactThatDiffers) {
  const SceneFacts start = DrawerScene();
  const auto steps = PlanFor("put the block in the bottom drawer and close it", start);
  const PlanMonitor monitor(start, steps, test::ShippedLibrary());
  SceneFacts seen = start;  // the drawer did not open, the block is held, another drawer is open
  seen.drawer_opening["top"] = 0.2;
  seen.held_object = "block_a";
  const std::string mismatch = monitor.Mismatch(0, seen);
  EXPECT_THAT(mismatch, HasSubstr("drawer bottom: expected open, perceived closed"));
  EXPECT_THAT(mismatch, HasSubstr("drawer top: expected closed, perceived open"));
  EXPECT_THAT(mismatch, HasSubstr("gripper: expected to hold nothing, holds block_a"));
  SceneFacts lost = start;
  lost.drawer_opening["bottom"] = 0.2;
  lost.object_place.erase("block_a");
  EXPECT_THAT(monitor.Mismatch(0, lost),
              HasSubstr("block_a: expected chest_top, perceived not perceived"));
}

TEST(PlanMonitorTest, AStepTheSkillModelDoesNotKnowEndsThePrediction) {
  const SceneFacts start = DrawerScene();
  std::vector<PlannedStep> steps = PlanFor("open the bottom drawer and close it", start);
  ASSERT_EQ(steps.size(), 2u);
  steps.insert(steps.begin() + 1, PlannedStep{"juggle", {}, "juggle the block"});
  const PlanMonitor monitor(start, steps, test::ShippedLibrary());
  EXPECT_EQ(monitor.predicted_steps(), 1);
  EXPECT_EQ(monitor.Mismatch(2, start), "");
}

}  // namespace
}  // namespace decobench::deco
