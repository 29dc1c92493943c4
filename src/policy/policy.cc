#include <decobench/policy/policy.h>

namespace decobench::policy {

motion::KeyframeAction ToKeyframeAction(const PolicyAction& action) {
  return {action.tcp_pose, action.gripper_open, action.ignore_collisions, action.mode};
}

PolicyAction FromKeyframeAction(const motion::KeyframeAction& action) {
  PolicyAction a;
  a.tcp_pose = action.tcp_pose;
  a.gripper_open = action.gripper_open;
  a.ignore_collisions = action.ignore_collisions;
  a.mode = action.mode;
  return a;
}

const char* PolicyStatusName(PolicyStatus status) {
  switch (status) {
    case PolicyStatus::kOk:
      return "ok";
    case PolicyStatus::kError:
      return "error";
    case PolicyStatus::kTimeout:
      return "timeout";
    case PolicyStatus::kMalformed:
      return "malformed";
    case PolicyStatus::kDisconnected:
      return "disconnected";
  }
  return "unknown";
}

}  // namespace decobench::policy
