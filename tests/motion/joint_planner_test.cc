#include <decobench/config.h>
#include <decobench/motion/joint_planner.h>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <filesystem>
#include <random>
#include <string>
#include <vector>

namespace decobench::motion {
namespace {

std::filesystem::path SceneDir() { return std::filesystem::path(kAssetDir) / "scenes"; }

sim::ModelPtr Workspace() {
  static const sim::ModelPtr model = sim::Model::FromFile(SceneDir() / "workspace.xml");
  return model;
}

// The workspace (table, floor, Panda) plus `extra` inside <worldbody>.
sim::ModelPtr WorkspaceWith(const std::string& extra) {
  std::string xml = R"(<mujoco model="motion_test">
  <include file="../common/physics.xml"/>
  <include file="../common/workspace.xml"/>
  <include file="../robot/panda.xml"/>
  <worldbody>)" + extra + R"(</worldbody>
</mujoco>)";
  return sim::Model::FromXmlString(xml, SceneDir(), "motion_test_scene");
}

JointVector Home() {
  JointVector q;
  q << 0, 0.1745, 0, -0.8727, 0, 1.2217, 0.7854;
  return q;
}

JointVector HandInTable() {
  JointVector q;
  q << 0, 0.9, 0, -2.0, 0, 2.9, 0.785;
  return q;
}

// Hand pointing down to the left of the base (y > 0), and its mirror image on the right.
JointVector Left() {
  JointVector q;
  q << 0.8, -0.3, 0, -2.356, 0, 1.571, 0.785;
  return q;
}
JointVector Right() {
  JointVector q = Left();
  q[0] = -0.8;
  return q;
}

struct Pose {
  Eigen::Vector3d pos;
  Eigen::Quaterniond quat;
};

// World pose of the hand with the arm at `q`, computed by MuJoCo.
Pose HandPose(const JointVector& q) {
  sim::ModelPtr model = Workspace();
  const mjModel* m = model->get();
  mjData* d = mj_makeData(m);
  for (int i = 0; i < 7; ++i) d->qpos[i] = q[i];
  mj_kinematics(m, d);
  int b = model->BodyId("panda_hand");
  Pose pose{Eigen::Vector3d(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]),
            Eigen::Quaterniond(d->xquat[4 * b], d->xquat[4 * b + 1], d->xquat[4 * b + 2],
                               d->xquat[4 * b + 3])};
  mj_deleteData(d);
  return pose;
}

std::string BodyAt(const Pose& pose) {
  return fmt::format(R"(pos="{} {} {}" quat="{} {} {} {}")", pose.pos.x(), pose.pos.y(),
                     pose.pos.z(), pose.quat.w(), pose.quat.x(), pose.quat.y(), pose.quat.z());
}

// A closed box (six 2 cm walls) around the hand at `q`: the top wall sits in the 3 cm gap
// between link7 and the hand flange, so the hand at `q` is free but can never get out.
sim::ModelPtr CageAround(const JointVector& q) {
  return WorkspaceWith(fmt::format(R"(
    <body name="cage" {}>
      <geom name="cage_top" type="box" size="0.08 0.15 0.01" pos="0 0 -0.016"/>
      <geom name="cage_bottom" type="box" size="0.08 0.15 0.01" pos="0 0 0.15"/>
      <geom name="cage_px" type="box" size="0.01 0.15 0.093" pos="0.07 0 0.067"/>
      <geom name="cage_nx" type="box" size="0.01 0.15 0.093" pos="-0.07 0 0.067"/>
      <geom name="cage_py" type="box" size="0.08 0.01 0.093" pos="0 0.14 0.067"/>
      <geom name="cage_ny" type="box" size="0.08 0.01 0.093" pos="0 -0.14 0.067"/>
    </body>)",
                                   BodyAt(HandPose(q))));
}

// A 1 cm thick plate exactly where the hand crosses y = 0 when joint 1 sweeps Left() -> Right().
sim::ModelPtr ThinPlate() {
  JointVector middle = Left();
  middle[0] = 0.0;
  Pose hand = HandPose(middle);
  Eigen::Vector3d tcp = hand.pos + hand.quat * Eigen::Vector3d(0, 0, 0.08);
  return WorkspaceWith(fmt::format(R"(
    <body name="plate" pos="{} {} {}">
      <geom name="plate_geom" type="box" size="0.06 0.005 0.06"/>
    </body>)",
                                   tcp.x(), tcp.y(), tcp.z()));
}

