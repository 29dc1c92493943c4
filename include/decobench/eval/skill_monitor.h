// DeCo's skill monitor: a skill is complete when its gripper interaction is finished (a full
// open → closed → open cycle, or one change for half interactions) and the TCP has reached the
// skill's goal pose within tolerance.
#pragma once

#include <decobench/sim/pose.h>

#include <optional>
#include <string>

namespace decobench::eval {

struct MonitorOptions {
  int required_gripper_changes = 2;  // 2: full interaction (open→closed→open); 1: half
  double position_tolerance = 0.03;  // metres between the TCP and the goal pose
  double rotation_tolerance = 0.35;  // radians (about 20°)
};

class SkillMonitor {
 public:
  // Starts monitoring a skill whose first observed gripper state is `gripper_open`.
  SkillMonitor(const MonitorOptions& options, bool gripper_open);
  // Sets (or replaces) the goal pose the skill must reach; without one only the cycle counts.
  void SetGoal(const Pose& goal) { goal_ = goal; }
  // Records the state after an executed keyframe.
  void Observe(bool gripper_open, const Pose& tcp);
  // Gripper open/closed changes seen since the skill started.
  int gripper_changes() const { return changes_; }
  // True once the interaction cycle is finished and the last TCP pose is at the goal.
  bool Complete() const;
  // Why the skill is not complete yet ("gripper changed 1 of 2 times", "TCP 5.2 cm from goal").
  std::string Pending() const;
  const std::optional<Pose>& goal() const { return goal_; }

 private:
  MonitorOptions options_;
  bool open_;
  int changes_ = 0;
  std::optional<Pose> goal_;
  std::optional<Pose> last_tcp_;
};

}  // namespace decobench::eval
