#include <decobench/learn/learned_policy.h>

#include <fmt/format.h>

#include <stdexcept>

namespace decobench::learn {
namespace {

policy::PolicyReply Error(std::string detail) {
  policy::PolicyReply r;
  r.status = policy::PolicyStatus::kError;
  r.detail = std::move(detail);
  return r;
}

// The worst match distance of the references a target uses (0 without references).
double MatchDistance(const PoseTarget& t, const std::vector<Segment>& segments) {
  double worst = 0.0;
  for (const auto* m : {&t.position_reference, &t.rotation_reference}) {
    if (!m->has_value()) continue;
    double d = 0.0;
    if ((*m)->Best(segments, &d) >= 0) worst = std::max(worst, d);
  }
  return worst;
}

}  // namespace

LearnedPolicy::LearnedPolicy(std::shared_ptr<const LearnedModel> model,
                             LearnedPolicyOptions options)
    : model_(std::move(model)), options_(options), index_(*model_) {}

LearnedPolicy::~LearnedPolicy() = default;

void LearnedPolicy::ResetEpisode() {
  match_ = {};
  instruction_.clear();
  step_ = 0;
  last_goal_.reset();
}

void LearnedPolicy::ResetSkill(const std::string& instruction) {
  instruction_ = instruction;
  match_ = index_.Find(instruction);
  step_ = 0;
  last_goal_.reset();
}

policy::PolicyReply LearnedPolicy::Act(const policy::Observation& observation) {
  if (match_.skill < 0) {
    return Error(fmt::format("no trained instruction shares a word with '{}'", instruction_));
  }
  const SkillModel& skill = model_->skills[match_.skill];
  if (observation.cameras.empty()) return Error("the observation has no cameras");
  std::vector<Segment> segments;
  try {
    segments = ExtractSegments(observation, mask_, options_.segments);
  } catch (const std::exception& e) {
    return Error(e.what());
  }
  policy::PolicyReply reply;
  if (step_ >= static_cast<int>(skill.steps.size())) {
    // The skill is done: stay where it ended.
    reply.action.tcp_pose = observation.tcp_pose;
    reply.action.gripper_open = skill.steps.back().gripper_open;
    reply.action.ignore_collisions = true;
    reply.action.mode = motion::MotionMode::kLinear;
    reply.action.goal_pose = last_goal_ ? last_goal_ : observation.tcp_pose;
    reply.detail = fmt::format("{}: holding after its {} steps", skill.dataset, skill.steps.size());
    ++step_;
    return reply;
  }
  const StepModel& step = skill.steps[step_];
  for (const PoseTarget* t : {&step.action, &step.goal}) {
    const double d = MatchDistance(*t, segments);
    if (d > options_.max_match_distance) {
      return Error(fmt::format("{} step {}: no segment resembles the reference (distance {:.0f} "
                               "> {:.0f})",
                               skill.dataset, step_, d, options_.max_match_distance));
    }
  }
  std::string why;
  const std::optional<Pose> action = PredictPose(step.action, segments, observation.tcp_pose, &why);
  if (!action) return Error(fmt::format("{} step {}: {}", skill.dataset, step_, why));
  const std::optional<Pose> goal = PredictPose(step.goal, segments, observation.tcp_pose, &why);
  if (!goal) return Error(fmt::format("{} step {} (goal): {}", skill.dataset, step_, why));
  reply.action.tcp_pose = *action;
  reply.action.gripper_open = step.gripper_open;
  reply.action.ignore_collisions = step.ignore_collisions;
  // Contact moves (which ignore collisions) are straight lines, as the demonstrations made them
  // (a drawer pull is 24 cm); a longer move is left to the executor (a planned path).
  const double distance = (action->position - observation.tcp_pose.position).norm();
  reply.action.mode = step.ignore_collisions && distance <= 0.3 ? motion::MotionMode::kLinear
                                                                : motion::MotionMode::kAuto;
  reply.action.goal_pose = *goal;
  last_goal_ = *goal;
  reply.detail = fmt::format("{}/{} step {}/{}", skill.dataset, skill.variation_name, step_ + 1,
                             skill.steps.size());
  ++step_;
  return reply;
}

}  // namespace decobench::learn