// A pillar and a shelf on the table between the two sides of the workspace.
sim::ModelPtr Cluttered() {
  return WorkspaceWith(R"(
    <body name="pillar" pos="0.3 0 1.0">
      <geom name="pillar_geom" type="box" size="0.05 0.05 0.25"/>
    </body>
    <body name="shelf" pos="0.35 0.0 1.3">
      <geom name="shelf_geom" type="box" size="0.25 0.35 0.01"/>
    </body>)");
}

JointVector RandomFree(const CollisionWorld& world, std::mt19937_64& rng) {
  while (true) {
    JointVector q;
    for (int i = 0; i < 7; ++i) {
      q[i] = std::uniform_real_distribution<double>(world.lower_limits()[i],
                                                    world.upper_limits()[i])(rng);
    }
    if (!world.InCollision(q)) return q;
  }
}

// Every waypoint free, every segment free at 2 mm resolution, exact endpoints.
void ExpectValidPath(const CollisionWorld& world, const PlanResult& result,
                     const JointVector& start, const JointVector& goal) {
  ASSERT_EQ(result.status, PlanStatus::kSolved) << result.message;
  ASSERT_GE(result.waypoints.size(), 2u);
  EXPECT_TRUE(result.waypoints.front() == start);
  EXPECT_TRUE(result.waypoints.back() == goal);
  JointPlanner fine(world, {.max_step_m = 0.002});
  for (size_t i = 0; i < result.waypoints.size(); ++i) {
    EXPECT_FALSE(world.InCollision(result.waypoints[i]))
        << "waypoint " << i << ": " << world.CheckCollision(result.waypoints[i]).Describe();
    if (i > 0) {
      EXPECT_TRUE(fine.SegmentValid(result.waypoints[i - 1], result.waypoints[i]))
          << "segment " << i - 1 << " -> " << i;
    }
  }
}

TEST(JointPlannerTest, StraightSegmentWhenFree) {
  CollisionWorld world(Workspace());
  JointPlanner planner(world);
  PlanResult result = planner.Plan(Home(), Left());
  ExpectValidPath(world, result, Home(), Left());
  EXPECT_EQ(result.waypoints.size(), 2u) << result.message;
  EXPECT_GT(result.planning_time_s, 0.0);
}

TEST(JointPlannerTest, SolvesRandomPairsInTheWorkspace) {
  CollisionWorld world(Workspace());
  JointPlanner planner(world);
  std::mt19937_64 rng(42);
  int searched = 0;
  for (int k = 0; k < 8; ++k) {
    JointVector a = RandomFree(world, rng), b = RandomFree(world, rng);
    searched += !planner.SegmentValid(a, b);
    PlanResult result = planner.Plan(a, b, {.timeout_s = 5.0, .seed = 3});
    ExpectValidPath(world, result, a, b);
  }
  // Make sure RRT-Connect itself ran at least once (pairs with a blocked straight line).
  for (int k = 0; k < 200 && searched < 3; ++k) {
    JointVector a = RandomFree(world, rng), b = RandomFree(world, rng);
    if (planner.SegmentValid(a, b)) continue;
    ++searched;
    PlanResult result = planner.Plan(a, b, {.timeout_s = 5.0, .seed = 3});
    ExpectValidPath(world, result, a, b);
    EXPECT_EQ(result.message.find("straight"), std::string::npos) << result.message;
  }
  EXPECT_GE(searched, 3);
}

TEST(JointPlannerTest, SolvesAroundClutter) {
  CollisionWorld world(Cluttered());
  JointPlanner planner(world);
  ASSERT_FALSE(world.InCollision(Left())) << world.CheckCollision(Left()).Describe();
  ASSERT_FALSE(world.InCollision(Right())) << world.CheckCollision(Right()).Describe();
  std::mt19937_64 rng(9);
  for (int k = 0; k < 5; ++k) {
    JointVector a = RandomFree(world, rng), b = RandomFree(world, rng);
    PlanResult result = planner.Plan(a, b, {.timeout_s = 5.0, .seed = 11});
    ExpectValidPath(world, result, a, b);
  }
}

