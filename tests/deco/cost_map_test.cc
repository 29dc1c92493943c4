// The chaining cost map: grid geometry, the Gaussian kernel and blur, the exact distance
// transform against brute force, normalisation and weights, clearance masks and point fusion.
#include <decobench/config.h>
#include <decobench/deco/cost_map.h>
#include <decobench/sim/model.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

namespace decobench::deco {
namespace {

using ::testing::HasSubstr;

// Brute-force Euclidean distance from every voxel centre to the nearest target voxel centre.
std::vector<float> BruteForceEdt(const std::vector<uint8_t>& targets, const Eigen::Vector3i& size,
                                 const Eigen::Vector3d& spacing) {
  std::vector<float> out(targets.size(), std::numeric_limits<float>::infinity());
  std::vector<Eigen::Vector3d> sources;
  for (int k = 0; k < size.z(); ++k)
    for (int j = 0; j < size.y(); ++j)
      for (int i = 0; i < size.x(); ++i)
        if (targets[i + size.x() * (j + size.y() * k)])
          sources.emplace_back(i * spacing.x(), j * spacing.y(), k * spacing.z());
  for (int k = 0; k < size.z(); ++k)
    for (int j = 0; j < size.y(); ++j)
      for (int i = 0; i < size.x(); ++i) {
        const Eigen::Vector3d p(i * spacing.x(), j * spacing.y(), k * spacing.z());
        double best = std::numeric_limits<double>::infinity();
        for (const auto& s : sources) best = std::min(best, (p - s).norm());
        out[i + size.x() * (j + size.y() * k)] = static_cast<float>(best);
      }
  return out;
}

TEST(VoxelGridTest, MapsPointsToVoxelsAndBack) {
  VoxelGrid grid({-0.2, -0.5, 0.74}, {0.8, 0.5, 1.74}, {100, 100, 100});
  EXPECT_TRUE(grid.voxel_size().isApprox(Eigen::Vector3d::Constant(0.01)));
  EXPECT_EQ(grid.count(), 1000000);
  const VoxelIndex v(12, 57, 3);
  EXPECT_EQ(grid.FromLinear(grid.Linear(v)), v);
  EXPECT_EQ(grid.VoxelOf(grid.Centre(v)), v);
  EXPECT_TRUE(grid.Centre(v).isApprox(Eigen::Vector3d(-0.2 + 0.125, -0.5 + 0.575, 0.74 + 0.035)));
  EXPECT_FALSE(grid.VoxelOf({0.9, 0, 1}).has_value());
  EXPECT_FALSE(grid.VoxelOf({0.3, 0, 0.7}).has_value());
  EXPECT_FALSE(grid.VoxelOf({NAN, 0, 1}).has_value());
  EXPECT_EQ(grid.ClampedVoxelOf({2.0, -3.0, 1.005}), VoxelIndex(99, 0, 26));
}

TEST(VoxelGridTest, RejectsInvalidBoundsNamingTheField) {
  try {
    VoxelGrid({0, 0, 1}, {1, 1, 0.5}, {10, 10, 10});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("CostMapOptions.upper[2]"));
  }
  EXPECT_THROW(VoxelGrid({0, 0, 0}, {1, 1, 1}, {10, 0, 10}), std::invalid_argument);
  CostMapOptions bad;
  bad.obstacle_sigma_voxels = 0;
  EXPECT_THROW(CostMap{bad}, std::invalid_argument);
}

TEST(GaussianKernelTest, IsNormalisedSymmetricAndGaussian) {
  for (double sigma : {0.5, 2.0, 10.0}) {
    const int radius = static_cast<int>(std::ceil(3 * sigma));
    const std::vector<float> k = GaussianKernel(sigma, radius);
    ASSERT_EQ(k.size(), static_cast<size_t>(2 * radius + 1));
    EXPECT_NEAR(std::accumulate(k.begin(), k.end(), 0.0), 1.0, 1e-6) << sigma;
    for (int t = 0; t <= radius; ++t) EXPECT_FLOAT_EQ(k[radius + t], k[radius - t]);
    EXPECT_EQ(std::max_element(k.begin(), k.end()) - k.begin(), radius);
    if (sigma >= 2.0) {
      const int s = static_cast<int>(sigma);
      EXPECT_NEAR(k[radius + s] / k[radius], std::exp(-0.5), 1e-6);
    }
  }
  EXPECT_EQ(GaussianKernel(3.0, 0), std::vector<float>{1.0f});
  EXPECT_THROW(GaussianKernel(0.0, 3), std::invalid_argument);
  EXPECT_THROW(GaussianKernel(1.0, -1), std::invalid_argument);
}

TEST(SeparableConvolveTest, DeltaBecomesTheProductKernelAndMassIsConserved) {
  const Eigen::Vector3i size(21, 19, 17);
  std::vector<float> grid(size.prod(), 0.0f);
  const VoxelIndex c(10, 9, 8);
  grid[c.x() + size.x() * (c.y() + size.y() * c.z())] = 1.0f;
  const std::vector<float> k = GaussianKernel(2.0, 6);
  const std::vector<float> out = SeparableConvolve3d(grid, size, k);
  double mass = 0.0;
  for (int z = 0; z < size.z(); ++z)
    for (int y = 0; y < size.y(); ++y)
      for (int x = 0; x < size.x(); ++x) {
        const float v = out[x + size.x() * (y + size.y() * z)];
        mass += v;
        const int dx = x - c.x(), dy = y - c.y(), dz = z - c.z();
        const float expected = (std::abs(dx) <= 6 && std::abs(dy) <= 6 && std::abs(dz) <= 6)
                                   ? k[dx + 6] * k[dy + 6] * k[dz + 6]
                                   : 0.0f;
        ASSERT_NEAR(v, expected, 1e-7) << x << " " << y << " " << z;
      }
  EXPECT_NEAR(mass, 1.0, 1e-5);
  EXPECT_THROW(SeparableConvolve3d(grid, size, {0.5f, 0.5f}), std::invalid_argument);
  EXPECT_THROW(SeparableConvolve3d(grid, {2, 2, 2}, k), std::invalid_argument);
}

TEST(DistanceTransformTest, MatchesBruteForceOnSmallGrids) {
  std::mt19937 rng(7);
  const std::vector<std::pair<Eigen::Vector3i, Eigen::Vector3d>> cases = {
      {{7, 9, 11}, {0.01, 0.01, 0.01}},
      {{12, 5, 8}, {0.01, 0.02, 0.015}},
      {{1, 13, 6}, {0.03, 0.01, 0.02}},
      {{16, 16, 1}, {0.01, 0.01, 0.05}},
  };
  for (const auto& [size, spacing] : cases) {
    for (int density : {1, 3, 20}) {  // percent of voxels that are targets (at least one)
      std::vector<uint8_t> targets(size.prod(), 0);
      std::uniform_int_distribution<int> pct(0, 99);
      for (auto& t : targets) t = pct(rng) < density;
      targets[std::uniform_int_distribution<int>(0, size.prod() - 1)(rng)] = 1;
      const std::vector<float> fast = EuclideanDistanceTransform(targets, size, spacing);
      const std::vector<float> slow = BruteForceEdt(targets, size, spacing);
      ASSERT_EQ(fast.size(), slow.size());
      for (size_t i = 0; i < fast.size(); ++i) {
        ASSERT_NEAR(fast[i], slow[i], 1e-6)
            << "grid " << size.transpose() << " density " << density << " voxel " << i;
      }
      const std::vector<float> squared = SquaredDistanceTransform(targets, size, spacing);
      for (size_t i = 0; i < fast.size(); ++i) ASSERT_NEAR(std::sqrt(squared[i]), fast[i], 1e-6);
    }
  }
}

TEST(DistanceTransformTest, SingleTargetCornersAndNoTarget) {
  const Eigen::Vector3i size(10, 10, 10);
  const Eigen::Vector3d spacing(0.01, 0.01, 0.01);
  std::vector<uint8_t> targets(size.prod(), 0);
  EXPECT_TRUE(std::isinf(EuclideanDistanceTransform(targets, size, spacing)[123]));
  targets[0] = 1;
  targets[size.prod() - 1] = 1;
  const std::vector<float> d = EuclideanDistanceTransform(targets, size, spacing);
  const std::vector<float> slow = BruteForceEdt(targets, size, spacing);
  for (size_t i = 0; i < d.size(); ++i) ASSERT_NEAR(d[i], slow[i], 1e-6) << i;
  EXPECT_FLOAT_EQ(d[0], 0.0f);
  EXPECT_THROW(EuclideanDistanceTransform(targets, {5, 5, 5}, spacing), std::invalid_argument);
  EXPECT_THROW(EuclideanDistanceTransform(targets, size, {0.01, 0, 0.01}), std::invalid_argument);
}

// A small map (20 x 16 x 12 voxels of 1 cm, sigma 2) for exact checks.
CostMapOptions SmallMap() {
  CostMapOptions o;
  o.lower = {0, 0, 0};
  o.upper = {0.2, 0.16, 0.12};
  o.size = {20, 16, 12};
  o.obstacle_sigma_voxels = 2.0;
  return o;
}

Eigen::Matrix3Xf Points(const std::vector<Eigen::Vector3f>& list) {
  Eigen::Matrix3Xf m(3, list.size());
  for (size_t i = 0; i < list.size(); ++i) m.col(i) = list[i];
  return m;
}

TEST(CostMapTest, ObstacleMapIsTheNormalisedBlurOfTheOccupancy) {
  CostMap map(SmallMap());
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  std::vector<Eigen::Vector3f> list;
  for (int n = 0; n < 40; ++n) list.emplace_back(0.2f * u(rng), 0.16f * u(rng), 0.12f * u(rng));
  list.emplace_back(5.0f, 0.0f, 0.0f);  // outside: ignored
  list.emplace_back(NAN, 0.0f, 0.0f);   // not finite: ignored
  map.SetObstacles(Points(list));
  EXPECT_EQ(map.obstacle_points_inside(), 40);

  const VoxelGrid& grid = map.grid();
  std::vector<float> occupancy(grid.count(), 0.0f);
  for (int n = 0; n < 40; ++n) occupancy[grid.Linear(*grid.VoxelOf(list[n].cast<double>()))] = 1;
  EXPECT_EQ(map.occupied_count(), std::count(occupancy.begin(), occupancy.end(), 1.0f));
  const std::vector<float> blurred =
      SeparableConvolve3d(occupancy, grid.size(), GaussianKernel(2.0, 6));
  const float max_blur = *std::max_element(blurred.begin(), blurred.end());
  float max_obstacle = 0;
  for (int i = 0; i < grid.count(); ++i) {
    const VoxelIndex v = grid.FromLinear(i);
    ASSERT_NEAR(map.Obstacle(v), blurred[i] / max_blur, 1e-5) << i;
    EXPECT_EQ(map.Occupied(v), occupancy[i] != 0);
    max_obstacle = std::max(max_obstacle, map.Obstacle(v));
  }
  EXPECT_FLOAT_EQ(max_obstacle, 1.0f);

  // Rebuilding from other points reuses the buffers without leftovers.
  map.SetObstacles(Points({{0.05f, 0.05f, 0.05f}}));
  CostMap fresh(SmallMap());
  fresh.SetObstacles(Points({{0.05f, 0.05f, 0.05f}}));
  for (int i = 0; i < grid.count(); ++i) {
    ASSERT_EQ(map.Obstacle(grid.FromLinear(i)), fresh.Obstacle(grid.FromLinear(i)));
  }
  map.SetObstacles(Eigen::Matrix3Xf(3, 0));
  EXPECT_EQ(map.occupied_count(), 0);
  EXPECT_EQ(map.Obstacle({3, 3, 3}), 0.0f);
}

TEST(CostMapTest, CostIsWeightedSumOfNormalisedTargetAndObstacleMaps) {
  CostMapOptions options = SmallMap();
  options.target_weight = 2.0;
  options.obstacle_weight = 1.0;
  CostMap map(options);
  map.SetObstacles(Points({{0.1f, 0.08f, 0.06f}, {0.11f, 0.08f, 0.06f}}));
  const Eigen::Vector3d target(0.015, 0.025, 0.105);
  map.SetTargets({target});
  ASSERT_EQ(map.target_voxels().size(), 1u);
  const VoxelIndex t = map.target_voxels()[0];
  EXPECT_EQ(t, VoxelIndex(1, 2, 10));
  EXPECT_FALSE(map.targets_clamped());
  const VoxelGrid& grid = map.grid();
  // The farthest voxel centre from the target is the opposite corner.
  const double max_distance = (grid.Centre({19, 15, 0}) - grid.Centre(t)).norm();
  const std::vector<float> cost = map.CostGrid();
  float max_target = 0;
  for (int i = 0; i < grid.count(); ++i) {
    const VoxelIndex v = grid.FromLinear(i);
    const double distance = (grid.Centre(v) - grid.Centre(t)).norm();
    ASSERT_NEAR(map.TargetDistance(v), distance, 1e-6);
    ASSERT_NEAR(map.Target(v), distance / max_distance, 1e-6);
    ASSERT_NEAR(map.Cost(v), 2.0 * map.Target(v) + map.Obstacle(v), 1e-5);
    ASSERT_NEAR(cost[i], map.Cost(v), 1e-6);
    max_target = std::max(max_target, map.Target(v));
  }
  EXPECT_EQ(map.Target(t), 0.0f);
  EXPECT_NEAR(max_target, 1.0f, 1e-6);

  map.SetTargets({{1.0, 0.05, 0.05}});  // beyond the +x face: clamped
  EXPECT_TRUE(map.targets_clamped());
  EXPECT_EQ(map.target_voxels()[0], VoxelIndex(19, 5, 5));
  EXPECT_THROW(map.SetTargets({}), std::invalid_argument);
  EXPECT_THROW(map.SetTargetVoxels({{20, 0, 0}}), std::invalid_argument);
}

TEST(CostMapTest, TargetSetUsesTheNearestTarget) {
  CostMap map(SmallMap());
  map.SetObstacles(Eigen::Matrix3Xf(3, 0));
  map.SetTargetVoxels({{0, 0, 0}, {19, 15, 11}, {0, 0, 0}});
  EXPECT_EQ(map.target_voxels().size(), 2u);  // duplicates merged
  EXPECT_EQ(map.Target({0, 0, 0}), 0.0f);
  EXPECT_EQ(map.Target({19, 15, 11}), 0.0f);
  EXPECT_NEAR(map.TargetDistance({2, 0, 0}), 0.02, 1e-6);
  EXPECT_NEAR(map.TargetDistance({19, 15, 9}), 0.02, 1e-6);
}

TEST(CostMapTest, ClearanceMaskIsTheBoxDilationOfTheOccupancy) {
  CostMap map(SmallMap());
  map.SetObstacles(Points({{0.005f, 0.005f, 0.005f}, {0.1f, 0.08f, 0.06f}, {0.15f, 0.02f, 0.1f}}));
  const VoxelGrid& grid = map.grid();
  for (const Eigen::Vector3i radius : {Eigen::Vector3i(0, 0, 0), Eigen::Vector3i(2, 1, 3)}) {
    const std::vector<uint8_t>& mask = map.ClearanceMask(radius);
    for (int i = 0; i < grid.count(); ++i) {
      const VoxelIndex v = grid.FromLinear(i);
      bool expected = false;
      for (int o = 0; o < grid.count() && !expected; ++o) {
        const VoxelIndex w = grid.FromLinear(o);
        expected = map.Occupied(w) && ((v - w).cwiseAbs().array() <= radius.array()).all();
      }
      ASSERT_EQ(mask[i] != 0, expected) << v.transpose() << " radius " << radius.transpose();
    }
  }
  EXPECT_THROW(map.ClearanceMask({-1, 0, 0}), std::invalid_argument);
}

TEST(PointFusionTest, ConcatenatesCloudsAndDropsExcludedGeoms) {
  // A synthetic 2 x 2 camera looking down +z from the origin (identity extrinsics).
  render::CameraFrame frame;
  frame.name = "synthetic";
  frame.width = 2;
  frame.height = 2;
  frame.near = 0.01;
  frame.far = 10.0;
  frame.intrinsics << 1, 0, 0.5, 0, 1, 0.5, 0, 0, 1;
  frame.depth = {1.0f, 2.0f, 10.0f, 3.0f};  // pixel 2 shows nothing (far)
  frame.segmentation = {4, 7, render::kBackgroundId, 9};
  const Eigen::Matrix3Xf all = FuseObstaclePoints({frame, frame});
  EXPECT_EQ(all.cols(), 6);
  const Eigen::Matrix3Xf kept = FuseObstaclePoints({frame, frame}, {7, 9});
  ASSERT_EQ(kept.cols(), 2);
  EXPECT_NEAR(kept(2, 0), 1.0f, 1e-6);  // only geom 4's point, from both frames
  EXPECT_NEAR(kept(2, 1), 1.0f, 1e-6);
  render::CameraFrame unsegmented = frame;
  unsegmented.segmentation.clear();
  EXPECT_EQ(FuseObstaclePoints({unsegmented}).cols(), 3);
  try {
    FuseObstaclePoints({unsegmented}, {7});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("synthetic"));
    EXPECT_THAT(e.what(), HasSubstr("segmentation"));
  }
}

TEST(PointFusionTest, SubtreeGeomsOfTheRobotCoverArmAndFingersOnly) {
  sim::ModelPtr model = sim::Model::FromFile(std::string(kAssetDir) + "/scenes/drawer.xml");
  const std::vector<int32_t> robot = SubtreeGeomIds(model->get(), model->BodyId("panda_link0"));
  auto has = [&](const char* geom) {
    return std::count(robot.begin(), robot.end(), model->GeomId(geom)) == 1;
  };
  EXPECT_TRUE(has("panda_link0_base"));
  EXPECT_TRUE(has("panda_link1_geom"));
  EXPECT_FALSE(has("table_top"));
  EXPECT_FALSE(has("chest_top"));
  const std::vector<int32_t> hand = SubtreeGeomIds(model->get(), model->BodyId("panda_hand"));
  EXPECT_LT(hand.size(), robot.size());
  for (int32_t g : hand) EXPECT_EQ(std::count(robot.begin(), robot.end(), g), 1);
  EXPECT_THROW(SubtreeGeomIds(model->get(), model->get()->nbody), std::invalid_argument);
}

}  // namespace
}  // namespace decobench::deco
