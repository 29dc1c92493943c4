// Spatially-aware skill chaining: the greedy path around obstacles, K = 0 / K = 6, orientation
// interpolation, path smoothing and resampling, determinism, and a transition in the real drawer
// scene (rendered cameras -> fused cloud -> cost map -> chaining poses -> keyframe executor).
#include <decobench/config.h>
#include <decobench/deco/chaining.h>
#include <decobench/demo/primitives.h>
#include <decobench/render/renderer.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

namespace decobench::deco {
namespace {

const Eigen::Quaterniond kDown(0, 1, 0, 0);  // tool z pointing down

// A wall of points at x = 0.3 m across the default workspace: |y| <= 0.25, z from the bottom of
// the box to 1.34 m, 5 mm apart.
std::vector<Eigen::Vector3f> WallPoints() {
  std::vector<Eigen::Vector3f> points;
  for (double y = -0.25; y <= 0.25 + 1e-9; y += 0.005)
    for (double z = 0.74; z <= 1.34 + 1e-9; z += 0.005) points.emplace_back(0.3f, y, z);
  return points;
}

Eigen::Matrix3Xf Matrix(const std::vector<Eigen::Vector3f>& list) {
  Eigen::Matrix3Xf m(3, list.size());
  for (size_t i = 0; i < list.size(); ++i) m.col(i) = list[i];
  return m;
}

// Options for the synthetic scenes, which ignore the Panda's reach.
ChainingOptions Synthetic() {
  ChainingOptions o;
  o.reach.enabled = false;
  return o;
}

double DistanceToCloud(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3f>& cloud) {
  double best = INFINITY;
  for (const auto& q : cloud) best = std::min(best, (p - q.cast<double>()).norm());
  return best;
}

class WallTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    map_ = new CostMap();
    wall_ = new std::vector<Eigen::Vector3f>(WallPoints());
    map_->SetObstacles(Matrix(*wall_));
  }
  static void TearDownTestSuite() {
    delete map_;
    delete wall_;
  }
  const Pose from_{Eigen::Vector3d(0.05, 0.0, 1.0), kDown};
  const Pose to_{Eigen::Vector3d(0.55, 0.0, 1.0),
                 kDown* Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()))};
  static CostMap* map_;
  static std::vector<Eigen::Vector3f>* wall_;
};
CostMap* WallTest::map_ = nullptr;
std::vector<Eigen::Vector3f>* WallTest::wall_ = nullptr;

// Checks that a plan reached the target around `cloud` (a wall in the plane x = 0.3 with
// |y| <= half_width and z <= top), keeping the clearance, with K poses in low-cost voxels.
void ExpectAroundAtClearance(const ChainingPlan& plan, CostMap& map, const Pose& from,
                             const Pose& to, const std::vector<Eigen::Vector3f>& cloud,
                             double half_width, double top) {
  ASSERT_TRUE(plan.ok()) << plan.message;
  EXPECT_EQ(plan.voxel_path.front(), map.grid().VoxelOf(from.position));
  EXPECT_EQ(plan.voxel_path.back(), map.grid().VoxelOf(to.position));
  EXPECT_TRUE(plan.path.front().isApprox(from.position));
  EXPECT_TRUE(plan.path.back().isApprox(to.position));
  // Every voxel of the path and every chaining pose keeps the 2 cm clearance from the points.
  for (const VoxelIndex& v : plan.voxel_path) {
    EXPECT_GE(DistanceToCloud(map.grid().Centre(v), cloud), 0.02) << v.transpose();
  }
  ASSERT_EQ(plan.poses.size(), 6u);
  for (const Pose& pose : plan.poses) {
    EXPECT_GE(DistanceToCloud(pose.position, cloud), 0.02) << pose.ToString();
  }
  // It crossed the wall's plane around it: over the top or past a side.
  int crossings = 0;
  for (size_t i = 1; i < plan.path.size(); ++i) {
    const Eigen::Vector3d& a = plan.path[i - 1];
    const Eigen::Vector3d& b = plan.path[i];
    if ((a.x() - 0.3) * (b.x() - 0.3) <= 0) {
      ++crossings;
      EXPECT_TRUE(b.z() > top + 0.02 || std::abs(b.y()) > half_width + 0.02)
          << "crossed the wall plane at " << b.transpose();
    }
  }
  EXPECT_GE(crossings, 1);
  // The chaining poses lie in low-cost voxels: cheaper than where the straight line meets the
  // wall, and in the cheaper half of the map.
  const VoxelIndex crossing = *map.grid().VoxelOf({0.3, 0.0, 1.0});
  std::vector<float> cost = map.CostGrid();
  std::nth_element(cost.begin(), cost.begin() + cost.size() / 2, cost.end());
  const float median = cost[cost.size() / 2];
  for (const Pose& pose : plan.poses) {
    const VoxelIndex v = *map.grid().VoxelOf(pose.position);
    EXPECT_LT(map.Cost(v), map.Cost(crossing)) << pose.ToString();
    EXPECT_LT(map.Cost(v), median) << pose.ToString();
  }
}

