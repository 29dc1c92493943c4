#include <decobench/eval/skill_monitor.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace decobench::eval {
namespace {

// The parallel gripper is the same grasp turned half a turn about its approach (z) axis.
double GripperAngle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Quaterniond flipped = b * Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()));
  return std::min(AngleBetween(a, b), AngleBetween(a, flipped));
}

}  // namespace

SkillMonitor::SkillMonitor(const MonitorOptions& options, bool gripper_open)
    : options_(options), open_(gripper_open) {}

void SkillMonitor::Observe(bool gripper_open, const Pose& tcp) {
  if (gripper_open != open_) ++changes_;
  open_ = gripper_open;
  last_tcp_ = tcp;
}

bool SkillMonitor::Complete() const {
  if (changes_ < options_.required_gripper_changes) return false;
  if (!goal_) return true;
  if (!last_tcp_) return false;
  return (last_tcp_->position - goal_->position).norm() <= options_.position_tolerance &&
         GripperAngle(last_tcp_->orientation, goal_->orientation) <=
             options_.rotation_tolerance;
}

std::string SkillMonitor::Pending() const {
  if (changes_ < options_.required_gripper_changes) {
    return fmt::format("gripper changed {} of {} times", changes_,
                       options_.required_gripper_changes);
  }
  if (goal_ && last_tcp_) {
    return fmt::format("TCP {:.1f} cm / {:.0f} deg from the goal pose",
                       100 * (last_tcp_->position - goal_->position).norm(),
                       GripperAngle(last_tcp_->orientation, goal_->orientation) * 180 / M_PI);
  }
  return goal_ ? "no keyframe executed yet" : "complete";
}

}  // namespace decobench::eval
