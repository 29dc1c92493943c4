// Observations: proprioception matches the robot, the four cameras are rendered, capturing does
// not change the simulation, and fused point clouds drop excluded bodies.
#include <decobench/config.h>
#include <decobench/motion/keyframe_executor.h>
#include <decobench/policy/observation.h>
#include <decobench/policy/policy.h>
#include <decobench/task/task_spec.h>
#include <gtest/gtest.h>

namespace decobench::policy {
namespace {

struct DrawerScene {
  DrawerScene()
      : registry(task::TaskRegistry::Load(kTaskDir)),
        model(task::LoadSceneModel(registry.Get("put_in_opened_drawer"), kAssetDir)),
        bound(registry.Get("put_in_opened_drawer"), model),
        sim(model) {
    bound.ApplyInitialState(sim, 0, 5);
  }
  task::TaskRegistry registry;
  sim::ModelPtr model;
  task::BoundTask bound;
  sim::Simulation sim;
};

TEST(GripperOpenFromAmountTest, RlbenchThreshold) {
  EXPECT_TRUE(GripperOpenFromAmount(robot::kFingerOpen));
  EXPECT_TRUE(GripperOpenFromAmount(0.91 * robot::kFingerOpen));
  EXPECT_FALSE(GripperOpenFromAmount(0.9 * robot::kFingerOpen));
  EXPECT_FALSE(GripperOpenFromAmount(0.0));
}

TEST(ObservationSourceTest, ProprioceptionMatchesTheRobotAndCamerasAreRendered) {
  DrawerScene scene;
  render::Renderer renderer(scene.model);
  motion::KeyframeExecutor executor(scene.sim);
  ObservationSource source(scene.sim, &renderer);
  const Observation obs = source.Capture();
  EXPECT_EQ(obs.CameraNames(),
            (std::vector<std::string>{"front", "left_shoulder", "right_shoulder", "wrist"}));
  for (const render::CameraFrame& f : obs.cameras) {
    EXPECT_EQ(f.width, 128);
    EXPECT_EQ(f.height, 128);
    EXPECT_EQ(f.rgb.size(), 128u * 128u * 3u);
    EXPECT_EQ(f.depth.size(), 128u * 128u);
    EXPECT_EQ(f.segmentation.size(), 128u * 128u);
  }
  ASSERT_NE(obs.Camera("wrist"), nullptr);
  EXPECT_EQ(obs.Camera("overhead"), nullptr);
  EXPECT_LT((obs.tcp_pose.position - executor.TcpPose().position).norm(), 1e-9);
  EXPECT_TRUE(obs.gripper_open);
  EXPECT_NEAR(obs.gripper_open_amount, robot::kFingerOpen, 2e-3);
  const robot::ArmConfig q = executor.controller().handles().ArmQpos(scene.sim.d());
  for (int i = 0; i < robot::kArmDof; ++i) EXPECT_EQ(obs.joint_positions[i], q[i]);
  EXPECT_EQ(obs.time, scene.sim.time());

  ObservationSource blind(scene.sim, nullptr);
  EXPECT_TRUE(blind.Capture().cameras.empty());
}

TEST(ObservationSourceTest, CapturingDoesNotChangeTheSimulation) {
  DrawerScene a, b;
  motion::KeyframeExecutor ea(a.sim), eb(b.sim);
  ObservationSource source(a.sim, nullptr);
  const motion::KeyframeAction move{
      {ea.TcpPose().position + Eigen::Vector3d(0.05, 0.0, -0.05), ea.TcpPose().orientation}, false};
  int captures = 0;
  ea.Execute(move, [&](const sim::Simulation&) {
    source.Capture();
    ++captures;
  });
  eb.Execute(move);
  EXPECT_GT(captures, 100);
  EXPECT_EQ(a.sim.SaveState(), b.sim.SaveState());
}

TEST(FusePointCloudsTest, FusesEveryCameraAndDropsExcludedBodies) {
  DrawerScene scene;
  render::Renderer renderer(scene.model);
  ObservationSource source(scene.sim, &renderer);
  const Observation obs = source.Capture();
  const mjModel* m = scene.sim.m();

  const FusedPointCloud all = FusePointClouds(obs, nullptr);
  int expected = 0;
  for (const auto& f : obs.cameras) expected += render::WorldPointCloud(f).size();
  EXPECT_EQ(all.size(), expected);
  ASSERT_EQ(all.cameras.size(), static_cast<size_t>(all.size()));

  const int base = scene.model->BodyId("panda_link0");
  const FusedPointCloud no_robot = FusePointClouds(obs, m, {{}, {base}});
  EXPECT_LT(no_robot.size(), all.size());
  const int hand = scene.model->BodyId("panda_hand");
  int robot_points = 0;
  for (int32_t g : no_robot.geom_ids) {
    if (g < 0) continue;
    for (int b = m->geom_bodyid[g]; b > 0; b = m->body_parentid[b]) {
      if (b == base || b == hand) ++robot_points;
    }
  }
  EXPECT_EQ(robot_points, 0);

  const int block_geom = scene.model->GeomId("block_a_geom");
  int block_points = 0;
  for (int32_t g : all.geom_ids) block_points += g == block_geom;
  EXPECT_GT(block_points, 0);
  const FusedPointCloud no_block = FusePointClouds(obs, m, {{block_geom}, {}});
  EXPECT_EQ(no_block.size(), all.size() - block_points);

  PointCloudFilter crop;
  crop.crop = Eigen::AlignedBox3f(Eigen::Vector3f(-1, -1, 0.76f), Eigen::Vector3f(2, 2, 3));
  const FusedPointCloud above = FusePointClouds(obs, nullptr, crop);
  EXPECT_GT(above.size(), 0);
  EXPECT_GE(above.points.row(2).minCoeff(), 0.76f);

  EXPECT_THROW(FusePointClouds(obs, nullptr, {{block_geom}, {}}), std::invalid_argument);
}

TEST(PolicyActionTest, ConvertsToAndFromExecutorActions) {
  motion::KeyframeAction k{{Eigen::Vector3d(0.4, 0.1, 0.9), Eigen::Quaterniond(0, 1, 0, 0)},
                           false,
                           true,
                           motion::MotionMode::kLinear};
  const PolicyAction a = FromKeyframeAction(k);
  EXPECT_FALSE(a.goal_pose.has_value());
  const motion::KeyframeAction back = ToKeyframeAction(a);
  EXPECT_TRUE(back.tcp_pose.position.isApprox(k.tcp_pose.position));
  EXPECT_EQ(back.gripper_open, false);
  EXPECT_EQ(back.ignore_collisions, true);
  EXPECT_EQ(back.mode, motion::MotionMode::kLinear);
}

}  // namespace
}  // namespace decobench::policy