TEST_F(WallTest, GreedyDescentGetsStuckBeforeALargeWallAndTheSearchGoesAround) {
  ChainingOptions options = Synthetic();
  // VoxPoser's greedy descent alone fills the wide basin in front of the wall.
  map_->SetTargets({to_.position});
  const VoxelPath greedy = GreedyDescent(*map_, from_, to_, options);
  EXPECT_FALSE(greedy.reached);
  EXPECT_EQ(greedy.voxels.size(), 301u);
  EXPECT_THAT(greedy.message, ::testing::HasSubstr("300 steps"));
  // The fallback search goes around at the clearance.
  const ChainingPlan plan = PlanChaining(*map_, from_, to_, options);
  EXPECT_EQ(plan.search, "a_star");
  ExpectAroundAtClearance(plan, *map_, from_, to_, *wall_, 0.25, 1.34);
}

TEST(TableWallTest, GreedyDescentClimbsOverAWallOnATableAtAClearance) {
  // A table top of points (z = 0.745 m) and on it a wall 30 cm wide and 35 cm tall between the
  // start and the target: the table's falloff tilts the basin upwards, so the descent climbs.
  std::vector<Eigen::Vector3f> points;
  for (double x = -0.2; x < 0.8; x += 0.01)
    for (double y = -0.5; y < 0.5; y += 0.01) points.emplace_back(x, y, 0.745);
  for (double y = -0.15; y <= 0.15 + 1e-9; y += 0.005)
    for (double z = 0.75; z <= 1.1 + 1e-9; z += 0.005) points.emplace_back(0.3f, y, z);
  CostMap map;
  map.SetObstacles(Matrix(points));
  const Pose from{Eigen::Vector3d(0.1, 0.0, 1.0), kDown};
  const Pose to{Eigen::Vector3d(0.5, 0.0, 1.0), kDown};
  const ChainingPlan plan = PlanChaining(map, from, to, Synthetic());
  EXPECT_EQ(plan.search, "greedy") << plan.message;
  EXPECT_LE(static_cast<int>(plan.voxel_path.size()), 301);
  ExpectAroundAtClearance(plan, map, from, to, points, 0.15, 1.1);
}

TEST_F(WallTest, SixPosesAreEvenlySpacedAlongThePathWithSlerpedOrientations) {
  const ChainingPlan plan = PlanChaining(*map_, from_, to_, Synthetic());
  ASSERT_TRUE(plan.ok()) << plan.message;
  ASSERT_EQ(plan.poses.size(), 6u);
  const double length = PathLength(plan.path);
  const double total_angle = AngleBetween(from_.orientation, to_.orientation);
  EXPECT_NEAR(total_angle, M_PI / 2, 1e-9);
  for (int i = 0; i < 6; ++i) {
    const double t = (i + 1) / 7.0;
    EXPECT_TRUE(plan.poses[i].position.isApprox(PointAtArcLength(plan.path, t * length), 1e-12));
    EXPECT_NEAR(AngleBetween(from_.orientation, plan.poses[i].orientation), t * total_angle, 1e-9);
    EXPECT_NEAR(AngleBetween(to_.orientation, plan.poses[i].orientation), (1 - t) * total_angle,
                1e-9);
    EXPECT_NEAR(plan.poses[i].orientation.norm(), 1.0, 1e-12);
  }
  const std::vector<motion::KeyframeAction> actions = ChainingActions(plan.poses, false);
  ASSERT_EQ(actions.size(), 6u);
  for (const auto& a : actions) {
    EXPECT_EQ(a.mode, motion::MotionMode::kPlanned);
    EXPECT_FALSE(a.ignore_collisions);
    EXPECT_FALSE(a.gripper_open);
  }
}

