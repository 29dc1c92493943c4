// `decobench plan`: prints the perceived facts of a task's initial state and the plan; with
// --facts ground-truth also the simulator's facts; a planning failure exits non-zero naming it;
// bad options are refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli_run.h"

namespace decobench::cli {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

TEST(PlanCommandTest, PrintsPerceivedFactsAndThePlan) {
  const test::CliRun run = test::Decobench(
      "plan --task take_out_and_close --variation 2 --seed 1000 "
      "\"take the block out of the top drawer and put it on top of the chest\"");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("perceived facts:"));
  EXPECT_THAT(run.output, HasSubstr("block_a: drawer:top (presupposed)"));
  EXPECT_THAT(run.output, HasSubstr("drawer top: "));
  EXPECT_THAT(run.output, HasSubstr("plan (symbolic, from perceived facts): ok"));
  EXPECT_THAT(run.output, HasSubstr("[open_drawer o=top]"));
  EXPECT_THAT(run.output, Not(HasSubstr("ground-truth facts")));
}

TEST(PlanCommandTest, GroundTruthAlsoPrintsTheSimulatorsFactsAndTheirAgreement) {
  const test::CliRun run = test::Decobench(
      "plan --task put_in_and_close --variation 0 --seed 1001 --facts ground-truth "
      "\"put the block in the bottom drawer and close it\"");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("ground-truth facts (privileged):"));
  EXPECT_THAT(run.output, HasSubstr("agreement: "));
  EXPECT_THAT(run.output, HasSubstr("block_a: chest_top (seen)"));
  EXPECT_THAT(run.output, HasSubstr("[close_drawer o=bottom]"));
}

TEST(PlanCommandTest, PlanningFailureExitsNonZeroWithItsType) {
  const test::CliRun run = test::Decobench(
      "plan --task put_in_and_close --variation 0 --seed 1000 \"put the spam in the cupboard\"");
  EXPECT_NE(run.exit_code, 0) << run.output;
  EXPECT_THAT(run.output, HasSubstr("plan failed: unknown_object"));
}

TEST(PlanCommandTest, BadOptionsAreRefused) {
  EXPECT_NE(test::Decobench("plan --task put_in_and_close \"x\" --facts oracle").exit_code, 0);
  const test::CliRun bad = test::Decobench("plan --task no_such_task \"open the top drawer\"");
  EXPECT_NE(bad.exit_code, 0);
  EXPECT_THAT(bad.output, HasSubstr("no_such_task"));
  const test::CliRun variation =
      test::Decobench("plan --task put_in_and_close --variation 9 \"open the top drawer\"");
  EXPECT_NE(variation.exit_code, 0);
  EXPECT_THAT(variation.output, HasSubstr("--variation 9"));
}

}  // namespace
}  // namespace decobench::cli
