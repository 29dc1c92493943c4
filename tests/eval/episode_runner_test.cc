// The scheduler's options around the oracle: pictures of an episode, the monitor's fallback to
// the decomposition library's goal pose, and re-planning after a failed skill.
#include <decobench/config.h>
#include <decobench/deco/symbolic_planner.h>
#include <decobench/eval/episode_runner.h>
#include <decobench/eval/evaluator.h>
#include <decobench/render/png_io.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "../support/shipped.h"

#include <algorithm>
#include <memory>
#include <stdexcept>

namespace decobench::eval {
namespace {

const task::TaskRegistry& Registry() { return test::ShippedRegistry(); }

const deco::InstructionLibrary& Library() { return test::ShippedLibrary(); }

// The oracle without its goal-pose predictions, optionally failing the first `failures` Act()
// calls of every episode (a policy that is wrong once).
class Wrapped : public policy::Policy {
 public:
  Wrapped(std::unique_ptr<policy::Policy> inner, int failures, bool throws = false)
      : inner_(std::move(inner)), failures_(failures), throws_(throws) {}
  void ResetEpisode() override {
    inner_->ResetEpisode();
    failed_ = 0;
  }
  void ResetSkill(const std::string& instruction) override { inner_->ResetSkill(instruction); }
  policy::PolicyReply Act(const policy::Observation& observation) override {
    if (failed_ < failures_) {
      ++failed_;
      if (throws_) throw std::runtime_error("index out of range");
      return {policy::PolicyStatus::kError, {}, "wrong once"};
    }
    policy::PolicyReply reply = inner_->Act(observation);
    reply.action.goal_pose.reset();
    return reply;
  }
  std::string Name() const override { return "wrapped oracle"; }

 private:
  std::unique_ptr<policy::Policy> inner_;
  int failures_, failed_ = 0;
  bool throws_;
};

PolicyFactory WrappedOracle(int failures, bool throws = false) {
  const PolicyFactory oracle = MakePolicyFactory("oracle", Registry(), Library());
  return [oracle, failures, throws](const sim::Simulation& sim) {
    return std::make_unique<Wrapped>(oracle(sim), failures, throws);
  };
}

// A library whose only entry puts open_drawer's goal `offset` from the drawer handle, with
// spread `std` (metres per axis; with a spread, also a wide spread of orientations).
std::shared_ptr<const decompose::InstructionLibraryFile> OpenDrawerGoal(double offset, double std) {
  auto library = std::make_shared<decompose::InstructionLibraryFile>();
  decompose::LibraryEntry& e = library->tasks["open_drawer"];
  e.id = e.atomic_task = "open_drawer";
  e.goal_in_frame.count = 10;
  e.goal_in_frame.position_mean = Eigen::Vector3d(offset, 0, 0);
  e.goal_in_frame.position_std = Eigen::Vector3d::Constant(std);
  e.goal_in_frame.orientation_std_deg = std > 0 ? 100.0 : 0.0;
  return library;
}

EpisodeRecord RunOpenDrawer(RunnerOptions options, const PolicyFactory& factory,
                            const std::filesystem::path& frames = {}) {
  deco::SymbolicPlanner planner;
  options.deco = true;
  const task::TaskSpec& spec = Registry().Get("open_drawer");
  EpisodeRunner runner(Registry(), spec, Library(), factory, &planner, options);
  runner.SetFramesDirectory(frames);
  return runner.Run(/*variation=*/0, /*init_seed=*/7, spec.Instructions(0).front());
}

TEST(EpisodeRunnerTest, FramesOfAnEpisodeAreSavedWithAContactSheet) {
  const auto dir = std::filesystem::path(testing::TempDir()) / "runner_frames";
  std::filesystem::remove_all(dir);
  const EpisodeRecord r = RunOpenDrawer({}, MakePolicyFactory("oracle", Registry(), Library()), dir);
  ASSERT_TRUE(r.success) << r.failure_reason;
  // The planner's view, one per keyframe, and the final state.
  for (int i = 0; i < r.keyframes + 2; ++i) {
    EXPECT_TRUE(std::filesystem::exists(dir / fmt::format("frame_{:03d}.png", i))) << i;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / fmt::format("frame_{:03d}.png", r.keyframes + 2)));
  const render::Image sheet = render::ReadPng(dir / "sheet.png");
  EXPECT_EQ(sheet.width, 128 * std::min(8, r.keyframes + 2));
  EXPECT_EQ(sheet.height % 128, 0);
}

TEST(EpisodeRunnerTest, WithoutAPredictedGoalTheMonitorUsesTheLibraryGoal) {
  RunnerOptions far;
  far.skill_keyframe_budget = 12;
  far.goal_library = OpenDrawerGoal(/*offset=*/1.0, /*std=*/0.0);  // a metre off the handle
  const EpisodeRecord unreachable = RunOpenDrawer(far, WrappedOracle(0));
  ASSERT_EQ(unreachable.skills.size(), 1u);
  EXPECT_EQ(unreachable.skills[0].goal_source, "library");
  EXPECT_EQ(unreachable.skills[0].status, "budget_exhausted") << unreachable.skills[0].reason;
  EXPECT_NE(unreachable.skills[0].reason.find("from the goal pose"), std::string::npos);

  RunnerOptions spread = far;
  spread.goal_library = OpenDrawerGoal(1.0, /*std=*/1.0);  // tolerance widened to 2·|std|
  const EpisodeRecord reached = RunOpenDrawer(spread, WrappedOracle(0));
  ASSERT_EQ(reached.skills.size(), 1u);
  EXPECT_EQ(reached.skills[0].goal_source, "library");
  EXPECT_EQ(reached.skills[0].status, "completed") << reached.skills[0].reason;
  EXPECT_TRUE(reached.success) << reached.failure_reason;

  const EpisodeRecord none = RunOpenDrawer({}, WrappedOracle(0));
  EXPECT_EQ(none.skills.at(0).goal_source, "") << "no prediction, no library: the cycle decides";
  EXPECT_TRUE(none.success) << none.failure_reason;
}

TEST(EpisodeRunnerTest, ReplanningRecoversFromAFailedSkillOnlyWhenAsked) {
  const EpisodeRecord off = RunOpenDrawer({}, WrappedOracle(1));
  EXPECT_FALSE(off.success);
  EXPECT_EQ(off.replans, 0);
  EXPECT_NE(off.failure_reason.find("wrong once"), std::string::npos) << off.failure_reason;

  RunnerOptions replan;
  replan.max_replans = 1;
  const EpisodeRecord on = RunOpenDrawer(replan, WrappedOracle(1));
  EXPECT_TRUE(on.success) << on.failure_reason;
  EXPECT_EQ(on.replans, 1);
  ASSERT_EQ(on.skills.size(), 2u) << "the failed attempt and the re-planned one";
  EXPECT_EQ(on.skills[0].status, "policy_error");
  EXPECT_EQ(on.skills[1].status, "completed");
}

TEST(EpisodeRunnerTest, APolicyThatThrowsFailsOnlyItsEpisode) {
  const EpisodeRecord r = RunOpenDrawer({}, WrappedOracle(1, /*throws=*/true));
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.failure_reason.find("policy_error: error: the policy threw: index out of range"),
            std::string::npos)
      << r.failure_reason;
}

}  // namespace
}  // namespace decobench::eval