TEST_F(WallTest, ZeroPosesDisablesTheModule) {
  ChainingOptions options = Synthetic();
  options.num_poses = 0;
  CostMap untouched(CostMapOptions{});
  const ChainingPlan plan = PlanChaining(untouched, from_, to_, options);
  EXPECT_EQ(plan.status, ChainingStatus::kDisabled);
  EXPECT_TRUE(plan.poses.empty());
  EXPECT_TRUE(plan.voxel_path.empty());
  EXPECT_TRUE(untouched.target_voxels().empty());  // the map was not even used
  EXPECT_TRUE(ChainingActions(plan.poses, true).empty());
}

TEST_F(WallTest, PlanningIsDeterministic) {
  const ChainingPlan a = PlanChaining(*map_, from_, to_, Synthetic());
  const ChainingPlan b = PlanChaining(*map_, from_, to_, Synthetic());
  CostMap fresh;
  std::vector<Eigen::Vector3f> shuffled = *wall_;
  std::reverse(shuffled.begin(), shuffled.end());  // point order must not matter either
  fresh.SetObstacles(Matrix(shuffled));
  const ChainingPlan c = PlanChaining(fresh, from_, to_, Synthetic());
  for (const ChainingPlan* other : {&b, &c}) {
    EXPECT_EQ(a.voxel_path, other->voxel_path);
    ASSERT_EQ(a.poses.size(), other->poses.size());
    for (size_t i = 0; i < a.poses.size(); ++i) {
      EXPECT_EQ(a.poses[i].position, other->poses[i].position);
      EXPECT_EQ(a.poses[i].orientation.coeffs(), other->poses[i].orientation.coeffs());
    }
  }
}

TEST_F(WallTest, TooFewStepsWithoutFallbackIsATypedFailure) {
  ChainingOptions options = Synthetic();
  options.max_steps = 5;
  options.fallback_search = false;
  const ChainingPlan plan = PlanChaining(*map_, from_, to_, options);
  EXPECT_EQ(plan.status, ChainingStatus::kNoPath);
  EXPECT_TRUE(plan.poses.empty());
  EXPECT_EQ(plan.voxel_path.size(), 6u);
  EXPECT_THAT(plan.message, ::testing::HasSubstr("5 steps"));
  options.num_poses = -1;
  EXPECT_THROW(PlanChaining(*map_, from_, to_, options), std::invalid_argument);
}

