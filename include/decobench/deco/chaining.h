// DeCo's spatially-aware skill chaining (paper §III-D): between the previous skill's goal pose and
// the next skill's start pose, a greedy descent over the VoxPoser-style cost map (cost_map.h),
// with an A* search as fallback, finds a low-cost path; K chaining poses are taken along it, with
// orientations slerped from the goal pose to the start pose, and executed as collision-checked,
// RRT-planned keyframe moves. docs/chaining.md describes the parameters and how to tune them.
#pragma once

#include <decobench/deco/cost_map.h>
#include <decobench/motion/keyframe_executor.h>
#include <decobench/render/camera_frame.h>
#include <decobench/sim/pose.h>

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace decobench::deco {

// Where the TCP can be, approximately: the wrist point (the TCP moved back `wrist_offset` along
// the tool's approach axis) must lie within `radius` of the shoulder. For the Panda the shoulder
// (joint 2) is 0.333 m above the base and the flange and TCP lie 0.107 + 0.103 m beyond the
// wrist; the arm's shoulder-to-wrist reach is about 0.8 m, and IK of top-down poses in front of
// the robot fails beyond about 0.78 m, so the default keeps a 1 cm margin. The default shoulder
// is the one of every DeCoBench scene (base at x = -0.3 m on the table top); SkillChainer::Chain
// takes it from the executor's kinematics.
struct ReachLimit {
  bool enabled = true;
  Eigen::Vector3d shoulder = Eigen::Vector3d(-0.3, 0.0, 1.085);
  double wrist_offset = 0.21;
  double radius = 0.77;
};

struct ChainingOptions {
  // K, the number of chaining poses (DeCo: 6). 0 disables the module: no cost map, no poses,
  // the next skill's start pose is approached directly.
  int num_poses = 6;
  // Greedy descent (VoxPoser): at most this many steps, each to the cheapest voxel of the
  // (2 r + 1)^3 neighbourhood (r = 2: 5^3), every visit adding `visited_penalty` to a voxel's
  // cost. The descent stops once the target voxel is within the neighbourhood, or when it gets
  // stuck before the target (the target lies inside an obstacle's falloff, e.g. just above a
  // surface): at a local minimum as VoxPoser's does (no neighbour cheaper than the current voxel
  // plus `local_minimum_tolerance`), or after `stall_steps` steps without lowering the path's
  // lowest cost by that tolerance. It then ends with a straight move from the lowest voxel so far
  // to the target, provided that move keeps to unblocked voxels; otherwise it goes on.
  int max_steps = 300;
  int neighbourhood_radius = 2;
  double visited_penalty = 1.0;
  double local_minimum_tolerance = 0.001;
  int stall_steps = 10;
  // Hard constraint on top of the soft obstacle cost: the path never enters an occupied voxel
  // (other than the start's and the target's) nor, except near the start and target voxels
  // (within clearance + neighbourhood radius, where the skills' poses may be close to contact),
  // a voxel within this distance (metres, per axis, rounded up to whole voxels) of an occupied
  // voxel. Negative: no hard constraint at all.
  double clearance = 0.02;
  // Voxels the arm cannot reach are blocked too (same exemptions near the ends); the approach
  // axis at a voxel is interpolated between the two poses' by the voxel's progress from start to
  // target. Since the skills' poses are reachable whatever the proxy says, a voxel is blocked
  // only when it lies further beyond the radius than the less reachable of the two ends.
  ReachLimit reach;
  // A greedy descent stuck in a wide basin (in front of a large obstacle it fills the basin
  // voxel by voxel) is followed by a weighted A* search over the same grid: 26-connected moves
  // costing length * (1 + search_obstacle_gain * obstacle), the same blocked voxels, the
  // straight-line distance times search_heuristic_weight (>= 1; 1 = optimal, larger expands
  // fewer voxels) as heuristic, at most search_max_expansions voxels expanded. Off: the plan
  // fails with kNoPath.
  bool fallback_search = true;
  double search_obstacle_gain = 2.0;
  double search_heuristic_weight = 2.0;
  int search_max_expansions = 300000;
  // The voxel path is resampled every `resample_spacing` metres and smoothed by a centred moving
  // average over `smoothing_window` samples (odd; 1 = none). The window is halved until no
  // smoothed sample enters a blocked voxel.
  double resample_spacing = 0.01;
  int smoothing_window = 7;
};

enum class ChainingStatus {
  kOk,        // a path reached the target; `poses` holds the K chaining poses
  kDisabled,  // K = 0: no poses, direct move
  kNoPath,    // neither the descent nor the fallback search reached the target
};
// "ok", "disabled", "no_path".
const char* ChainingStatusName(ChainingStatus status);

// A voxel path found by the greedy descent or the fallback search.
struct VoxelPath {
  bool reached = false;
  std::vector<VoxelIndex> voxels;  // start first; the target last when reached
  std::string message;             // why the target was not reached
  int expansions = 0;              // voxels expanded (search) or steps taken (descent)
  bool straight_finish = false;    // the descent got stuck and ended with a straight move
};

// Greedy descent over `map`'s cost from the voxel of `from` to that of `to` (positions clamped
// into the grid; the map's targets must already be set, normally to `to`). Throws
// std::invalid_argument for invalid options (naming the field).
VoxelPath GreedyDescent(CostMap& map, const Pose& from, const Pose& to,
                        const ChainingOptions& options = {});
// The A* fallback over the same grid and blocked voxels (see ChainingOptions.fallback_search).
VoxelPath SearchPath(CostMap& map, const Pose& from, const Pose& to,
                     const ChainingOptions& options = {});
// True when the voxel is closed to paths from `from` to `to`: occupied (and not an end voxel), or,
// away from both ends, within the clearance of an occupied voxel or beyond the reach limit.
bool VoxelBlocked(CostMap& map, const VoxelIndex& v, const Pose& from, const Pose& to,
                  const ChainingOptions& options = {});

// Total length of a polyline (metres).
double PathLength(const std::vector<Eigen::Vector3d>& path);
// The polyline resampled at equal arc-length steps of at most `spacing` (endpoints kept).
std::vector<Eigen::Vector3d> ResamplePath(const std::vector<Eigen::Vector3d>& path, double spacing);
// Centred moving average over `window` samples (odd), shrinking near the ends so that the
// endpoints stay fixed.
std::vector<Eigen::Vector3d> SmoothPath(const std::vector<Eigen::Vector3d>& path, int window);
// The point at arc length `s` along the polyline (clamped to [0, length]).
Eigen::Vector3d PointAtArcLength(const std::vector<Eigen::Vector3d>& path, double s);

// `count` poses at arc lengths i / (count + 1) of the path (i = 1..count, endpoints excluded),
// with orientations slerped from `from` to `to` by the same fraction. Empty for count <= 0.
std::vector<Pose> PosesAlongPath(const std::vector<Eigen::Vector3d>& path,
                                 const Eigen::Quaterniond& from, const Eigen::Quaterniond& to,
                                 int count);

struct ChainingPlan {
  ChainingStatus status = ChainingStatus::kDisabled;
  std::string message;
  Pose from, to;                       // the previous goal pose and the next start pose
  std::vector<VoxelIndex> voxel_path;  // raw descent or search path (also when it failed)
  std::vector<Eigen::Vector3d> path;   // smoothed, resampled; from.position .. to.position
  std::vector<Pose> poses;             // the K chaining poses; empty unless kOk
  std::string search;                  // "greedy" or "a_star" (the fallback), "" if none
  bool straight_finish = false;        // the descent ended with a straight move (see options)
  int smoothing_window = 0;            // window actually used
  bool target_clamped = false;         // `to` lay outside the grid (path ends at its border)
  double path_seconds = 0.0;           // wall-clock time of target map + descent + poses
  bool ok() const { return status == ChainingStatus::kOk; }
};

// Plans the chaining poses from `from` to `to` on a map whose obstacles are set: sets the map's
// target to `to`, descends from `from`'s voxel (positions outside the grid are clamped; the
// fallback search if the descent gets stuck), smooths and resamples the path and takes
// options.num_poses poses along it. K = 0 returns kDisabled
// without touching the map. Throws std::invalid_argument for invalid options or poses.
ChainingPlan PlanChaining(CostMap& map, const Pose& from, const Pose& to,
                          const ChainingOptions& options = {});

// The keyframe actions that move through `poses`: planned (RRT-Connect + FCL) moves that keep
// the gripper state `gripper_open` and check collisions.
std::vector<motion::KeyframeAction> ChainingActions(const std::vector<Pose>& poses,
                                                    bool gripper_open);

struct ChainingExecutionOptions {
  // Also move to the plan's `to` pose after the chaining poses (the scheduler normally lets the
  // next skill's policy execute its start pose itself).
  bool move_to_target = false;
  // A chaining pose the executor refuses before moving (unreachable, no IK, colliding goal,
  // planning timeout) is skipped and counted; the transition goes on with the next pose. Off:
  // the refusal ends the transition.
  bool skip_infeasible_poses = true;
  // When the descent found no path (kNoPath), move without chaining poses as with K = 0 and say
  // so in the result (fell_back_direct). Off: fail with kPlanningTimeout.
  bool direct_when_no_path = true;
};

struct ChainingResult {
  // kReached when every executed move reached its pose, else the status of the failed move.
  motion::ExecutionStatus status = motion::ExecutionStatus::kReached;
  std::string message;
  ChainingPlan plan;
  std::vector<motion::ExecutionResult> moves;  // one per attempted action, in order
  int skipped = 0;                             // chaining poses skipped as infeasible
  bool fell_back_direct = false;               // kNoPath handled as a direct move
  double cost_map_seconds = 0.0;               // fusing the clouds + blur (SkillChainer only)
  bool ok() const { return status == motion::ExecutionStatus::kReached; }
};

// Executes a plan's chaining poses (and, if asked, its target) with `executor`, keeping the
// commanded gripper state. K = 0 (kDisabled) executes nothing unless move_to_target.
ChainingResult ExecuteChaining(motion::KeyframeExecutor& executor, const ChainingPlan& plan,
                               const ChainingExecutionOptions& options = {},
                               const robot::StepObserver& observer = nullptr);

// The geoms whose points are not obstacles for chaining: the robot's (subtree of `robot_root`)
// and those of the held bodies (e.g. KeyframeExecutor::GraspedBodies()).
std::vector<int32_t> RobotAndHeldGeoms(const mjModel* model, const std::vector<int>& held_bodies,
                                       const std::string& robot_root = "panda_link0");

// What the scheduler calls between two skills: owns the cost map (its buffers are reused across
// transitions), builds it from the observation's camera frames, plans and executes.
class SkillChainer {
 public:
  // Throws std::invalid_argument for invalid options.
  explicit SkillChainer(const CostMapOptions& map_options = {}, const ChainingOptions& options = {},
                        const ChainingExecutionOptions& execution = {});

  // Builds the obstacle map from `frames` without the points of `excluded_geoms` and plans from
  // `from` (the previous skill's goal pose) to `to` (the next skill's start pose). K = 0 skips
  // the map entirely.
  ChainingPlan Plan(const std::vector<render::CameraFrame>& frames,
                    const std::vector<int32_t>& excluded_geoms, const Pose& from, const Pose& to);
  // Plan() and ExecuteChaining() in one call; the excluded geoms are the robot's and those of the
  // bodies `executor` holds, and the reach limit's shoulder is the executor's.
  ChainingResult Chain(motion::KeyframeExecutor& executor,
                       const std::vector<render::CameraFrame>& frames, const Pose& from,
                       const Pose& to, const robot::StepObserver& observer = nullptr);
  // Chain() with the held bodies given (e.g. perceived from the observation) instead of read
  // from the executor's finger contacts.
  ChainingResult ChainHolding(motion::KeyframeExecutor& executor,
                              const std::vector<render::CameraFrame>& frames,
                              const std::vector<int>& held_bodies, const Pose& from,
                              const Pose& to, const robot::StepObserver& observer = nullptr);

  // The cost map of the last Plan() (for inspection and plots).
  CostMap& cost_map() { return map_; }
  const ChainingOptions& options() const { return options_; }
  const ChainingExecutionOptions& execution_options() const { return execution_; }
  // Wall-clock seconds of the last obstacle-map build (fusion + voxelisation + blur).
  double last_cost_map_seconds() const { return cost_map_seconds_; }

 private:
  ChainingPlan PlanWith(const ChainingOptions& options,
                        const std::vector<render::CameraFrame>& frames,
                        const std::vector<int32_t>& excluded_geoms, const Pose& from,
                        const Pose& to);

  CostMap map_;
  ChainingOptions options_;
  ChainingExecutionOptions execution_;
  double cost_map_seconds_ = 0.0;
};

}  // namespace decobench::deco