TEST(JointPlannerTest, ThinObstacleIsNotSkipped) {
  CollisionWorld world(ThinPlate());
  JointPlanner planner(world);
  ASSERT_FALSE(world.InCollision(Left())) << world.CheckCollision(Left()).Describe();
  ASSERT_FALSE(world.InCollision(Right())) << world.CheckCollision(Right()).Describe();
  JointVector middle = Left();
  middle[0] = 0.0;
  ASSERT_TRUE(world.InCollision(middle));
  EXPECT_FALSE(planner.SegmentValid(Left(), Right()));
  // At least one check per centimetre of TCP travel (the TCP moves on a circle about joint 1).
  Pose hand = HandPose(Left());
  Eigen::Vector3d tcp = hand.pos + hand.quat * Eigen::Vector3d(0, 0, 0.1034);
  double tcp_travel = (Left()[0] - Right()[0]) * Eigen::Vector2d(tcp.x() + 0.3, tcp.y()).norm();
  EXPECT_GE(planner.SegmentSteps(Left(), Right()), tcp_travel / 0.01);
  PlanResult result = planner.Plan(Left(), Right(), {.timeout_s = 5.0});
  ExpectValidPath(world, result, Left(), Right());
  EXPECT_GT(result.waypoints.size(), 2u);
}

TEST(JointPlannerTest, StartInCollision) {
  CollisionWorld world(Workspace());
  JointPlanner planner(world);
  PlanResult result = planner.Plan(HandInTable(), Home());
  EXPECT_EQ(result.status, PlanStatus::kInvalidStart) << result.message;
  EXPECT_NE(result.message.find("table_top"), std::string::npos) << result.message;
  EXPECT_TRUE(result.waypoints.empty());
}

TEST(JointPlannerTest, GoalInCollision) {
  CollisionWorld world(Workspace());
  JointPlanner planner(world);
  PlanResult result = planner.Plan(Home(), HandInTable());
  EXPECT_EQ(result.status, PlanStatus::kInvalidGoal) << result.message;
  EXPECT_NE(result.message.find("table_top"), std::string::npos) << result.message;
  EXPECT_STREQ(PlanStatusName(result.status), "kInvalidGoal");
}

TEST(JointPlannerTest, OutOfBounds) {
  CollisionWorld world(Workspace());
  JointPlanner planner(world);
  JointVector goal = Home();
  goal[3] = 0.3;  // joint 4 must stay below -0.0698
  PlanResult result = planner.Plan(Home(), goal);
  EXPECT_EQ(result.status, PlanStatus::kOutOfBounds) << result.message;
  EXPECT_NE(result.message.find("panda_joint4"), std::string::npos) << result.message;

  JointVector nan_start = Home();
  nan_start[0] = std::nan("");
  EXPECT_EQ(planner.Plan(nan_start, Home()).status, PlanStatus::kOutOfBounds);

  // Within the tolerance the exact start is kept.
  JointVector start = Left();
  start[3] = -0.0698 + 5e-4;
  start[1] = 0.3;
  ASSERT_FALSE(world.InCollision(start));
  PlanResult tolerated = planner.Plan(start, Home());
  ASSERT_EQ(tolerated.status, PlanStatus::kSolved) << tolerated.message;
  EXPECT_TRUE(tolerated.waypoints.front() == start);
  EXPECT_TRUE(tolerated.waypoints.back() == Home());
  EXPECT_FALSE(planner.SegmentValid(start, Home()));  // SegmentValid has no tolerance
}

TEST(JointPlannerTest, EnclosedGoalTimesOut) {
  CollisionWorld world(CageAround(Left()));
  JointPlanner planner(world);
  ASSERT_FALSE(world.InCollision(Left())) << world.CheckCollision(Left()).Describe();
  ASSERT_FALSE(world.InCollision(Home())) << world.CheckCollision(Home()).Describe();
  const double timeout = 0.05;
  PlanResult result = planner.Plan(Home(), Left(), {.timeout_s = timeout});
  EXPECT_EQ(result.status, PlanStatus::kTimeout) << result.message;
  EXPECT_TRUE(result.waypoints.empty());
  // Only a guard against hangs; the deadline itself is honoured to well under a millisecond.
  EXPECT_LT(result.planning_time_s, timeout + 2.0);
  // Zero budget: still a clean timeout.
  EXPECT_EQ(planner.Plan(Home(), Left(), {.timeout_s = 0.0}).status, PlanStatus::kTimeout);
  EXPECT_THROW(planner.Plan(Home(), Left(), {.timeout_s = -1.0}), std::invalid_argument);
}

