// Manipulation primitives shared by the scripted skills: grasp orientations, keyframe runner,
// pick and place of free bodies, frames of scene fixtures.
#pragma once

#include <decobench/demo/skill.h>
#include <decobench/sim/pose.h>

#include <optional>
#include <string>

namespace decobench::demo {

// Top-down gripper orientation whose finger axis points along `yaw` (radians about world z),
// choosing yaw or yaw + pi, whichever keeps joint 7 closest to home. `tilt` (radians) leans the
// approach axis forward, away from the robot, about the finger axis: far objects need it.
Eigen::Quaterniond TopDown(double yaw, double tilt = 0.0);

// World pose of a body / site from the current kinematics.
Pose BodyPose(const sim::Simulation& sim, const std::string& body);
Pose SitePose(const sim::Simulation& sim, const std::string& site);
// Yaw (about world z) of a pose's x axis.
double Yaw(const Pose& pose);
// Half-height of a free body's first geom (box/sphere/capsule/cylinder), for grasp heights.
double HalfHeight(const sim::Simulation& sim, const std::string& body);
// Height of a free body's origin above its lowest point (what a resting place must add).
double RestHeight(const sim::Simulation& sim, const std::string& body);

// True when no free body other than `except` has its origin within `radius` of `point` (xy).
bool ClearOfFreeBodies(const sim::Simulation& sim, const Eigen::Vector3d& point, double radius,
                       const std::string& except);

// Runs skill keyframes in order, stopping at the first failure; reports through ctx.on_keyframe.
class KeyframeRunner {
 public:
  explicit KeyframeRunner(SkillContext& ctx) : ctx_(ctx) {}
  // Executes one keyframe; returns false (and remembers why) when it failed.
  bool Run(const std::string& label, const motion::KeyframeAction& action);
  // The accumulated result.
  SkillResult Result() const { return result_; }

 private:
  SkillContext& ctx_;
  SkillResult result_{.ok = true};
};

// Picks up free body `body` top-down (pre-grasp above, descend, close, lift by `lift`). Among the
// body's equivalent grasps, the finger axis nearest `preferred_yaw` is used (default: nearest the
// home pose's); in confined spaces pass the direction along which the hand has room.
bool Pick(KeyframeRunner& run, SkillContext& ctx, const std::string& body, double lift = 0.12,
          std::optional<double> preferred_yaw = std::nullopt);
// Places the held body so that its centre ends at `target` (world), releases and retreats up.
bool PlaceAt(KeyframeRunner& run, SkillContext& ctx, const std::string& body,
             const Eigen::Vector3d& target, double yaw, double approach_height = 0.12);

}  // namespace decobench::demo