TEST(GreedyDescentTest, BoxedInStartReportsWhy) {
  CostMapOptions o;
  o.lower = {0, 0, 0};
  o.upper = {0.3, 0.3, 0.3};
  o.size = {30, 30, 30};
  o.obstacle_sigma_voxels = 2;
  CostMap map(o);
  // A closed shell of points at Chebyshev distance 8 voxels around the start.
  std::vector<Eigen::Vector3f> shell;
  for (int i = 2; i <= 18; ++i)
    for (int j = 2; j <= 18; ++j)
      for (int k = 2; k <= 18; ++k)
        if (std::max({std::abs(i - 10), std::abs(j - 10), std::abs(k - 10)}) == 8)
          shell.emplace_back(0.01f * i + 0.005f, 0.01f * j + 0.005f, 0.01f * k + 0.005f);
  map.SetObstacles(Matrix(shell));
  map.SetTargetVoxels({{25, 25, 25}});
  ChainingOptions options = Synthetic();
  options.clearance = 0.0;  // only occupied voxels are blocked
  options.neighbourhood_radius = 1;
  const Pose from{map.grid().Centre({10, 10, 10}), kDown};
  const Pose to{map.grid().Centre({25, 25, 25}), kDown};
  const VoxelPath path = GreedyDescent(map, from, to, options);
  EXPECT_FALSE(path.reached);
  for (const VoxelIndex& v : path.voxels)
    EXPECT_LE((v - VoxelIndex(10, 10, 10)).cwiseAbs().maxCoeff(), 7);
  EXPECT_FALSE(path.message.empty());
  const VoxelPath search = SearchPath(map, from, to, options);
  EXPECT_FALSE(search.reached);
  EXPECT_THAT(search.message, ::testing::HasSubstr("enclosed"));
  const ChainingPlan plan = PlanChaining(map, from, to, options);
  EXPECT_EQ(plan.status, ChainingStatus::kNoPath);
  EXPECT_THAT(plan.message, ::testing::HasSubstr("enclosed"));
  // Every neighbour of the start occupied: boxed in at once.
  std::vector<Eigen::Vector3f> cell;
  for (int i = 9; i <= 11; ++i)
    for (int j = 9; j <= 11; ++j)
      for (int k = 9; k <= 11; ++k)
        if (i != 10 || j != 10 || k != 10)
          cell.emplace_back(0.01f * i + 0.005f, 0.01f * j + 0.005f, 0.01f * k + 0.005f);
  map.SetObstacles(Matrix(cell));
  map.SetTargetVoxels({{25, 25, 25}});
  const VoxelPath boxed = GreedyDescent(map, from, to, options);
  EXPECT_FALSE(boxed.reached);
  EXPECT_EQ(boxed.voxels.size(), 1u);
  EXPECT_THAT(boxed.message, ::testing::HasSubstr("boxed in"));
  Pose bad = to;
  bad.position.x() = NAN;
  EXPECT_THROW(GreedyDescent(map, from, bad, options), std::invalid_argument);
}

TEST(ReachTest, VoxelsTheArmCannotReachAreBlockedExceptNearTheEnds) {
  CostMap map;
  map.SetObstacles(Eigen::Matrix3Xf(3, 0));
  const Pose from{Eigen::Vector3d(0.2, 0.0, 1.0), kDown};
  const Pose to{Eigen::Vector3d(0.3, 0.2, 1.0), kDown};
  ChainingOptions options;  // reach on: wrist within 0.77 m of the shoulder at (-0.3, 0, 1.085)
  const VoxelGrid& grid = map.grid();
  EXPECT_FALSE(VoxelBlocked(map, *grid.VoxelOf({0.3, 0.0, 1.0}), from, to, options));
  // Top-down, the wrist is 0.21 m above the TCP: (0.45, 0, 1.3) puts it 0.84 m away.
  EXPECT_TRUE(VoxelBlocked(map, *grid.VoxelOf({0.45, 0.0, 1.3}), from, to, options));
  EXPECT_TRUE(VoxelBlocked(map, *grid.VoxelOf({0.7, 0.0, 0.9}), from, to, options));
  options.reach.enabled = false;
  EXPECT_FALSE(VoxelBlocked(map, *grid.VoxelOf({0.7, 0.0, 0.9}), from, to, options));
  // A target beyond the reach is still approached: its neighbourhood is exempt.
  options.reach.enabled = true;
  const Pose far{Eigen::Vector3d(0.6, 0.0, 1.0), kDown};
  EXPECT_FALSE(VoxelBlocked(map, *grid.VoxelOf(far.position), from, far, options));
  const ChainingPlan plan = PlanChaining(map, from, far, options);
  ASSERT_TRUE(plan.ok()) << plan.message;
  for (size_t i = 1; i + 1 < plan.voxel_path.size(); ++i) {
    EXPECT_FALSE(VoxelBlocked(map, plan.voxel_path[i], from, far, options));
  }
}

