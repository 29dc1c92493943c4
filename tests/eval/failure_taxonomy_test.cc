// The failure taxonomy over every failure reason the episode runner can write: the runner's
// formats (src/eval/episode_runner.cc) filled with every status name of the policy, executor and
// planner and with the skill monitor's own "pending" texts.
#include <decobench/deco/planner.h>
#include <decobench/eval/failure_taxonomy.h>
#include <decobench/eval/skill_monitor.h>
#include <decobench/motion/keyframe_executor.h>
#include <decobench/policy/policy.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

namespace decobench::eval {
namespace {

struct Case {
  std::string reason;
  std::string facts;  // the record's DeCo facts ("" without DeCo)
  FailureCategory category;
  std::string detail;
  int skill;
};

// Every name of an enum whose name function answers "unknown" past its last enumerator.
template <typename Enum, typename NameOf>
std::vector<std::string> AllNames(NameOf name_of, int first) {
  std::vector<std::string> names;
  for (int i = first;; ++i) {
    const std::string name = name_of(static_cast<Enum>(i));
    if (name == "unknown") break;
    names.push_back(name);
  }
  return names;
}

// What the runner writes for a DeCo skill that failed: "skill <i> (<task>): <why>".
std::string Skill(int i, const std::string& task, const std::string& why) {
  return fmt::format("skill {} ({}): {}", i, task, why);
}

std::vector<Case> EveryReason() {
  std::vector<Case> cases;
  // Policy errors: in a DeCo skill, with the policy alone, and on reset.
  const std::vector<std::string> policy_statuses =
      AllNames<policy::PolicyStatus>(policy::PolicyStatusName, 1);  // 0 is kOk
  EXPECT_EQ(policy_statuses,
            (std::vector<std::string>{"error", "timeout", "malformed", "disconnected"}));
  for (const std::string& s : policy_statuses) {
    const std::string why = fmt::format("policy_error: {}: server said no", s);
    cases.push_back(
        {Skill(2, "close_drawer", why), "perceived", FailureCategory::kPolicyError, s, 2});
    cases.push_back({why, "", FailureCategory::kPolicyError, s, -1});
  }
  cases.push_back({"policy_error: error: the policy threw on reset: bad model", "",
                   FailureCategory::kPolicyError, "error", -1});
  // Execution: every executor status but "reached", in a skill and alone; chaining.
  const std::vector<std::string> execution_statuses =
      AllNames<motion::ExecutionStatus>(motion::ExecutionStatusName, 1);  // 0 is kReached
  EXPECT_EQ(execution_statuses.size(), 6u);
  for (const std::string& s : execution_statuses) {
    const std::string why = fmt::format("execution_failed: {}: arm did not settle; TCP off", s);
    cases.push_back(
        {Skill(0, "open_drawer", why), "ground-truth", FailureCategory::kExecution, s, 0});
    cases.push_back({why, "", FailureCategory::kExecution, s, -1});
  }
  cases.push_back({Skill(1, "put_in_opened_drawer_half2",
                         "chaining_failed: chaining found no path: A* search: enclosed"),
                   "perceived", FailureCategory::kExecution, "chaining", 1});
  // The skill budget, with the skill monitor's own texts for what it still waits for.
  MonitorOptions options;
  SkillMonitor cycle(options, true);
  cycle.Observe(false, Pose{});
  cases.push_back(
      {Skill(3, "close_drawer", fmt::format("budget_exhausted: 20 keyframes; {}", cycle.Pending())),
       "perceived", FailureCategory::kSkillBudget, "gripper_cycle", 3});
  SkillMonitor far(options, true);
  far.SetGoal(Pose{Eigen::Vector3d(0.5, 0, 1), Eigen::Quaterniond::Identity()});
  far.Observe(false, Pose{});
  far.Observe(true, Pose{});
  EXPECT_FALSE(far.Complete());
  cases.push_back(
      {Skill(0, "open_drawer", fmt::format("budget_exhausted: 20 keyframes; {}", far.Pending())),
       "perceived", FailureCategory::kGoalPoseNotReached, "tcp_off_goal", 0});
  options.required_gripper_changes = 0;
  SkillMonitor none(options, true);
  none.SetGoal(Pose{});
  cases.push_back(
      {Skill(0, "open_drawer", fmt::format("budget_exhausted: 0 keyframes; {}", none.Pending())),
       "perceived", FailureCategory::kSkillBudget, "no_keyframe", 0});
  // Plans: every planner status a failed plan can have, on perceived and ground-truth facts.
  const std::vector<std::string> plan_statuses =
      AllNames<deco::PlanStatus>(deco::PlanStatusName, 2);
  EXPECT_EQ(plan_statuses.size(), 10u);  // all but ok and already_satisfied
  for (const std::string& s : plan_statuses) {
    const std::string reason =
        fmt::format("plan_failed: {}: detail (scene: block_a: table; held: -)", s);
    cases.push_back(
        {reason, "perceived",
         s == "unknown_object" ? FailureCategory::kPerception : FailureCategory::kPlanFailed, s,
         -1});
    cases.push_back({reason, "ground-truth", FailureCategory::kPlanFailed, s, -1});
  }
  cases.push_back(
      {"plan_failed: no_half_instructions: atomic task 'open_drawer' has 0 half "
       "instructions (half_instructions in its YAML must list both halves)",
       "perceived", FailureCategory::kPlanFailed, "no_half_instructions", -1});
  // Closed loop out of re-plans: a fact seen otherwise than predicted, or not seen at all.
  cases.push_back(
      {"closed_loop: out of re-plans; last difference after skill 1 (open_drawer): "
       "drawer top: expected open, perceived closed (0.010 m)",
       "perceived", FailureCategory::kClosedLoop, "out_of_replans", -1});
  cases.push_back(
      {"closed_loop: out of re-plans; last difference after skill 0 (open_drawer): "
       "drawer top: expected open, not perceived",
       "perceived", FailureCategory::kPerception, "not_perceived", -1});
  cases.push_back(
      {"closed_loop: out of re-plans; last difference after skill 2 (put_in): "
       "block_a: expected drawer:top, perceived not perceived",
       "perceived", FailureCategory::kPerception, "not_perceived", -1});
  // Ran to the end with the goal false.
  cases.push_back({"predicate_false: block_a at (0.036, 0.000, -0.014) in chest_top_region", "",
                   FailureCategory::kPredicateFalse, "", -1});
  // Anything else is counted as other, under its own name.
  cases.push_back({"worker_crashed: signal 9", "", FailureCategory::kOther, "worker_crashed", -1});
  cases.push_back({"", "", FailureCategory::kOther, "(empty)", -1});
  cases.push_back({"skill 1 (open_drawer): gripper_jammed", "perceived", FailureCategory::kOther,
                   "gripper_jammed", 1});
  return cases;
}

TEST(FailureTaxonomyTest, EveryReasonTheRunnerWritesHasItsCategory) {
  const std::vector<Case> cases = EveryReason();
  std::set<FailureCategory> seen;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.reason + " [" + c.facts + "]");
    const FailureClass got = ClassifyFailureReason(c.reason, c.facts);
    EXPECT_EQ(FailureCategoryName(got.category), std::string(FailureCategoryName(c.category)));
    EXPECT_EQ(got.detail, c.detail);
    EXPECT_EQ(got.skill, c.skill);
    seen.insert(got.category);
  }
  // The table reaches every category.
  for (FailureCategory category : kFailureCategories) {
    EXPECT_TRUE(seen.count(category)) << FailureCategoryName(category);
  }
}

