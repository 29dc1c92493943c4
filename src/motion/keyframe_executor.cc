#include <decobench/motion/keyframe_executor.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

namespace decobench::motion {
namespace {

using robot::ArmConfig;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

ExecutionResult Fail(ExecutionStatus status, std::string message) {
  ExecutionResult r;
  r.status = status;
  r.message = std::move(message);
  return r;
}

}  // namespace

const char* ExecutionStatusName(ExecutionStatus status) {
  switch (status) {
    case ExecutionStatus::kReached: return "reached";
    case ExecutionStatus::kUnreachable: return "unreachable";
    case ExecutionStatus::kIkFailure: return "ik_failure";
    case ExecutionStatus::kPlanningTimeout: return "planning_timeout";
    case ExecutionStatus::kCollision: return "collision";
    case ExecutionStatus::kDidNotSettle: return "did_not_settle";
    case ExecutionStatus::kInvalidAction: return "invalid_action";
  }
  return "unknown";
}

KeyframeExecutor::KeyframeExecutor(sim::Simulation& sim, ExecutorOptions options)
    : sim_(sim),
      options_(std::move(options)),
      controller_(sim),
      world_(sim.model_ptr(), options_.collision),
      planner_(world_),
      padded_world_(sim.model_ptr(), [this] {
        CollisionWorldOptions padded = options_.collision;
        padded.padding += options_.planning_clearance;
        return padded;
      }()),
      padded_planner_(padded_world_) {
  // IK runs on the robot-only model: its base must be where the scene put the robot.
  Pose ik_base = kinematics_.ForwardBody(robot::PandaLimits::Home(), "panda_link0");
  Pose scene_base = controller_.handles().BasePose(sim_.d());
  if ((ik_base.position - scene_base.position).norm() > 1e-9 ||
      AngleBetween(ik_base.orientation, scene_base.orientation) > 1e-9) {
    throw sim::MujocoError(fmt::format(
        "{}: the Panda base is at {}, but the robot model places it at {}; scenes must include "
        "assets/robot/panda.xml without moving it",
        sim_.model().source(), scene_base.ToString(), ik_base.ToString()));
  }
}

KeyframeExecutor::~KeyframeExecutor() = default;

void KeyframeExecutor::ResetToSimulation() { controller_.ResetToSimulation(); }

Pose KeyframeExecutor::TcpPose() const { return controller_.handles().TcpPose(sim_.d()); }

bool KeyframeExecutor::GripperOpen() const {
  return robot::GripperOpenAt(controller_.handles().FingerOpening(sim_.d()));
}

std::vector<int> KeyframeExecutor::GraspedBodies() const {
  const mjModel* m = sim_.m();
  const mjData* d = sim_.d();
  const auto& h = controller_.handles();
  std::set<int> left, right;
  for (int i = 0; i < d->ncon; ++i) {
    int b1 = m->geom_bodyid[d->contact[i].geom1];
    int b2 = m->geom_bodyid[d->contact[i].geom2];
    for (auto [finger, other] : {std::pair{b1, b2}, std::pair{b2, b1}}) {
      if (finger == h.left_finger_body) left.insert(other);
      if (finger == h.right_finger_body) right.insert(other);
    }
  }
  std::vector<int> grasped;
  for (int body : left) {
    if (!right.count(body)) continue;
    // Only free bodies travel with the hand; a drawer handle stays on its rail.
    int root = m->body_rootid[body];
    bool free = m->body_jntnum[root] > 0 && m->jnt_type[m->body_jntadr[root]] == mjJNT_FREE;
    if (free) grasped.push_back(root);
  }
  return grasped;
}

std::optional<ExecutionResult> KeyframeExecutor::CheckAction(const KeyframeAction& a) const {
  if (!a.tcp_pose.position.allFinite()) {
    return Fail(ExecutionStatus::kInvalidAction,
                "action.tcp_pose.position has NaN or infinite components");
  }
  try {
    ValidateUnitQuaternion(a.tcp_pose.orientation, "action.tcp_pose.orientation");
  } catch (const std::invalid_argument& e) {
    return Fail(ExecutionStatus::kInvalidAction, e.what());
  }
  return std::nullopt;
}

void KeyframeExecutor::SyncWorld() {
  const std::vector<int> grasped = GripperOpen() ? std::vector<int>{} : GraspedBodies();
  for (CollisionWorld* w : {&world_, &padded_world_}) {
    w->DetachAll();
    w->SyncScene(sim_.d());
    for (int body : grasped) w->AttachBody(body);
  }
}

bool KeyframeExecutor::LinearPath(const Pose& from, const Pose& to, bool check_collisions,
                                  Path& path, std::string& why) {
  const double distance = (to.position - from.position).norm();
  const double angle = AngleBetween(from.orientation, to.orientation);
  const int n = std::max(1, static_cast<int>(std::ceil(
                                std::max(distance / options_.cartesian_step, angle / 0.05))));
  robot::IkOptions ik;
  ik.null_space_gain = 0.0;  // follow the line without self-motion drift
  ik.max_attempts = 1;
  ArmConfig q = ArmWithinLimits();
  path.waypoints = {q};
  for (int i = 1; i <= n; ++i) {
    Pose p = Interpolate(from, to, static_cast<double>(i) / n);
    robot::IkResult r = kinematics_.Solve(p, q, ik);
    if (!r.ok()) {
      // Near joint limits the plain DLS step can stall; retry with the null-space pull, which
      // moves the redundant joint away from the limit while staying on the line.
      robot::IkOptions retry;
      retry.max_attempts = 1;
      retry.max_iterations = 400;
      r = kinematics_.Solve(p, q, retry);
    }
    if (!r.ok() || (r.q - q).cwiseAbs().maxCoeff() > 0.3) {
      why = fmt::format("Cartesian line breaks at {:.0f}% ({})", 100.0 * i / n,
                        r.ok() ? "joint jump" : robot::IkStatusName(r.status));
      return false;
    }
    q = r.q;
    path.waypoints.push_back(q);
  }
  if (check_collisions && !planner_.PathValid(path.waypoints)) {
    why = "Cartesian line collides";
    for (size_t i = 0; i < path.waypoints.size(); ++i) {
      CollisionReport report = world_.CheckCollision(path.waypoints[i]);
      if (report.in_collision()) {
        why += fmt::format(" at {:.0f}%: {}", 100.0 * i / (path.waypoints.size() - 1),
                           report.Describe());
        break;
      }
    }
    return false;
  }
  path.kind = "linear";
  path.min_duration = std::max(0.1, 1.875 * distance / options_.linear_speed);
  return true;
}

ArmConfig KeyframeExecutor::ArmWithinLimits() const {
  // A settled arm whose last goal lay on a joint limit rests a hair beyond it (the servo pushes
  // against the limit's constraint); paths start from the limit itself, else the planner and
  // the path check would reject the start as out of bounds.
  return controller_.handles()
      .ArmQpos(sim_.d())
      .cwiseMax(robot::PandaLimits::Lower())
      .cwiseMin(robot::PandaLimits::Upper());
}

ExecutionResult KeyframeExecutor::PlanPath(const KeyframeAction& a, Path& path) {
  const ArmConfig q0 = ArmWithinLimits();
  const Pose from = TcpPose();
  const bool check = !a.ignore_collisions;
  const double distance = (a.tcp_pose.position - from.position).norm();

  std::string linear_why;
  if (a.mode == MotionMode::kLinear ||
      (a.mode == MotionMode::kAuto && distance < options_.auto_linear_distance)) {
    if (LinearPath(from, a.tcp_pose, check, path, linear_why)) return {ExecutionStatus::kReached};
    if (a.mode == MotionMode::kLinear) {
      bool collides = linear_why.find("collides") != std::string::npos;
      return Fail(collides ? ExecutionStatus::kCollision : ExecutionStatus::kIkFailure, linear_why);
    }
  }

  // Goal configuration: the first IK solution (from the current one, then restarts) that is
  // collision-free when collisions matter.
  std::function<bool(const ArmConfig&)> accept;
  if (check) accept = [this](const ArmConfig& q) { return !world_.InCollision(q); };
  robot::IkOptions ik;
  ik.seed = static_cast<unsigned>(options_.seed);
  // Goals need a fifth of the reach tolerance, not IK's default precision: at the edge of the
  // workspace damped least squares converges slowly, and 1 mm is far inside 5 mm.
  ik.position_tolerance = options_.position_tolerance / 5;
  ik.rotation_tolerance = options_.rotation_tolerance / 5;
  robot::IkResult goal = kinematics_.Solve(a.tcp_pose, q0, ik, accept);
  switch (goal.status) {
    case robot::IkStatus::kSolved: break;
    case robot::IkStatus::kOutOfReach:
      return Fail(ExecutionStatus::kUnreachable,
                  fmt::format("target {} is {:.3f} m beyond the arm's reach",
                              a.tcp_pose.ToString(), goal.position_error));
    case robot::IkStatus::kRejected:
      return Fail(ExecutionStatus::kCollision,
                  fmt::format("every IK solution for {} collides: {}", a.tcp_pose.ToString(),
                              world_.CheckCollision(goal.q).Describe()));
    case robot::IkStatus::kNotConverged:
      return Fail(ExecutionStatus::kIkFailure,
                  fmt::format("no IK solution for {} (best {:.1f} mm, {:.1f} deg){}",
                              a.tcp_pose.ToString(), goal.position_error * 1e3,
                              goal.rotation_error * 180 / M_PI,
                              linear_why.empty() ? "" : "; " + linear_why));
  }

  if (!check) {
    path.waypoints = {q0, goal.q};
    path.kind = "direct";
    return {ExecutionStatus::kReached};
  }
  PlanRequest request;
  request.timeout_s = options_.planning_timeout_s;
  request.max_checks = options_.planning_max_checks;
  request.seed = options_.seed;
  PlanResult plan = padded_planner_.Plan(q0, goal.q, request);
  if (plan.status == PlanStatus::kInvalidStart || plan.status == PlanStatus::kInvalidGoal) {
    plan = planner_.Plan(q0, goal.q, request);  // start or goal is close to contact
  }
  switch (plan.status) {
    case PlanStatus::kSolved:
      path.waypoints = std::move(plan.waypoints);
      path.kind = "planned";
      return {ExecutionStatus::kReached};
    case PlanStatus::kTimeout:
      return Fail(ExecutionStatus::kPlanningTimeout, plan.message);
    case PlanStatus::kInvalidStart:
    case PlanStatus::kInvalidGoal:
      return Fail(ExecutionStatus::kCollision, plan.message);
    case PlanStatus::kOutOfBounds:
    case PlanStatus::kFailed:
      return Fail(ExecutionStatus::kIkFailure, plan.message);
  }
  return Fail(ExecutionStatus::kIkFailure, "unknown planner status");
}

void KeyframeExecutor::Track(const Path& path, const robot::StepObserver& observer, int& steps) {
  // Dense Cartesian lines are tracked as one smooth motion; the few corners of a planned path
  // are passed at rest, since turning at speed saturates the wrist torques and leaves the
  // checked path.
  std::vector<std::vector<ArmConfig>> pieces;
  if (path.kind == "linear") {
    pieces.push_back(path.waypoints);
  } else {
    for (size_t i = 1; i < path.waypoints.size(); ++i) {
      pieces.push_back({path.waypoints[i - 1], path.waypoints[i]});
    }
  }
  const double dt = sim_.timestep();
  for (const auto& piece : pieces) {
    robot::JointTrajectory trajectory(piece, {options_.speed_scale, path.min_duration});
    const int n = static_cast<int>(std::ceil(trajectory.duration() / dt));
    for (int i = 1; i <= n; ++i) {
      ArmConfig velocity;
      ArmConfig q = trajectory.Sample(i * dt, &velocity);
      controller_.SetArmTarget(q, velocity);
      controller_.Step(observer);
      ++steps;
    }
  }
}

bool KeyframeExecutor::Settle(const ArmConfig& goal, const robot::StepObserver& observer,
                              int& steps) {
  controller_.SetArmTarget(goal);
  const int budget = static_cast<int>(options_.settle_budget_s / sim_.timestep());
  int stalled = 0;
  for (int i = 0; i < budget; ++i) {
    const auto& h = controller_.handles();
    const double error = (h.ArmQpos(sim_.d()) - goal).cwiseAbs().maxCoeff();
    const double speed = h.ArmQvel(sim_.d()).cwiseAbs().maxCoeff();
    if (error < 2e-3 && speed < 0.05) return true;
    // A joint held off its set-point (by a limit or a contact) stops moving: that is settled
    // too, and the final TCP check decides whether the pose was reached.
    stalled = speed < 0.005 ? stalled + 1 : 0;
    if (stalled >= 100 && error < 2e-2) return true;
    controller_.Step(observer);
    ++steps;
  }
  return false;
}

bool KeyframeExecutor::ActuateGripper(bool open, const robot::StepObserver& observer, int& steps) {
  controller_.SetGripperOpen(open);
  const auto& h = controller_.handles();
  const int budget = static_cast<int>(options_.gripper_budget_s / sim_.timestep());
  int still = 0;
  for (int i = 0; i < budget; ++i) {
    controller_.Step(observer);
    ++steps;
    const double speed = std::abs(sim_.d()->qvel[h.finger_dof[0]]) +
                         std::abs(sim_.d()->qvel[h.finger_dof[1]]);
    const double goal = open ? robot::kFingerOpen : robot::kFingerSqueeze;
    const bool setpoint_done = std::abs(controller_.finger_setpoint() - goal) < 1e-9;
    still = (setpoint_done && speed < 2e-3) ? still + 1 : 0;
    if (still >= 10) return open ? GripperOpen() : true;
  }
  return false;
}

void KeyframeExecutor::Idle(int steps, const robot::StepObserver& observer) {
  for (int i = 0; i < steps; ++i) controller_.Step(observer);
}

ExecutionResult KeyframeExecutor::Execute(const KeyframeAction& action,
                                          const robot::StepObserver& observer) {
  if (auto invalid = CheckAction(action)) return *invalid;
  const auto t0 = Clock::now();
  SyncWorld();
  Path path;
  ExecutionResult result = PlanPath(action, path);
  result.planning_time_s = Seconds(t0);
  if (!result.ok()) return result;
  result.path_kind = path.kind;

  Track(path, observer, result.sim_steps);
  const bool settled = Settle(path.waypoints.back(), observer, result.sim_steps);
  bool gripper_ok = true;
  if (action.gripper_open != controller_.gripper_commanded_open()) {
    gripper_ok = ActuateGripper(action.gripper_open, observer, result.sim_steps);
  }

  const Pose tcp = TcpPose();
  result.position_error = (tcp.position - action.tcp_pose.position).norm();
  result.rotation_error = AngleBetween(tcp.orientation, action.tcp_pose.orientation);
  const bool on_target = result.position_error <= options_.position_tolerance &&
                         result.rotation_error <= options_.rotation_tolerance;
  if (!settled || !gripper_ok || !on_target) {
    result.status = ExecutionStatus::kDidNotSettle;
    result.message = fmt::format(
        "{}{}TCP off target by {:.1f} mm / {:.1f} deg", settled ? "" : "arm did not settle; ",
        gripper_ok ? "" : "gripper did not finish; ", result.position_error * 1e3,
        result.rotation_error * 180 / M_PI);
    if (on_target && settled && !gripper_ok) result.message = "gripper did not finish";
  }
  return result;
}

}  // namespace decobench::motion