TEST(PathTest, ResampleAndSmoothKeepEndpointsAndSpacing) {
  const std::vector<Eigen::Vector3d> corner = {{0, 0, 0}, {0.1, 0, 0}, {0.1, 0.1, 0}};
  const std::vector<Eigen::Vector3d> dense = ResamplePath(corner, 0.01);
  EXPECT_EQ(dense.size(), 21u);
  EXPECT_EQ(dense.front(), corner.front());
  EXPECT_EQ(dense.back(), corner.back());
  for (size_t i = 1; i < dense.size(); ++i)
    EXPECT_NEAR((dense[i] - dense[i - 1]).norm(), 0.01, 1e-12);
  const std::vector<Eigen::Vector3d> smooth = SmoothPath(dense, 5);
  EXPECT_EQ(smooth.front(), dense.front());
  EXPECT_EQ(smooth.back(), dense.back());
  EXPECT_LT(PathLength(smooth), PathLength(dense));  // the corner is cut
  EXPECT_EQ(SmoothPath(dense, 1), dense);
  // A straight line stays straight.
  for (const auto& p : SmoothPath(ResamplePath({{0, 0, 0}, {0.3, 0, 0}}, 0.01), 7)) {
    EXPECT_NEAR(p.y(), 0.0, 1e-15);
  }
  EXPECT_TRUE(PointAtArcLength(corner, 0.15).isApprox(Eigen::Vector3d(0.1, 0.05, 0)));
  EXPECT_EQ(PointAtArcLength(corner, 5.0), corner.back());
  EXPECT_THROW(SmoothPath(dense, 4), std::invalid_argument);
}

TEST(PathTest, OrientationInterpolationEndpointsAndShortestArc) {
  const std::vector<Eigen::Vector3d> line = {{0, 0, 0}, {1, 0, 0}};
  const Eigen::Quaterniond a = kDown;
  const Eigen::Quaterniond b =
      kDown * Eigen::Quaterniond(Eigen::AngleAxisd(2.0, Eigen::Vector3d::UnitZ()));
  // Many poses: the first and last approach the endpoint orientations.
  const std::vector<Pose> poses = PosesAlongPath(line, a, b, 99);
  ASSERT_EQ(poses.size(), 99u);
  EXPECT_NEAR(AngleBetween(poses.front().orientation, a), 2.0 / 100, 1e-9);
  EXPECT_NEAR(AngleBetween(poses.back().orientation, b), 2.0 / 100, 1e-9);
  EXPECT_NEAR(poses.front().position.x(), 0.01, 1e-12);
  EXPECT_NEAR(poses[49].position.x(), 0.5, 1e-12);
  // A sign-flipped target quaternion is the same orientation: still the short way round.
  const Eigen::Quaterniond flipped(-b.w(), -b.x(), -b.y(), -b.z());
  const std::vector<Pose> via_flipped = PosesAlongPath(line, a, flipped, 3);
  EXPECT_NEAR(AngleBetween(via_flipped[1].orientation, a), 1.0, 1e-9);
  // Same orientation at both ends: every pose keeps it.
  for (const Pose& p : PosesAlongPath(line, a, a, 6))
    EXPECT_NEAR(AngleBetween(p.orientation, a), 0, 1e-12);
  EXPECT_TRUE(PosesAlongPath(line, a, b, 0).empty());
}