namespace decobench::eval {
namespace {

// Toggles the gripper where the hand is, predicting that pose as the goal; remembers the
// instructions it was given.
class GripperToggler : public policy::Policy {
 public:
  explicit GripperToggler(std::vector<std::string>* instructions) : instructions_(instructions) {}
  void ResetSkill(const std::string& instruction) override { instructions_->push_back(instruction); }
  policy::PolicyReply Act(const policy::Observation& observation) override {
    policy::PolicyReply reply;
    reply.action.tcp_pose = observation.tcp_pose;
    reply.action.gripper_open = !observation.gripper_open;
    reply.action.goal_pose = observation.tcp_pose;
    return reply;
  }
  std::string Name() const override { return "toggler"; }
  bool UsesImages() const override { return false; }

 private:
  std::vector<std::string>* instructions_;
};

TEST(EpisodeRunnerTest, HalfInteractionsRunEachStepAsItsTwoHalves) {
  std::vector<std::string> seen;
  const PolicyFactory toggler = [&seen](const sim::Simulation&) {
    return std::make_unique<GripperToggler>(&seen);
  };
  const std::vector<std::string> halves =
      Registry().Get("open_drawer").HalfInstructionsFor(Registry().Get("open_drawer").FieldsOf(0));
  ASSERT_EQ(halves.size(), 2u);

  // Full interactions: one skill, complete after closing and opening (two keyframes).
  const EpisodeRecord full = RunOpenDrawer({}, toggler);
  ASSERT_EQ(full.skills.size(), 1u) << full.failure_reason;
  EXPECT_EQ(full.skills[0].status, "completed") << full.skills[0].reason;
  EXPECT_EQ(full.skills[0].keyframes, 2);

  // Half interactions: the step's two halves, each complete after one gripper change.
  seen.clear();
  RunnerOptions options;
  options.half_interactions = true;
  const EpisodeRecord half = RunOpenDrawer(options, toggler);
  EXPECT_EQ(half.plan, halves);
  EXPECT_EQ(seen, halves);
  ASSERT_EQ(half.skills.size(), 2u) << half.failure_reason;
  EXPECT_EQ(half.skills[0].task, "open_drawer_half1");
  EXPECT_EQ(half.skills[1].task, "open_drawer_half2");
  for (const SkillOutcome& s : half.skills) {
    EXPECT_EQ(s.status, "completed") << s.reason;
    EXPECT_EQ(s.keyframes, 1);
  }
}

}  // namespace
}  // namespace decobench::eval