TEST(JointPlannerTest, CheckBudgetEndsTheSearchAtTheSameCountEveryRun) {
  CollisionWorld world(CageAround(Left()));
  JointPlanner planner(world);
  const PlanResult first = planner.Plan(Home(), Left(), {.timeout_s = 60.0, .max_checks = 3000});
  EXPECT_EQ(first.status, PlanStatus::kTimeout) << first.message;
  EXPECT_NE(first.message.find("within 3000 state checks"), std::string::npos) << first.message;
  const PlanResult second = planner.Plan(Home(), Left(), {.timeout_s = 60.0, .max_checks = 3000});
  EXPECT_EQ(second.message, first.message);
  EXPECT_LT(first.planning_time_s, 60.0);
}

TEST(JointPlannerTest, SameSeedSamePath) {
  CollisionWorld world(Cluttered());
  JointPlanner planner(world);
  std::mt19937_64 rng(5);
  int compared = 0;
  for (int k = 0; k < 100 && compared < 3; ++k) {
    JointVector a = RandomFree(world, rng), b = RandomFree(world, rng);
    if (planner.SegmentValid(a, b)) continue;
    ++compared;
    PlanResult first = planner.Plan(a, b, {.timeout_s = 10.0, .seed = 1234});
    PlanResult second = planner.Plan(a, b, {.timeout_s = 10.0, .seed = 1234});
    ASSERT_EQ(first.status, PlanStatus::kSolved) << first.message;
    ASSERT_EQ(second.status, PlanStatus::kSolved) << second.message;
    ASSERT_EQ(first.waypoints.size(), second.waypoints.size());
    for (size_t i = 0; i < first.waypoints.size(); ++i) {
      EXPECT_TRUE(first.waypoints[i] == second.waypoints[i]) << "waypoint " << i;
    }
    // A fresh world and planner give the same answer too (no hidden global RNG state).
    CollisionWorld other_world(Cluttered());
    JointPlanner other(other_world);
    PlanResult third = other.Plan(a, b, {.timeout_s = 10.0, .seed = 1234});
    ASSERT_EQ(third.waypoints.size(), first.waypoints.size());
    for (size_t i = 0; i < first.waypoints.size(); ++i) {
      EXPECT_TRUE(first.waypoints[i] == third.waypoints[i]) << "waypoint " << i;
    }
  }
  EXPECT_EQ(compared, 3);
}

TEST(JointPlannerTest, PlansWithAnAttachedObject) {
  sim::ModelPtr model = WorkspaceWith(R"(
    <body name="grasped" pos="0.3 -0.4 0.8">
      <freejoint name="grasped_joint"/>
      <geom name="grasped_geom" type="box" size="0.02 0.02 0.08" mass="0.1"/>
    </body>
    <body name="pillar" pos="0.3 0 1.0">
      <geom name="pillar_geom" type="box" size="0.05 0.05 0.25"/>
    </body>)");
  const mjModel* m = model->get();
  CollisionWorld world(model);
  mjData* d = mj_makeData(m);
  for (int i = 0; i < 7; ++i) d->qpos[i] = Home()[i];
  d->qpos[7] = d->qpos[8] = 0.04;
  Pose hand = HandPose(Home());
  Eigen::Vector3d center = hand.pos + hand.quat * Eigen::Vector3d(0, 0, 0.18);
  int adr = m->jnt_qposadr[model->JointId("grasped_joint")];
  for (int i = 0; i < 3; ++i) d->qpos[adr + i] = center[i];
  d->qpos[adr + 3] = hand.quat.w();
  d->qpos[adr + 4] = hand.quat.x();
  d->qpos[adr + 5] = hand.quat.y();
  d->qpos[adr + 6] = hand.quat.z();
  world.SyncScene(d);
  mj_deleteData(d);
  world.AttachBody("grasped");
  JointPlanner planner(world);
  PlanResult result = planner.Plan(Home(), Left(), {.timeout_s = 5.0});
  ExpectValidPath(world, result, Home(), Left());
  PlanResult back = planner.Plan(Left(), Right(), {.timeout_s = 5.0});
  ExpectValidPath(world, back, Left(), Right());
}

TEST(JointPlannerTest, PathValid) {
  CollisionWorld world(Workspace());
  JointPlanner planner(world);
  EXPECT_TRUE(planner.PathValid({Home()}));
  EXPECT_TRUE(planner.PathValid({Home(), Left(), Home()}));
  EXPECT_FALSE(planner.PathValid({Home(), HandInTable()}));
  EXPECT_FALSE(planner.PathValid({}));
  EXPECT_TRUE(planner.StateValid(Home()));
  EXPECT_FALSE(planner.StateValid(HandInTable()));
  EXPECT_THROW(JointPlanner(world, {.max_step_m = 0.0}), std::invalid_argument);
}

}  // namespace
}  // namespace decobench::motion