// The drawer scene: from above the opened middle drawer's tab (the open_drawer goal pose) to the
// pre-place pose above the chest top (where take_out_of_opened_drawer puts the block), through the
// rendered, fused point cloud and the keyframe executor.
TEST(DrawerSceneTest, ChainsFromTheOpenDrawerToAboveTheChestWithoutCollision) {
  sim::ModelPtr model = sim::Model::FromFile(std::string(kAssetDir) + "/scenes/drawer.xml");
  sim::Simulation sim(model);
  sim.Reset(model->Id(mjOBJ_KEY, "home"));
  sim.d()->qpos[model->get()->jnt_qposadr[model->JointId("drawer_middle_joint")]] = 0.24;
  sim.Forward();
  motion::KeyframeExecutor executor(sim);
  executor.Idle(50);

  const Pose chest = demo::BodyPose(sim, "chest");
  const Eigen::Quaterniond across = demo::TopDown(demo::Yaw(chest) + M_PI / 2);
  const Pose tab = demo::SitePose(sim, "drawer_middle_handle_site");
  const Pose from{tab.position + Eigen::Vector3d(0, 0, 0.08), across};
  const Pose top = demo::SitePose(sim, "chest_top_front");
  // 10 cm above the chest top, on the robot's side of its placement area, where the hand can
  // point straight down; fingers turned by 90 degrees from the start pose's.
  const Pose to{Eigen::Vector3d(top.position.x() - 0.05, top.position.y(), 1.233),
                demo::TopDown(demo::Yaw(chest))};
  motion::ExecutionResult start =
      executor.Execute({from, true, false, motion::MotionMode::kPlanned});
  ASSERT_TRUE(start.ok()) << start.message;

  render::Renderer renderer(model);
  const std::vector<render::CameraFrame> frames =
      renderer.RenderAll(sim.d(), render::RlbenchCameras());
  ASSERT_EQ(frames.size(), 4u);

  const int robot_root = model->BodyId("panda_link0");
  int robot_contacts = 0;
  auto watch = [&](const sim::Simulation& s) {
    for (int i = 0; i < s.d()->ncon; ++i) {
      const mjContact& c = s.d()->contact[i];
      const bool r1 = s.m()->body_rootid[s.m()->geom_bodyid[c.geom1]] == robot_root;
      const bool r2 = s.m()->body_rootid[s.m()->geom_bodyid[c.geom2]] == robot_root;
      if (r1 != r2) ++robot_contacts;
    }
  };
  ChainingExecutionOptions execution;
  execution.move_to_target = true;
  SkillChainer chainer({}, {}, execution);
  const ChainingResult result = chainer.Chain(executor, frames, from, to, watch);
  ASSERT_TRUE(result.plan.ok()) << result.plan.message;
  EXPECT_TRUE(result.ok()) << result.message;
  EXPECT_EQ(result.plan.poses.size(), 6u);
  EXPECT_EQ(result.plan.search, "greedy") << result.plan.message;
  // Over the chest front, not a detour: at most 2.5 times the straight distance.
  EXPECT_LT(PathLength(result.plan.path), 2.5 * (to.position - from.position).norm());
  EXPECT_EQ(result.skipped, 0) << result.message;
  EXPECT_EQ(result.moves.size(), 7u);
  EXPECT_EQ(robot_contacts, 0);
  EXPECT_LE((executor.TcpPose().position - to.position).norm(), 0.005);
  EXPECT_LE(AngleBetween(executor.TcpPose().orientation, to.orientation), 3.0 * M_PI / 180);

  // The cloud was the scene's: the chest is in it, the robot's own points are not.
  CostMap& map = chainer.cost_map();
  EXPECT_GT(map.occupied_count(), 1000);
  EXPECT_TRUE(map.Occupied(*map.grid().VoxelOf(demo::SitePose(sim, "chest_top_region").position -
                                               Eigen::Vector3d(0, 0, 0.03))));
  EXPECT_FALSE(map.Occupied(*map.grid().VoxelOf(from.position + Eigen::Vector3d(0, 0, 0.1))));
  // Every chaining pose keeps the clearance from the observed points and is collision-free for
  // the arm (the executor reached each one).
  const std::vector<uint8_t>& mask = map.ClearanceMask({2, 2, 2});
  for (const Pose& pose : result.plan.poses) {
    EXPECT_FALSE(mask[map.grid().Linear(*map.grid().VoxelOf(pose.position))]) << pose.ToString();
  }
  for (const auto& move : result.moves) EXPECT_TRUE(move.ok()) << move.message;
}

TEST(DrawerSceneTest, ZeroPosesExecutesNothing) {
  sim::ModelPtr model = sim::Model::FromFile(std::string(kAssetDir) + "/scenes/drawer.xml");
  sim::Simulation sim(model);
  sim.Reset(model->Id(mjOBJ_KEY, "home"));
  motion::KeyframeExecutor executor(sim);
  const Pose here = executor.TcpPose();
  ChainingOptions options;
  options.num_poses = 0;
  SkillChainer chainer({}, options);
  const double t0 = sim.time();
  const ChainingResult result = chainer.Chain(
      executor, {}, here, {here.position + Eigen::Vector3d(0.1, 0, 0), here.orientation});
  EXPECT_TRUE(result.ok());
  EXPECT_EQ(result.plan.status, ChainingStatus::kDisabled);
  EXPECT_TRUE(result.moves.empty());
  EXPECT_EQ(sim.time(), t0);
  EXPECT_EQ(chainer.cost_map().occupied_count(), 0);
}

}  // namespace
}  // namespace decobench::deco
