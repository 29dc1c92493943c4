// The skill monitor: complete only after the interaction cycle and at the goal pose.
#include <decobench/eval/skill_monitor.h>
#include <gtest/gtest.h>

namespace decobench::eval {
namespace {

Pose At(double x) { return Pose{Eigen::Vector3d(x, 0, 1), Eigen::Quaterniond::Identity()}; }

TEST(SkillMonitorTest, FullInteractionNeedsOpenClosedOpenAndTheGoal) {
  SkillMonitor monitor({}, /*gripper_open=*/true);
  monitor.SetGoal(At(0.5));
  monitor.Observe(true, At(0.3));
  EXPECT_FALSE(monitor.Complete());
  monitor.Observe(false, At(0.4));  // grasp
  EXPECT_FALSE(monitor.Complete());
  EXPECT_NE(monitor.Pending().find("1 of 2"), std::string::npos) << monitor.Pending();
  monitor.Observe(true, At(0.4));  // release, but not yet at the goal
  EXPECT_EQ(monitor.gripper_changes(), 2);
  EXPECT_FALSE(monitor.Complete());
  EXPECT_NE(monitor.Pending().find("cm"), std::string::npos) << monitor.Pending();
  monitor.Observe(true, At(0.49));  // retreat to within 3 cm
  EXPECT_TRUE(monitor.Complete());
}

TEST(SkillMonitorTest, HalfInteractionNeedsOneChange) {
  MonitorOptions half;
  half.required_gripper_changes = 1;
  SkillMonitor monitor(half, true);
  monitor.Observe(true, At(0.0));
  EXPECT_FALSE(monitor.Complete());
  monitor.Observe(false, At(0.0));
  EXPECT_TRUE(monitor.Complete()) << "no goal pose: the cycle alone decides";
}

TEST(SkillMonitorTest, OrientationCountsToo) {
  SkillMonitor monitor({}, false);
  Pose goal = At(0.2);
  monitor.SetGoal(goal);
  monitor.Observe(true, At(0.2));
  monitor.Observe(false, At(0.2));
  Pose turned = goal;
  turned.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()));
  monitor.Observe(false, turned);
  EXPECT_FALSE(monitor.Complete()) << "0.6 rad from the goal orientation";
  monitor.Observe(false, goal);
  EXPECT_TRUE(monitor.Complete());
}

TEST(SkillMonitorTest, TheGripperTurnedHalfATurnIsTheSameGrasp) {
  SkillMonitor monitor({}, true);
  Pose goal = At(0.2);
  monitor.SetGoal(goal);
  monitor.Observe(false, At(0.2));
  Pose flipped = goal;
  flipped.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI - 0.1, Eigen::Vector3d::UnitZ()));
  monitor.Observe(true, flipped);
  EXPECT_TRUE(monitor.Complete()) << "0.1 rad from the goal turned by pi about the approach axis";
  Pose tilted = goal;
  tilted.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()));
  monitor.Observe(true, tilted);
  EXPECT_FALSE(monitor.Complete()) << "upside down is not the same grasp";
}

}  // namespace
}  // namespace decobench::eval
