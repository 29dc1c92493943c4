// Failure taxonomy: one category for every failed episode, read from the structure of the
// failure reason the episode runner writes ("skill 2 (close_drawer): execution_failed:
// did_not_settle: ..."). The categories and the reasons they cover are in docs/evaluation.md,
// "Failure taxonomy".
#pragma once

#include <decobench/eval/results.h>

#include <string>

namespace decobench::eval {

enum class FailureCategory {
  kPlanFailed,          // plan_failed: the planner found no plan (its status in `detail`)
  kPerception,          // what DeCo perceived left a fact the plan needed undetermined
  kPolicyError,         // policy_error: timeout, malformed, disconnected, error (server / threw)
  kExecution,           // execution_failed (IK, collision, planning timeout, did not settle, ...)
                        // or chaining_failed
  kSkillBudget,         // budget_exhausted before the skill's gripper interaction finished
  kGoalPoseNotReached,  // budget_exhausted with the interaction done but the TCP off the goal
  kClosedLoop,          // closed_loop: out of re-plans while the scene kept differing
  kPredicateFalse,      // predicate_false: the episode ran to its end, the goal does not hold
  kOther,               // a reason of no known structure (its head in `detail`)
};

// Every category in the order the tables show them.
inline constexpr FailureCategory kFailureCategories[] = {
    FailureCategory::kPlanFailed,  FailureCategory::kPerception,
    FailureCategory::kPolicyError, FailureCategory::kExecution,
    FailureCategory::kSkillBudget, FailureCategory::kGoalPoseNotReached,
    FailureCategory::kClosedLoop,  FailureCategory::kPredicateFalse,
    FailureCategory::kOther};

// Stable identifier of a category (CSV columns): "plan_failed", "perception", "policy_error",
// "execution", "skill_budget_exhausted", "goal_pose_not_reached", "closed_loop_out_of_replans",
// "predicate_false", "other".
const char* FailureCategoryName(FailureCategory category);
// Display name of a category (Markdown and LaTeX headers), e.g. "goal pose not reached".
const char* FailureCategoryLabel(FailureCategory category);

// The category of one failure and what within it.
struct FailureClass {
  FailureCategory category = FailureCategory::kOther;
  // The kind within the category: the plan, policy or execution status name ("no_plan",
  // "timeout", "did_not_settle"), "chaining", "gripper_cycle", ...; for kOther the reason's
  // first field ("(empty)" when the reason is empty).
  std::string detail;
  int skill = -1;  // index of the DeCo skill that failed ("skill N (...)"), -1 when none
  bool operator==(const FailureClass& other) const = default;
};

// Classifies the reason that ended an episode; `facts` is the record's DeCo scene facts
// ("perceived", "ground-truth" or "" without DeCo): an unknown object is a perception failure
// only when the facts were perceived.
FailureClass ClassifyFailureReason(const std::string& failure_reason, const std::string& facts);

// Classifies a record that did not succeed (status failure or infrastructure); throws
// std::invalid_argument for a successful record (it has no failure).
FailureClass ClassifyFailure(const EpisodeRecord& record);

}  // namespace decobench::eval
