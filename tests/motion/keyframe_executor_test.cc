// The keyframe executor: reaching, refusing, collision safety, gripper and grasping.
#include <decobench/config.h>
#include <decobench/motion/keyframe_executor.h>
#include <gtest/gtest.h>

#include <random>

namespace decobench::motion {
namespace {

using robot::ArmConfig;

std::string Data(const std::string& rel) { return std::string(DECOBENCH_TEST_DATA_DIR) + "/" + rel; }

class ExecutorFixture : public ::testing::Test {
 protected:
  void Load(const std::string& path) {
    model_ = sim::Model::FromFile(path);
    sim_ = std::make_unique<sim::Simulation>(model_);
    sim_->Reset(model_->Id(mjOBJ_KEY, "home"));
    exec_ = std::make_unique<KeyframeExecutor>(*sim_);
    exec_->Idle(100);
  }
  Pose Down() { return exec_->kinematics().ForwardTcp(robot::PandaLimits::Home()); }

  sim::ModelPtr model_;
  std::unique_ptr<sim::Simulation> sim_;
  std::unique_ptr<KeyframeExecutor> exec_;
};

TEST_F(ExecutorFixture, ReachesFiftyRandomReachablePoses) {
  Load(std::string(kAssetDir) + "/scenes/workspace.xml");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  const ArmConfig lo = robot::PandaLimits::Lower(), hi = robot::PandaLimits::Upper();
  int reached = 0, tried = 0;
  while (tried < 50) {
    ArmConfig q;
    for (int i = 0; i < 7; ++i) q[i] = lo[i] + u(rng) * (hi[i] - lo[i]);
    Pose target = exec_->kinematics().ForwardTcp(q);
    // Reachable and in the task workspace: in front of the robot, above the table.
    if (target.position.x() < -0.05 || target.position.z() < 0.85 || target.position.z() > 1.5) continue;
    exec_->collision_world().SyncScene(sim_->d());
    if (exec_->collision_world().InCollision(q)) continue;
    ++tried;
    ExecutionResult r = exec_->Execute({target, true, false, MotionMode::kPlanned});
    EXPECT_TRUE(r.ok()) << tried << ": " << ExecutionStatusName(r.status) << " " << r.message;
    if (r.ok()) {
      ++reached;
      EXPECT_LE(r.position_error, 0.005);
      EXPECT_LE(r.rotation_error, 3.0 * M_PI / 180);
    }
  }
  EXPECT_EQ(reached, 50);
}

// A goal on a joint limit leaves the settled arm a hair beyond it; the next Cartesian line must
// still start (it used to be refused as colliding because its first waypoint was out of bounds).
TEST_F(ExecutorFixture, StartsALineFromAHairBeyondAJointLimit) {
  Load(std::string(kAssetDir) + "/scenes/workspace.xml");
  ArmConfig q = robot::PandaLimits::Home();
  q[6] = robot::PandaLimits::Upper()[6] + 0.002;
  const auto& handles = exec_->controller().handles();
  for (int i = 0; i < 7; ++i) sim_->d()->qpos[handles.arm_qpos[i]] = q[i];
  sim_->Forward();
  exec_->ResetToSimulation();
  ASSERT_GT(handles.ArmQpos(sim_->d())[6], robot::PandaLimits::Upper()[6]);
  // Down (the home pose is near the top of the workspace), the hand's orientation kept.
  Pose down = exec_->TcpPose();
  down.position.z() -= 0.05;
  ExecutionResult r = exec_->Execute({down, true, false, MotionMode::kLinear});
  EXPECT_TRUE(r.ok()) << ExecutionStatusName(r.status) << " " << r.message;
}

TEST_F(ExecutorFixture, RefusesUnreachablePoseWithoutMoving) {
  Load(std::string(kAssetDir) + "/scenes/workspace.xml");
  const double t0 = sim_->time();
  const ArmConfig q0 = exec_->controller().handles().ArmQpos(sim_->d());
  ExecutionResult r = exec_->Execute({{Eigen::Vector3d(1.6, 0.0, 1.0), Down().orientation}});
  EXPECT_EQ(r.status, ExecutionStatus::kUnreachable) << r.message;
  EXPECT_EQ(r.sim_steps, 0);
  EXPECT_EQ(sim_->time(), t0);
  EXPECT_EQ(exec_->controller().handles().ArmQpos(sim_->d()), q0);
}

TEST_F(ExecutorFixture, CollidingGoalIsNeverExecuted) {
  Load(std::string(kAssetDir) + "/scenes/workspace.xml");
  const double t0 = sim_->time();
  for (MotionMode mode : {MotionMode::kAuto, MotionMode::kPlanned, MotionMode::kLinear}) {
    Pose inside_table{Eigen::Vector3d(0.3, 0.0, 0.70), Down().orientation};
    ExecutionResult r = exec_->Execute({inside_table, true, false, mode});
    EXPECT_EQ(r.status, ExecutionStatus::kCollision) << r.message;
    EXPECT_NE(r.message.find("table"), std::string::npos) << r.message;
    EXPECT_EQ(r.sim_steps, 0);
  }
  EXPECT_EQ(sim_->time(), t0);
}

TEST_F(ExecutorFixture, PlannedPathGoesAroundTheWallWithoutTouchingIt) {
  Load(Data("motion/executor_wall.xml"));
  const int wall = model_->GeomId("wall");
  const int robot_root = model_->BodyId("panda_link0");
  int touches = 0;
  auto watch = [&](const sim::Simulation& s) {
    for (int i = 0; i < s.d()->ncon; ++i) {
      const mjContact& c = s.d()->contact[i];
      int other = c.geom1 == wall ? c.geom2 : (c.geom2 == wall ? c.geom1 : -1);
      if (other >= 0 && s.m()->body_rootid[s.m()->geom_bodyid[other]] == robot_root) ++touches;
    }
  };
  Pose left{Eigen::Vector3d(0.35, 0.2, 0.95), Down().orientation};
  Pose right{Eigen::Vector3d(0.35, -0.2, 0.95), Down().orientation};
  ExecutionResult a = exec_->Execute({left}, watch);
  ASSERT_TRUE(a.ok()) << a.message;
  ExecutionResult b = exec_->Execute({right}, watch);
  ASSERT_TRUE(b.ok()) << b.message;
  EXPECT_EQ(b.path_kind, "planned");
  EXPECT_EQ(touches, 0);
  // Ignoring collisions goes straight through: the same move is then executed blindly.
  ExecutionResult c = exec_->Execute({left, true, true, MotionMode::kPlanned}, watch);
  EXPECT_EQ(c.path_kind, "direct");
  EXPECT_GT(touches, 0);
}

TEST_F(ExecutorFixture, InvalidActionsAreRejectedNamingTheField) {
  Load(std::string(kAssetDir) + "/scenes/workspace.xml");
  KeyframeAction nan_position{{Eigen::Vector3d(NAN, 0, 1), Down().orientation}};
  ExecutionResult r1 = exec_->Execute(nan_position);
  EXPECT_EQ(r1.status, ExecutionStatus::kInvalidAction);
  EXPECT_NE(r1.message.find("position"), std::string::npos);
  KeyframeAction scaled{{Eigen::Vector3d(0.3, 0, 1), Eigen::Quaterniond(2, 0, 0, 0)}};
  ExecutionResult r2 = exec_->Execute(scaled);
  EXPECT_EQ(r2.status, ExecutionStatus::kInvalidAction);
  EXPECT_NE(r2.message.find("orientation"), std::string::npos) << r2.message;
  KeyframeAction nan_quat{{Eigen::Vector3d(0.3, 0, 1), Eigen::Quaterniond(NAN, 0, 0, 1)}};
  EXPECT_EQ(exec_->Execute(nan_quat).status, ExecutionStatus::kInvalidAction);
  EXPECT_EQ(r1.sim_steps + r2.sim_steps, 0);
}

TEST_F(ExecutorFixture, PicksUpABlockWithKeyframes) {
  Load(Data("robot/grasp_objects.xml"));
  const int block = model_->BodyId("block");
  Eigen::Vector3d p(sim_->d()->xpos + 3 * block);
  const Eigen::Quaterniond down = Down().orientation;
  const Eigen::Vector3d grasp = p + Eigen::Vector3d(0, 0, 0.004);
  ASSERT_TRUE(exec_->Execute({{grasp + Eigen::Vector3d(0, 0, 0.1), down}, true}).ok());
  ExecutionResult approach = exec_->Execute({{grasp, down}, false});
  ASSERT_TRUE(approach.ok()) << approach.message;
  EXPECT_EQ(approach.path_kind, "linear");
  EXPECT_FALSE(exec_->GripperOpen());
  ASSERT_EQ(exec_->GraspedBodies(), std::vector<int>{block});
  ExecutionResult lift = exec_->Execute({{grasp + Eigen::Vector3d(0, 0, 0.2), down}, false, true});
  ASSERT_TRUE(lift.ok()) << lift.message;
  // A planned move with the block attached to the hand in the collision world.
  ExecutionResult carry = exec_->Execute({{Eigen::Vector3d(0.3, -0.25, 1.0), down}, false, false, MotionMode::kPlanned});
  ASSERT_TRUE(carry.ok()) << carry.message;
  EXPECT_EQ(exec_->collision_world().attached_bodies(), std::vector<int>{block});
  Eigen::Vector3d held(sim_->d()->xpos + 3 * block);
  EXPECT_LT((held - exec_->TcpPose().position).norm(), 0.01);
  ExecutionResult release = exec_->Execute({{Eigen::Vector3d(0.3, -0.25, 1.0), down}, true});
  ASSERT_TRUE(release.ok()) << release.message;
  EXPECT_TRUE(exec_->GripperOpen());
  exec_->Idle(500);
  EXPECT_LT(sim_->d()->xpos[3 * block + 2], 0.78);  // fell back onto the table
}

}  // namespace
}  // namespace decobench::motion
