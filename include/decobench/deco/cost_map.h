// The spatially-aware cost map of DeCo's skill chaining (adapted from VoxPoser): a voxel grid over
// the workspace holding an obstacle map (occupancy of the fused camera point cloud, Gaussian
// blurred and normalised) and a target map (Euclidean distance to the target voxels, normalised);
// cost = target_weight * target + obstacle_weight * obstacle.
#pragma once

#include <decobench/render/camera_frame.h>

#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <vector>

namespace decobench::deco {

// Integer voxel coordinates (i along world x, j along y, k along z).
using VoxelIndex = Eigen::Vector3i;

// An axis-aligned voxel grid over a world-frame box. Voxel (i, j, k) covers
// [lower + (i, j, k) * voxel_size, lower + (i + 1, j + 1, k + 1) * voxel_size); linear index
// i + nx * (j + ny * k), so x is the contiguous axis.
class VoxelGrid {
 public:
  // A grid of `size` voxels over [lower, upper]; throws std::invalid_argument naming the field
  // when a bound is not finite, upper <= lower on an axis, or a size is < 1.
  VoxelGrid(const Eigen::Vector3d& lower, const Eigen::Vector3d& upper,
            const Eigen::Vector3i& size);

  // Lower corner of the box (metres, world frame).
  const Eigen::Vector3d& lower() const { return lower_; }
  // Upper corner of the box.
  const Eigen::Vector3d& upper() const { return upper_; }
  // Voxels per axis.
  const Eigen::Vector3i& size() const { return size_; }
  // Edge lengths of one voxel (metres).
  const Eigen::Vector3d& voxel_size() const { return voxel_size_; }
  // Total number of voxels.
  int count() const { return size_.x() * size_.y() * size_.z(); }

  // True when the voxel coordinates lie inside the grid.
  bool Contains(const VoxelIndex& v) const {
    return v.x() >= 0 && v.y() >= 0 && v.z() >= 0 && v.x() < size_.x() && v.y() < size_.y() &&
           v.z() < size_.z();
  }
  // Linear index of a voxel inside the grid.
  int Linear(const VoxelIndex& v) const { return v.x() + size_.x() * (v.y() + size_.y() * v.z()); }
  // Voxel coordinates of a linear index.
  VoxelIndex FromLinear(int index) const;
  // The voxel containing a world point, or nullopt when the point lies outside the box (or is
  // not finite).
  std::optional<VoxelIndex> VoxelOf(const Eigen::Vector3d& point) const;
  // The voxel containing the point after clamping it into the box (nearest voxel).
  VoxelIndex ClampedVoxelOf(const Eigen::Vector3d& point) const;
  // World position of a voxel's centre.
  Eigen::Vector3d Centre(const VoxelIndex& v) const {
    return lower_ + (v.cast<double>().array() + 0.5).matrix().cwiseProduct(voxel_size_);
  }

 private:
  Eigen::Vector3d lower_, upper_, voxel_size_;
  Eigen::Vector3i size_;
};

struct CostMapOptions {
  // The workspace box: the table in front of the robot (the Panda base stands at x = -0.3 m on
  // the table top, z = 0.752 m), from just below the table top to 1 m above it, wide enough for
  // the chest, the cupboard and the dustpan of the three domains. 100^3 voxels of 1 cm.
  Eigen::Vector3d lower = Eigen::Vector3d(-0.2, -0.5, 0.74);
  Eigen::Vector3d upper = Eigen::Vector3d(0.8, 0.5, 1.74);
  Eigen::Vector3i size = Eigen::Vector3i(100, 100, 100);
  // Standard deviation of the obstacle blur, in voxels (VoxPoser: 10), and where the kernel is
  // truncated, in standard deviations.
  double obstacle_sigma_voxels = 10.0;
  double kernel_radius_sigmas = 3.0;
  // cost = target_weight * target + obstacle_weight * obstacle (VoxPoser: 2 and 1).
  double target_weight = 2.0;
  double obstacle_weight = 1.0;
};

// The normalised 1-D Gaussian kernel of standard deviation `sigma` (> 0) truncated at `radius`
// (>= 0) taps each side: 2 * radius + 1 weights summing to 1. Throws std::invalid_argument.
std::vector<float> GaussianKernel(double sigma, int radius);

// Separable 3-D convolution of a grid (linear layout as VoxelGrid) with `kernel` (odd length,
// centred) along x, y and z; values outside the grid count as 0. Throws std::invalid_argument on
// a size mismatch or an even kernel.
std::vector<float> SeparableConvolve3d(const std::vector<float>& grid, const Eigen::Vector3i& size,
                                       const std::vector<float>& kernel);

// Exact Euclidean distance transform (Felzenszwalb and Huttenlocher's separable lower-envelope
// algorithm): for every voxel the distance in metres between its centre and the nearest voxel
// centre with a non-zero `targets` entry, voxel edges `spacing`. +infinity everywhere when there
// is no target. SquaredDistanceTransform returns the squared distances (m^2). Throws
// std::invalid_argument on a size mismatch or non-positive spacing.
std::vector<float> EuclideanDistanceTransform(const std::vector<uint8_t>& targets,
                                              const Eigen::Vector3i& size,
                                              const Eigen::Vector3d& spacing);
std::vector<float> SquaredDistanceTransform(const std::vector<uint8_t>& targets,
                                            const Eigen::Vector3i& size,
                                            const Eigen::Vector3d& spacing);

// Ids of the geoms of body `body_id` and all bodies below it (e.g. the robot from panda_link0, or
// a held object): the points to exclude from the obstacle cloud. Throws std::invalid_argument for
// an unknown body id.
std::vector<int32_t> SubtreeGeomIds(const mjModel* model, int body_id);

// The world-frame obstacle points of several camera frames (their point clouds fused): every
// pixel of valid depth whose geom id is not in `excluded_geoms`. Throws std::invalid_argument when
// geoms are to be excluded but a frame has no segmentation, and render::RenderError when a frame
// has no depth.
Eigen::Matrix3Xf FuseObstaclePoints(const std::vector<render::CameraFrame>& frames,
                                    const std::vector<int32_t>& excluded_geoms = {});

// The cost map. Build the obstacle map once per scene observation (SetObstacles), then set the
// target(s) (SetTargets) for each path query; both reuse internal buffers, so one CostMap serves
// many transitions. Not thread-safe.
class CostMap {
 public:
  // Allocates the grid; throws std::invalid_argument for invalid options (naming the field).
  explicit CostMap(const CostMapOptions& options = {});

