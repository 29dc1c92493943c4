#include <decobench/debug_switches.h>
#include <decobench/learn/learned_policy.h>
#include <decobench/render/png_io.h>
#include <decobench/robot/kinematics.h>
#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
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

// Tilts (rad) of the reach check's last candidates; positive leans the hand toward the robot
// (the approach axis points away from it).
constexpr double kReachTilts[] = {0.0, 0.2, 0.35, 0.5, -0.2};

}  // namespace

bool CartesianLineFeasible(robot::Kinematics& kinematics, const Pose& from, const Pose& to,
                           const std::array<double, 7>& joints) {
  // The executor's line (5 mm steps, one DLS attempt from the previous waypoint, a retry with the
  // null-space pull, no joint jump above 0.3 rad), without the collision check.
  const double distance = (to.position - from.position).norm();
  const double angle = from.orientation.angularDistance(to.orientation);
  const int n = std::max(1, static_cast<int>(std::ceil(std::max(distance / 0.005, angle / 0.05))));
  robot::IkOptions ik;
  ik.null_space_gain = 0.0;
  ik.max_attempts = 1;
  robot::IkOptions retry;
  retry.max_attempts = 1;
  retry.max_iterations = 400;
  robot::ArmConfig q;
  for (int i = 0; i < robot::kArmDof; ++i) q[i] = joints[i];
  q = q.cwiseMax(robot::PandaLimits::Lower()).cwiseMin(robot::PandaLimits::Upper());
  for (int i = 1; i <= n; ++i) {
    const Pose p = Interpolate(from, to, static_cast<double>(i) / n);
    robot::IkResult r = kinematics.Solve(p, q, ik);
    if (!r.ok()) r = kinematics.Solve(p, q, retry);
    if (!r.ok() || (r.q - q).cwiseAbs().maxCoeff() > 0.3) return false;
    q = r.q;
  }
  return true;
}

LearnedPolicy::LearnedPolicy(std::shared_ptr<const LearnedModel> model,
                             LearnedPolicyOptions options)
    : model_(std::move(model)), options_(options), index_(*model_) {}

LearnedPolicy::~LearnedPolicy() = default;

std::optional<Pose> ReachablePrediction(const PoseTarget& target,
                                        const std::vector<Segment>& segments, const Pose& tcp,
                                        const std::array<double, 7>& seed,
                                        robot::Kinematics& kinematics, int candidates,
                                        std::string* why, int* rank) {
  if (rank) *rank = 0;
  // The target's own prediction, its regression, then the training samples nearest first.
  std::vector<int> order = {-1};
  if (target.has_linear && target.predictor != Predictor::kLinear) {
    order.push_back(kLinearCandidate);
  }
  for (int e : NearestExemplars(target, segments, candidates)) order.push_back(e);
  robot::ArmConfig q0;
  for (int i = 0; i < robot::kArmDof; ++i) q0[i] = seed[i];
  robot::IkOptions ik;  // as strict as the executor's goal solve
  ik.position_tolerance = 1e-3;
  ik.rotation_tolerance = 1e-2;
  const bool verbose = debug::LearnDebug();
  std::optional<Pose> first;
  auto reachable = [&](const Pose& p, int r, const std::string& what) {
    const bool ok = kinematics.Solve(p, q0, ik).ok();
    if (verbose) {
      fmt::print(stderr, "reach check #{} ({}): {} -> {}\n", r, what, p.ToString(),
                 ok ? "reachable" : "unreachable");
    }
    if (ok && rank) *rank = r;
    return ok;
  };
  for (size_t r = 0; r < order.size(); ++r) {
    std::optional<Pose> p = PredictPose(target, segments, tcp, why, order[r]);
    if (!p) return p;
    if (!first) first = p;
    if (reachable(*p, static_cast<int>(r), fmt::format("candidate {}", order[r]))) return p;
  }
  // None is: the demonstrator, too, leant the hand toward the robot for a far object and may
  // have held a square one by its other faces. The prediction, turned by a quarter turn about
  // its approach axis when its rotation reference is square, tilted about the horizontal axis
  // across the direction from the shoulder.
  int r = static_cast<int>(order.size());
  std::vector<double> turns = {0.0};
  if (target.rotation_mode == RotationMode::kSegmentYaw && target.rotation_reference) {
    const int k = target.rotation_reference->Best(segments);
    if (k >= 0 && segments[k].yaw_period < 0.75 * M_PI) turns = {0.0, M_PI / 2, -M_PI / 2};
  }
  Eigen::Vector3d out = first->position - kinematics.ShoulderPosition();
  out.z() = 0.0;
  if (out.norm() < 1e-6) return first;
  const Eigen::Vector3d across = Eigen::Vector3d::UnitZ().cross(out.normalized());
  for (double turn : turns) {
    for (double tilt : kReachTilts) {
      if (turn == 0.0 && tilt == 0.0) continue;
      Pose p = *first;
      p.orientation = (Eigen::AngleAxisd(-tilt, across) * first->orientation *
                       Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitZ()))
                          .normalized();
      if (reachable(p, r++, fmt::format("turned {:.2f}, tilted {:.2f}", turn, tilt))) return p;
    }
  }
  return first;
}