TEST(FailureTaxonomyTest, CategoriesHaveDistinctNamesAndLabels) {
  std::set<std::string> names, labels;
  for (FailureCategory category : kFailureCategories) {
    names.insert(FailureCategoryName(category));
    labels.insert(FailureCategoryLabel(category));
  }
  EXPECT_EQ(names.size(), std::size(kFailureCategories));
  EXPECT_EQ(labels.size(), std::size(kFailureCategories));
}

EpisodeRecord Failed(bool deco, const std::string& reason) {
  EpisodeRecord r;
  r.task = "put_in_and_close";
  r.deco = deco;
  r.facts = deco ? "perceived" : "";
  r.status = kStatusFailure;
  r.failure_reason = reason;
  return r;
}

TEST(FailureTaxonomyTest, RecordsAddWhereTheMissedGoalCameFromAndHowTheEpisodeEnded) {
  EpisodeRecord r = Failed(true,
                           "skill 1 (put_in_opened_drawer): budget_exhausted: 20 keyframes; "
                           "TCP 10.4 cm / 0 deg from the goal pose");
  r.skills = {{"open", "open_drawer", "completed", 4, "", 1, 1, "policy"},
              {"put", "put_in_opened_drawer", "budget_exhausted", 20, "", 1, 1, "library"}};
  EXPECT_EQ(ClassifyFailure(r).detail, "library_goal");
  EXPECT_EQ(ClassifyFailure(Failed(true, "predicate_false: x")).detail, "plan_completed");
  EXPECT_EQ(ClassifyFailure(Failed(false, "predicate_false: x")).detail, "budget_used");
  // Ground-truth facts: an unknown object is the planner's failure, not perception's.
  EpisodeRecord truth = Failed(true, "plan_failed: unknown_object: no such thing");
  EXPECT_EQ(ClassifyFailure(truth).category, FailureCategory::kPerception);
  truth.facts = "ground-truth";
  EXPECT_EQ(ClassifyFailure(truth).category, FailureCategory::kPlanFailed);
}

TEST(FailureTaxonomyTest, ASuccessHasNoCategory) {
  EpisodeRecord r = Failed(true, "");
  r.success = true;
  r.status = kStatusSuccess;
  EXPECT_THROW(ClassifyFailure(r), std::invalid_argument);
}

}  // namespace
}  // namespace decobench::eval