  // Replaces the obstacle map by the occupancy of `points` (world frame, 3 x N; points outside
  // the box are ignored), blurred with the Gaussian kernel and normalised to [0, 1] (all 0 when
  // no point is inside). Clears cached clearance masks.
  void SetObstacles(const Eigen::Matrix3Xf& points);
  // SetObstacles(FuseObstaclePoints(frames, excluded_geoms)).
  void SetObstaclesFromFrames(const std::vector<render::CameraFrame>& frames,
                              const std::vector<int32_t>& excluded_geoms = {});
  // Replaces the target map by the normalised distance transform to the voxels of `targets`
  // (world frame). Targets outside the box are clamped to the nearest voxel (targets_clamped()
  // reports it). Throws std::invalid_argument for an empty list or a non-finite target.
  void SetTargets(const std::vector<Eigen::Vector3d>& targets);
  // Same with voxel coordinates; throws std::invalid_argument for an empty list or a voxel
  // outside the grid.
  void SetTargetVoxels(const std::vector<VoxelIndex>& targets);

  // The grid geometry.
  const VoxelGrid& grid() const { return grid_; }
  // The options the map was built with.
  const CostMapOptions& options() const { return options_; }
  // Normalised obstacle value (0..1) of a voxel inside the grid.
  float Obstacle(const VoxelIndex& v) const { return obstacle_[grid_.Linear(v)] * obstacle_scale_; }
  // Normalised target value (0 at the targets .. 1 at the farthest voxel); 0 before SetTargets.
  float Target(const VoxelIndex& v) const { return std::sqrt(TargetSq(v)) * target_scale_; }
  // Distance in metres from the voxel's centre to the nearest target voxel's centre.
  float TargetDistance(const VoxelIndex& v) const { return std::sqrt(TargetSq(v)); }
  // target_weight * Target(v) + obstacle_weight * Obstacle(v).
  float Cost(const VoxelIndex& v) const {
    return target_weight_ * std::sqrt(TargetSq(v)) + obstacle_weight_ * obstacle_[grid_.Linear(v)];
  }
  // True when at least one obstacle point fell into the voxel.
  bool Occupied(const VoxelIndex& v) const { return occupancy_[grid_.Linear(v)] != 0; }
  // Number of occupied voxels and of obstacle points inside the box at the last SetObstacles.
  int occupied_count() const { return static_cast<int>(occupied_.size()); }
  int obstacle_points_inside() const { return points_inside_; }
  // Voxels of the current targets, and whether any target had to be clamped into the box.
  const std::vector<VoxelIndex>& target_voxels() const { return target_voxels_; }
  bool targets_clamped() const { return targets_clamped_; }
  // The whole cost grid (linear layout), materialised on request (tests, debugging, plots).
  std::vector<float> CostGrid() const;

  // Mask (linear layout, 1 = blocked) of the voxels within `radius` voxels per axis of an
  // occupied voxel (a box dilation of the occupancy; radius 0 is the occupancy itself). Computed
  // on first use per radius after each SetObstacles. Throws std::invalid_argument for a negative
  // radius.
  const std::vector<uint8_t>& ClearanceMask(const Eigen::Vector3i& radius);

 private:
  void Blur();
  // Squared distance to the targets: from per-axis tables for a single target (exact and
  // O(nx + ny + nz) to set up), else from the distance transform.
  float TargetSq(const VoxelIndex& v) const {
    return single_target_ ? axis_sq_[0][v.x()] + axis_sq_[1][v.y()] + axis_sq_[2][v.z()]
                          : target_sq_[grid_.Linear(v)];
  }

  CostMapOptions options_;
  VoxelGrid grid_;
  std::vector<float> kernel_;
  std::vector<uint8_t> occupancy_;
  std::vector<int> occupied_;  // linear indices of occupied voxels
  int points_inside_ = 0;
  // Blur buffers with per-row (j, k) "has non-zero values" flags, so passes skip empty rows.
  std::vector<float> pass_x_, pass_y_, obstacle_;
  std::vector<uint8_t> rows_x_, rows_y_, rows_z_;
  // Squared distance to the targets (m^2): the square root is taken only where the cost is read.
  std::vector<float> target_sq_;
  bool single_target_ = false;
  std::array<std::vector<float>, 3> axis_sq_;
  float obstacle_scale_ = 0.0f, target_scale_ = 0.0f;
  float obstacle_weight_ = 0.0f, target_weight_ = 0.0f;  // weights times scales
  std::vector<VoxelIndex> target_voxels_;
  bool targets_clamped_ = false;
  std::vector<uint8_t> target_mask_;
  Eigen::Vector3i mask_radius_ = Eigen::Vector3i::Constant(-1);
  // Clearance mask and its two intermediate passes, allocated on first use, rows flagged.
  std::vector<uint8_t> mask_x_, mask_y_, mask_;
  std::vector<uint8_t> mask_rows_x_, mask_rows_y_, mask_rows_;
};

}  // namespace decobench::deco
