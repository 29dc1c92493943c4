// The model-agnostic policy interface: an observation and the current skill's instruction in, the
// next keyframe action out (as RLBench keyframe policies such as RVT-2, 3DDA and ARP act). The
// evaluator executes actions with motion::KeyframeExecutor. Implementations may run in-process
// (oracle) or behind a connection (remote models), so the interface carries everything by value.
#pragma once

#include <decobench/motion/keyframe_executor.h>
#include <decobench/policy/observation.h>
#include <decobench/sim/pose.h>

#include <optional>
#include <string>

namespace decobench::policy {

// One keyframe action.
struct PolicyAction {
  Pose tcp_pose;                   // target TCP pose, world frame
  bool gripper_open = true;        // gripper state to reach after the move
  bool ignore_collisions = false;  // the move may touch the scene (contact-rich moves)
  // How the executor moves there. Learned policies leave kAuto; the scripted skills (and so the
  // oracle) also use kLinear for contact moves and kPlanned for long carries.
  motion::MotionMode mode = motion::MotionMode::kAuto;
  // The policy's prediction of where the current skill ends (its last keyframe), if it makes one.
  std::optional<Pose> goal_pose;
};

// The executor's action for a policy action (goal_pose is not part of it).
motion::KeyframeAction ToKeyframeAction(const PolicyAction& action);
// A policy action from an executor action (no goal pose).
PolicyAction FromKeyframeAction(const motion::KeyframeAction& action);

enum class PolicyStatus {
  kOk,            // `action` is valid
  kError,         // the policy could not produce an action (detail says why)
  kTimeout,       // a remote policy did not answer within its budget
  kMalformed,     // a remote policy answered something that is not an action
  kDisconnected,  // a remote policy's connection is gone
};
// "ok", "error", "timeout", "malformed", "disconnected".
const char* PolicyStatusName(PolicyStatus status);

struct PolicyReply {
  PolicyStatus status = PolicyStatus::kOk;
  PolicyAction action;  // meaningful only when status is kOk
  std::string detail;   // why, for failures; optional note otherwise
  bool ok() const { return status == PolicyStatus::kOk; }
};

// A keyframe policy. Call ResetEpisode() before each episode, ResetSkill() before each skill (or
// once with the whole instruction when DeCo is off), then Act() once per keyframe.
class Policy {
 public:
  virtual ~Policy() = default;
  // Forgets everything about the previous episode (default: nothing to forget).
  virtual void ResetEpisode() {}
  // Starts conditioning on `instruction` (an atomic instruction, or the long-horizon one).
  virtual void ResetSkill(const std::string& instruction) = 0;
  // The next keyframe action for the current instruction given `observation`.
  virtual PolicyReply Act(const Observation& observation) = 0;
  // A short name for logs and result tables ("oracle", "rvt2", ...).
  virtual std::string Name() const = 0;
  // False when Act() never looks at the camera images: the evaluator then skips rendering them.
  virtual bool UsesImages() const { return true; }
};

}  // namespace decobench::policy