void LearnedPolicy::ResetEpisode() {
  match_ = {};
  instruction_.clear();
  step_ = 0;
  last_goal_.reset();
}

void LearnedPolicy::ResetSkill(const std::string& instruction) {
  instruction_ = instruction;
  match_ = index_.Find(instruction);
  if (debug::LearnDebug() && match_.skill >= 0) {
    const SkillModel& s = model_->skills[match_.skill];
    fmt::print(stderr, "skill '{}' -> {}/{} ({} steps; nearest '{}', score {:.2f})\n", instruction,
               s.dataset, s.variation_name, s.steps.size(), match_.nearest, match_.score);
  }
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
  if (const std::string& dir = debug::LearnFramesDir(); !dir.empty()) {
    // Debugging aid: the first camera's image before every action.
    static int frame_counter = 0;
    const render::CameraFrame& c = observation.cameras.front();
    render::WriteRgbPng(
        std::filesystem::path(dir) /
            fmt::format("{:04d}_{}_step{}.png", frame_counter++, skill.dataset, step_),
        c.rgb, c.width, c.height);
  }
  const StepModel& step = skill.steps[step_];
  for (const PoseTarget* t : {&step.action, &step.goal}) {
    const double d = MatchDistance(*t, segments);
    if (d > options_.max_match_distance) {
      return Error(
          fmt::format("{} step {}: no segment resembles the reference (distance {:.0f} "
                      "> {:.0f})",
                      skill.dataset, step_, d, options_.max_match_distance));
    }
  }
  std::string why;
  if (!kinematics_) kinematics_ = std::make_unique<robot::Kinematics>();
  const std::optional<Pose> action = ReachablePrediction(
      step.action, segments, observation.tcp_pose, observation.joint_positions, *kinematics_,
      options_.reachability_candidates, &why, &last_exemplar_rank_);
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
  // A line the arm cannot follow from here (a joint limit, a jump) is left to the executor's
  // joint-space move instead of failing (the robot's own kinematics: proprioception-side).
  bool line_replaced = false;
  if (reply.action.mode == motion::MotionMode::kLinear && options_.check_lines &&
      !CartesianLineFeasible(*kinematics_, observation.tcp_pose, *action,
                             observation.joint_positions)) {
    reply.action.mode = motion::MotionMode::kAuto;
    line_replaced = true;
  }
  reply.action.goal_pose = *goal;
  last_goal_ = *goal;
  if (debug::LearnDebug()) {
    if (const SegmentMatcher* key = step.action.KeyReference()) {
      double d = 0.0;
      const int b = key->Best(segments, &d);
      if (b >= 0) {
        const Segment& s = segments[b];
        fmt::print(stderr,
                   "  key ref: geom {} at ({:.3f}, {:.3f}, {:.3f}) size {:.0f}x{:.0f}x{:.0f} mm, "
                   "{} points, distance {:.2f} (training geom {})\n",
                   s.geom_id, s.centroid.x(), s.centroid.y(), s.centroid.z(), 1e3 * s.extent.x(),
                   1e3 * s.extent.y(), 1e3 * s.extent.z(), s.count, d, key->training_geom);
      }
    }
    fmt::print(stderr, "act {}/{} step {}: tcp {} -> {} gripper {} {}\n", skill.dataset,
               skill.variation_name, step_, observation.tcp_pose.ToString(), action->ToString(),
               step.gripper_open ? "open" : "closed",
               step.ignore_collisions ? "contact" : "checked");
  }
  reply.detail = fmt::format(
      "{}/{} step {}/{}{}{}", skill.dataset, skill.variation_name, step_ + 1, skill.steps.size(),
      last_exemplar_rank_ > 0 ? fmt::format(" (reachable candidate #{})", last_exemplar_rank_ + 1)
                              : "",
      line_replaced ? " (no Cartesian line from here: joint move)" : "");
  ++step_;
  return reply;
}

}  // namespace decobench::learn
