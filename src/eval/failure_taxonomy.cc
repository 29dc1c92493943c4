#include <decobench/eval/failure_taxonomy.h>

#include <cctype>
#include <stdexcept>
#include <utility>

namespace decobench::eval {
namespace {

// Splits "head: rest" at the first ':' (one following space dropped); no ':' gives the whole
// text as head and an empty rest.
std::pair<std::string, std::string> SplitHead(const std::string& text) {
  const size_t colon = text.find(':');
  if (colon == std::string::npos) return {text, ""};
  std::string rest = text.substr(colon + 1);
  if (!rest.empty() && rest.front() == ' ') rest.erase(0, 1);
  return {text.substr(0, colon), rest};
}

// Strips the DeCo prefix "skill <i> (<task>): " off `reason`, setting `skill` to i; leaves
// `reason` as it is when it does not start so.
std::string StripSkillPrefix(const std::string& reason, int& skill) {
  static const std::string kPrefix = "skill ";
  if (reason.rfind(kPrefix, 0) != 0) return reason;
  size_t pos = kPrefix.size();
  const size_t digits = pos;
  while (pos < reason.size() && std::isdigit(static_cast<unsigned char>(reason[pos]))) ++pos;
  if (pos == digits || reason.compare(pos, 2, " (") != 0) return reason;
  const size_t close = reason.find("): ", pos);
  if (close == std::string::npos) return reason;
  skill = std::stoi(reason.substr(digits, pos - digits));
  return reason.substr(close + 3);
}

}  // namespace

const char* FailureCategoryName(FailureCategory category) {
  switch (category) {
    case FailureCategory::kPlanFailed:
      return "plan_failed";
    case FailureCategory::kPerception:
      return "perception";
    case FailureCategory::kPolicyError:
      return "policy_error";
    case FailureCategory::kExecution:
      return "execution";
    case FailureCategory::kSkillBudget:
      return "skill_budget_exhausted";
    case FailureCategory::kGoalPoseNotReached:
      return "goal_pose_not_reached";
    case FailureCategory::kClosedLoop:
      return "closed_loop_out_of_replans";
    case FailureCategory::kPredicateFalse:
      return "predicate_false";
    case FailureCategory::kOther:
      return "other";
  }
  return "other";
}

const char* FailureCategoryLabel(FailureCategory category) {
  switch (category) {
    case FailureCategory::kPlanFailed:
      return "plan failed";
    case FailureCategory::kPerception:
      return "perception";
    case FailureCategory::kPolicyError:
      return "policy error";
    case FailureCategory::kExecution:
      return "execution";
    case FailureCategory::kSkillBudget:
      return "skill budget exhausted";
    case FailureCategory::kGoalPoseNotReached:
      return "goal pose not reached";
    case FailureCategory::kClosedLoop:
      return "closed loop out of re-plans";
    case FailureCategory::kPredicateFalse:
      return "success predicate false";
    case FailureCategory::kOther:
      return "other";
  }
  return "other";
}

FailureClass ClassifyFailureReason(const std::string& failure_reason, const std::string& facts) {
  FailureClass c;
  const std::string reason = StripSkillPrefix(failure_reason, c.skill);
  const auto [head, rest] = SplitHead(reason);
  const std::string sub = SplitHead(rest).first;
  if (head == "plan_failed") {
    // An instruction naming something the perceived scene lacks: perception missed it (every
    // task's scene has what its instructions name; with ground truth it is the planner's).
    c.category = sub == "unknown_object" && facts == "perceived" ? FailureCategory::kPerception
                                                                 : FailureCategory::kPlanFailed;
    c.detail = sub;
  } else if (head == "policy_error") {
    c.category = FailureCategory::kPolicyError;
    c.detail = sub;
  } else if (head == "execution_failed") {
    c.category = FailureCategory::kExecution;
    c.detail = sub;
  } else if (head == "chaining_failed") {
    c.category = FailureCategory::kExecution;
    c.detail = "chaining";
  } else if (head == "budget_exhausted") {
    // "<n> keyframes; <what the skill monitor still waits for>" (SkillMonitor::Pending).
    const size_t semicolon = rest.find("; ");
    const std::string pending = semicolon == std::string::npos ? "" : rest.substr(semicolon + 2);
    if (pending.rfind("TCP ", 0) == 0) {
      c.category = FailureCategory::kGoalPoseNotReached;
      c.detail = "tcp_off_goal";
    } else {
      c.category = FailureCategory::kSkillBudget;
      c.detail = pending.rfind("gripper changed", 0) == 0 ? "gripper_cycle"
                 : pending.rfind("no keyframe", 0) == 0   ? "no_keyframe"
                                                          : "unrecognised_pending";
    }
  } else if (head == "closed_loop") {
    // "out of re-plans; last difference after skill i (t): drawer top: expected open, not
    // perceived; ..." (deco::PlanMonitor::Mismatch): a fact perception did not see.
    const bool unseen = rest.find("not perceived") != std::string::npos;
    c.category = unseen ? FailureCategory::kPerception : FailureCategory::kClosedLoop;
    c.detail = unseen ? "not_perceived" : "out_of_replans";
  } else if (head == "predicate_false") {
    c.category = FailureCategory::kPredicateFalse;
  } else {
    c.category = FailureCategory::kOther;
    c.detail = head.empty() ? "(empty)" : head;
  }
  return c;
}

FailureClass ClassifyFailure(const EpisodeRecord& record) {
  if (record.success) {
    throw std::invalid_argument("ClassifyFailure: the episode of task '" + record.task +
                                "' succeeded; only failures have a category");
  }
  FailureClass c = ClassifyFailureReason(record.failure_reason, record.deco ? record.facts : "");
  // Where the missed goal came from: the policy's prediction or the decomposition library. The
  // failed skill is the record's last (a failed skill ends the run of its plan; `skill` counts
  // within the plan that was running, so after a re-plan it is not an index into `skills`).
  if (c.category == FailureCategory::kGoalPoseNotReached && c.skill >= 0 &&
      !record.skills.empty() && !record.skills.back().goal_source.empty()) {
    c.detail = record.skills.back().goal_source + "_goal";
  }
  // Ran to its end: DeCo completed every skill of its last plan; the policy alone used its
  // keyframe budget (it stops early only on success or on an error, which has its own reason).
  if (c.category == FailureCategory::kPredicateFalse) {
    c.detail = record.deco ? "plan_completed" : "budget_used";
  }
  return c;
}

}  // namespace decobench::eval
