#include <decobench/deco/chaining.h>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <unordered_map>

namespace decobench::deco {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

int Chebyshev(const VoxelIndex& a, const VoxelIndex& b) { return (a - b).cwiseAbs().maxCoeff(); }

void Validate(const ChainingOptions& o) {
  if (o.num_poses < 0) {
    throw std::invalid_argument(fmt::format(
        "ChainingOptions.num_poses must be >= 0 (0 disables chaining), got {}", o.num_poses));
  }
  if (o.max_steps < 1) {
    throw std::invalid_argument(
        fmt::format("ChainingOptions.max_steps must be >= 1, got {}", o.max_steps));
  }
  if (o.neighbourhood_radius < 1) {
    throw std::invalid_argument(fmt::format(
        "ChainingOptions.neighbourhood_radius must be >= 1 voxel, got {}", o.neighbourhood_radius));
  }
  if (!std::isfinite(o.visited_penalty) || o.visited_penalty < 0) {
    throw std::invalid_argument(fmt::format(
        "ChainingOptions.visited_penalty must be finite and >= 0, got {}", o.visited_penalty));
  }
  if (o.stall_steps < 1) {
    throw std::invalid_argument(
        fmt::format("ChainingOptions.stall_steps must be >= 1, got {}", o.stall_steps));
  }
  if (!std::isfinite(o.local_minimum_tolerance)) {
    throw std::invalid_argument("ChainingOptions.local_minimum_tolerance must be finite");
  }
  if (!std::isfinite(o.clearance)) {
    throw std::invalid_argument("ChainingOptions.clearance must be finite");
  }
  if (!(o.resample_spacing > 0) || !std::isfinite(o.resample_spacing)) {
    throw std::invalid_argument(
        fmt::format("ChainingOptions.resample_spacing must be > 0 m, got {}", o.resample_spacing));
  }
  if (o.reach.enabled && (!o.reach.shoulder.allFinite() || !std::isfinite(o.reach.wrist_offset) ||
                          !(o.reach.radius > 0) || !std::isfinite(o.reach.radius))) {
    throw std::invalid_argument(
        "ChainingOptions.reach: shoulder and wrist_offset must be finite and radius > 0");
  }
  if (!std::isfinite(o.search_obstacle_gain) || o.search_obstacle_gain < 0) {
    throw std::invalid_argument(
        fmt::format("ChainingOptions.search_obstacle_gain must be finite and >= 0, got {}",
                    o.search_obstacle_gain));
  }
  if (!(o.search_heuristic_weight >= 1) || !std::isfinite(o.search_heuristic_weight)) {
    throw std::invalid_argument(fmt::format(
        "ChainingOptions.search_heuristic_weight must be >= 1, got {}", o.search_heuristic_weight));
  }
  if (o.search_max_expansions < 1) {
    throw std::invalid_argument(fmt::format(
        "ChainingOptions.search_max_expansions must be >= 1, got {}", o.search_max_expansions));
  }
  if (o.smoothing_window < 1 || o.smoothing_window % 2 == 0) {
    throw std::invalid_argument(fmt::format(
        "ChainingOptions.smoothing_window must be odd and >= 1, got {}", o.smoothing_window));
  }
}

// Clearance in whole voxels per axis (-1 per axis when the hard constraint is off).
Eigen::Vector3i ClearanceVoxels(const CostMap& map, double clearance) {
  if (clearance < 0) return Eigen::Vector3i::Constant(-1);
  Eigen::Vector3i r;
  for (int a = 0; a < 3; ++a) {
    // The small slack keeps 0.02 / 0.01 at 2 voxels despite rounding.
    r[a] = static_cast<int>(std::ceil(clearance / map.grid().voxel_size()[a] - 1e-9));
  }
  return r;
}

// Which voxels a path from `from` to `to` may not enter: the clearance mask and the voxels
// beyond the reach limit, minus the zones around the start and target voxels.
class Blocker {
 public:
  Blocker(CostMap& map, const Pose& from, const Pose& to, const ChainingOptions& options)
      : map_(map),
        grid_(map.grid()),
        start_(map.grid().ClampedVoxelOf(from.position)),
        target_(map.grid().ClampedVoxelOf(to.position)),
        from_(from.position),
        to_(to.position),
        from_axis_(from.orientation * Eigen::Vector3d::UnitZ()),
        to_axis_(to.orientation * Eigen::Vector3d::UnitZ()),
        reach_(options.reach) {
    const Eigen::Vector3i r = ClearanceVoxels(map, options.clearance);
    if (r.x() >= 0) mask_ = &map.ClearanceMask(r);
    occupancy_check_ = r.x() >= 0;
    exempt_ = std::max(0, r.maxCoeff()) + options.neighbourhood_radius;
    // The skills' own poses are reachable (with their tilts) even where the wrist-sphere proxy
    // says they are not: allow every voxel at least as reachable as the less reachable end.
    allowed_excess_ =
        std::max({0.0, ReachExcess(from_), ReachExcess(to_), ReachExcess(grid_.Centre(start_)),
                  ReachExcess(grid_.Centre(target_))});
  }
  const VoxelIndex& start() const { return start_; }
  // True when every voxel along the segment a -> b (sampled every half voxel) is unblocked.
  bool SegmentClear(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    const double step = 0.5 * grid_.voxel_size().minCoeff();
    const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
    for (int i = 0; i <= n; ++i) {
      const std::optional<VoxelIndex> v = grid_.VoxelOf(a + (b - a) * (static_cast<double>(i) / n));
      if (v && Blocked(*v)) return false;
    }
    return true;
  }
  const VoxelIndex& target() const { return target_; }

  bool Blocked(const VoxelIndex& v) const {
    // Voxels holding points are never entered (but the ends themselves may hold some).
    if (occupancy_check_ && map_.Occupied(v) && v != start_ && v != target_) return true;
    // Near the ends the skills' poses rule: they may be close to contact or at the edge of the
    // reach.
    if (Chebyshev(v, start_) <= exempt_ || Chebyshev(v, target_) <= exempt_) return false;
    if (mask_ && (*mask_)[grid_.Linear(v)]) return true;
    return reach_.enabled && ReachExcess(grid_.Centre(v)) > allowed_excess_;
  }
  // How far (m) the wrist (the TCP moved back along the approach axis, interpolated by progress
  // from start to target) lies beyond the reach radius; <= 0 inside.
  double ReachExcess(const Eigen::Vector3d& p) const {
    const double ds = (p - from_).norm(), dt = (p - to_).norm();
    const double f = ds + dt > 0 ? ds / (ds + dt) : 0.0;
    Eigen::Vector3d axis = (1 - f) * from_axis_ + f * to_axis_;
    const double n = axis.norm();
    axis = n > 1e-6 ? Eigen::Vector3d(axis / n) : from_axis_;
    return (p - reach_.wrist_offset * axis - reach_.shoulder).norm() - reach_.radius;
  }

 private:
  const CostMap& map_;
  const VoxelGrid& grid_;
  const std::vector<uint8_t>* mask_ = nullptr;
  bool occupancy_check_ = false;
  VoxelIndex start_, target_;
  Eigen::Vector3d from_, to_, from_axis_, to_axis_;
  ReachLimit reach_;
  int exempt_ = 0;
  double allowed_excess_ = 0.0;
};

// Per-voxel A* state, reset sparsely.
struct SearchScratch {
  std::vector<float> g;
  std::vector<int> parent;
  std::vector<uint8_t> closed;
  std::vector<int> touched;
  void Reset(int count) {
    if (static_cast<int>(g.size()) != count) {
      g.assign(count, std::numeric_limits<float>::infinity());
      parent.assign(count, -1);
      closed.assign(count, 0);
      touched.clear();
      return;
    }
    for (int i : touched) {
      g[i] = std::numeric_limits<float>::infinity();
      parent[i] = -1;
      closed[i] = 0;
    }
    touched.clear();
  }
};

void ValidatePoses(const Pose& from, const Pose& to, const char* what) {
  if (!from.position.allFinite() || !to.position.allFinite()) {
    throw std::invalid_argument(fmt::format("{}: the from/to positions must be finite", what));
  }
  ValidateUnitQuaternion(from.orientation, fmt::format("{} from.orientation", what));
  ValidateUnitQuaternion(to.orientation, fmt::format("{} to.orientation", what));
}

}  // namespace

const char* ChainingStatusName(ChainingStatus status) {
  switch (status) {
    case ChainingStatus::kOk: return "ok";
    case ChainingStatus::kDisabled: return "disabled";
    case ChainingStatus::kNoPath: return "no_path";
  }
  return "unknown";
}

VoxelPath GreedyDescent(CostMap& map, const Pose& from, const Pose& to,
                        const ChainingOptions& options) {
  Validate(options);
  ValidatePoses(from, to, "GreedyDescent");
  const VoxelGrid& grid = map.grid();
  const Blocker blocker(map, from, to, options);
  const VoxelIndex start = blocker.start(), target = blocker.target();
  const int r = options.neighbourhood_radius;
  const float penalty = static_cast<float>(options.visited_penalty);
  std::unordered_map<int, int> visits;

  VoxelPath result;
  result.voxels.push_back(start);
  VoxelIndex current = start;
  ++visits[grid.Linear(current)];
  float lowest_cost = map.Cost(start);  // the lowest cost on the path so far, at lowest_step
  int lowest_step = 0;
  for (int step = 0; step <= options.max_steps; ++step) {
    if (Chebyshev(current, target) <= r) {
      if (current != target) result.voxels.push_back(target);
      result.reached = true;
      return result;
    }
    if (step == options.max_steps) break;
    // The cheapest neighbour, visits penalised; ties go to the first in the fixed scan order.
    float best_cost = std::numeric_limits<float>::infinity();
    VoxelIndex best = current;
    for (int dz = -r; dz <= r; ++dz) {
      for (int dy = -r; dy <= r; ++dy) {
        for (int dx = -r; dx <= r; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          const VoxelIndex n = current + VoxelIndex(dx, dy, dz);
          if (!grid.Contains(n) || blocker.Blocked(n)) continue;
          float cost = map.Cost(n);
          auto it = visits.find(grid.Linear(n));
          if (it != visits.end()) cost += penalty * it->second;
          if (cost < best_cost) {
            best_cost = cost;
            best = n;
          }
        }
      }
    }
    if (best == current) {
      result.message = fmt::format(
          "greedy descent boxed in at voxel ({}, {}, {}) after {} steps: every neighbour is "
          "blocked (obstacle clearance or reach)",
          current.x(), current.y(), current.z(), step);
      return result;
    }
    // Stop criteria: VoxPoser's local minimum (no neighbour cheaper than here, visits counted),
    // or a stall (the lowest cost so far not improved for stall_steps steps: a flat basin the
    // walk would otherwise fill). Both mean the target lies inside an obstacle's falloff, e.g.
    // just above a surface; the path then goes straight to the target from the lowest voxel so
    // far (the wandering after it is dropped), provided that move keeps to unblocked voxels.
    // Otherwise the descent goes on.
    const bool local_minimum =
        step > 0 && best_cost >= map.Cost(current) + options.local_minimum_tolerance;
    const bool stalled = step - lowest_step >= options.stall_steps;
    if ((local_minimum || stalled) &&
        blocker.SegmentClear(grid.Centre(result.voxels[lowest_step]), grid.Centre(target))) {
      result.voxels.resize(lowest_step + 1);
      result.voxels.push_back(target);
      result.reached = true;
      result.straight_finish = true;
      return result;
    }
    current = best;
    result.voxels.push_back(current);
    ++result.expansions;
    ++visits[grid.Linear(current)];
    if (map.Cost(current) < lowest_cost - options.local_minimum_tolerance) {
      lowest_cost = map.Cost(current);
      lowest_step = step + 1;
    }
  }
  result.message =
      fmt::format("greedy descent did not reach the target within {} steps (ended {:.3f} m away)",
                  options.max_steps, (grid.Centre(current) - grid.Centre(target)).norm());
  return result;
}

VoxelPath SearchPath(CostMap& map, const Pose& from, const Pose& to,
                     const ChainingOptions& options) {
  Validate(options);
  ValidatePoses(from, to, "SearchPath");
  const VoxelGrid& grid = map.grid();
  const Blocker blocker(map, from, to, options);
  const VoxelIndex start = blocker.start(), target = blocker.target();
  const Eigen::Vector3d h = grid.voxel_size();
  const Eigen::Vector3d goal = grid.Centre(target);
  const float gain = static_cast<float>(options.search_obstacle_gain);
  const float weight = static_cast<float>(options.search_heuristic_weight);

  // The 26 unit moves and their lengths.
  std::vector<std::pair<VoxelIndex, float>> moves;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        if (dx || dy || dz) {
          moves.push_back({VoxelIndex(dx, dy, dz),
                           static_cast<float>(Eigen::Vector3d(dx, dy, dz).cwiseProduct(h).norm())});
        }
  // Flat arrays over the grid, kept per thread between calls (fresh pages would cost more than
  // the search) and reset through the list of touched voxels.
  thread_local SearchScratch scratch;
  scratch.Reset(grid.count());
  std::vector<float>& g = scratch.g;
  std::vector<int>& parent = scratch.parent;
  std::vector<uint8_t>& closed = scratch.closed;
  using Entry = std::pair<float, int>;  // (f, linear index); ties by index: deterministic
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> open;
  const int s = grid.Linear(start), t = grid.Linear(target);
  g[s] = 0.0f;
  scratch.touched.push_back(s);
  open.push({weight * static_cast<float>((grid.Centre(start) - goal).norm()), s});
  VoxelPath result;
  while (!open.empty()) {
    const int index = open.top().second;
    open.pop();
    if (closed[index]) continue;
    closed[index] = 1;
    if (index == t) {
      for (int i = t; i >= 0; i = parent[i]) result.voxels.push_back(grid.FromLinear(i));
      std::reverse(result.voxels.begin(), result.voxels.end());
      result.reached = true;
      return result;
    }
    if (++result.expansions > options.search_max_expansions) {
      result.message =
          fmt::format("A* search gave up after {} expansions", options.search_max_expansions);
      return result;
    }
    const VoxelIndex v = grid.FromLinear(index);
    for (const auto& [step, length] : moves) {
      const VoxelIndex n = v + step;
      if (!grid.Contains(n)) continue;
      const int ni = grid.Linear(n);
      if (closed[ni] || blocker.Blocked(n)) continue;
      const float ng = g[index] + length * (1.0f + gain * map.Obstacle(n));
      if (ng >= g[ni]) continue;
      if (std::isinf(g[ni])) scratch.touched.push_back(ni);
      g[ni] = ng;
      parent[ni] = index;
      open.push({ng + weight * static_cast<float>((grid.Centre(n) - goal).norm()), ni});
    }
  }
  result.message = "A* search: no unblocked path to the target (it is enclosed)";
  return result;
}

bool VoxelBlocked(CostMap& map, const VoxelIndex& v, const Pose& from, const Pose& to,
                  const ChainingOptions& options) {
  return map.grid().Contains(v) && Blocker(map, from, to, options).Blocked(v);
}

double PathLength(const std::vector<Eigen::Vector3d>& path) {
  double length = 0.0;
  for (size_t i = 1; i < path.size(); ++i) length += (path[i] - path[i - 1]).norm();
  return length;
}

Eigen::Vector3d PointAtArcLength(const std::vector<Eigen::Vector3d>& path, double s) {
  if (path.empty()) throw std::invalid_argument("PointAtArcLength: empty path");
  if (s <= 0.0) return path.front();
  double travelled = 0.0;
  for (size_t i = 1; i < path.size(); ++i) {
    const double segment = (path[i] - path[i - 1]).norm();
    if (travelled + segment >= s && segment > 0.0) {
      return path[i - 1] + (s - travelled) / segment * (path[i] - path[i - 1]);
    }
    travelled += segment;
  }
  return path.back();
}

std::vector<Eigen::Vector3d> ResamplePath(const std::vector<Eigen::Vector3d>& path,
                                          double spacing) {
  if (!(spacing > 0)) {
    throw std::invalid_argument(fmt::format("ResamplePath: spacing must be > 0, got {}", spacing));
  }
  if (path.size() < 2) return path;
  const double length = PathLength(path);
  const int segments = std::max(1, static_cast<int>(std::ceil(length / spacing - 1e-9)));
  std::vector<Eigen::Vector3d> out;
  out.reserve(segments + 1);
  // Walk the polyline once instead of searching from the start for every sample.
  size_t i = 1;
  double travelled = 0.0;  // arc length at path[i - 1]
  for (int n = 0; n <= segments; ++n) {
    const double s = length * n / segments;
    while (i + 1 < path.size() && travelled + (path[i] - path[i - 1]).norm() < s) {
      travelled += (path[i] - path[i - 1]).norm();
      ++i;
    }
    const double segment = (path[i] - path[i - 1]).norm();
    const double u = segment > 0.0 ? std::clamp((s - travelled) / segment, 0.0, 1.0) : 1.0;
    out.push_back(path[i - 1] + u * (path[i] - path[i - 1]));
  }
  out.front() = path.front();
  out.back() = path.back();
  return out;
}

std::vector<Eigen::Vector3d> SmoothPath(const std::vector<Eigen::Vector3d>& path, int window) {
  if (window < 1 || window % 2 == 0) {
    throw std::invalid_argument(
        fmt::format("SmoothPath: window must be odd and >= 1, got {}", window));
  }
  const int n = static_cast<int>(path.size());
  std::vector<Eigen::Vector3d> out(path.size());
  for (int i = 0; i < n; ++i) {
    const int h = std::min({window / 2, i, n - 1 - i});
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int j = i - h; j <= i + h; ++j) sum += path[j];
    out[i] = sum / (2 * h + 1);
  }
  return out;
}

std::vector<Pose> PosesAlongPath(const std::vector<Eigen::Vector3d>& path,
                                 const Eigen::Quaterniond& from, const Eigen::Quaterniond& to,
                                 int count) {
  std::vector<Pose> poses;
  if (count <= 0) return poses;
  if (path.empty()) throw std::invalid_argument("PosesAlongPath: empty path");
  const double length = PathLength(path);
  const Eigen::Quaterniond a = from.normalized(), b = to.normalized();
  for (int i = 1; i <= count; ++i) {
    const double t = static_cast<double>(i) / (count + 1);
    Pose pose;
    pose.position = PointAtArcLength(path, t * length);
    pose.orientation = a.slerp(t, b).normalized();
    poses.push_back(pose);
  }
  return poses;
}

ChainingPlan PlanChaining(CostMap& map, const Pose& from, const Pose& to,
                          const ChainingOptions& options) {
  Validate(options);
  ValidatePoses(from, to, "PlanChaining");
  const auto t0 = Clock::now();
  ChainingPlan plan;
  plan.from = from;
  plan.to = to;
  if (options.num_poses == 0) {
    plan.status = ChainingStatus::kDisabled;
    plan.message = "chaining disabled (num_poses = 0): direct move";
    plan.path = {from.position, to.position};
    return plan;
  }
  const VoxelGrid& grid = map.grid();
  map.SetTargets({to.position});
  plan.target_clamped = map.targets_clamped();
  VoxelPath found = GreedyDescent(map, from, to, options);
  plan.search = "greedy";
  std::string why = found.message;
  if (!found.reached && options.fallback_search) {
    found = SearchPath(map, from, to, options);
    plan.search = "a_star";
    why += found.reached ? "" : "; " + found.message;
  }
  plan.voxel_path = found.voxels;
  plan.straight_finish = found.straight_finish;
  if (!found.reached) {
    plan.status = ChainingStatus::kNoPath;
    plan.message = why;
    plan.path_seconds = Seconds(t0);
    return plan;
  }

  // Voxel centres, with the exact poses at the ends.
  std::vector<Eigen::Vector3d> raw;
  raw.reserve(found.voxels.size() + 2);
  raw.push_back(from.position);
  for (size_t i = 1; i + 1 < found.voxels.size(); ++i) raw.push_back(grid.Centre(found.voxels[i]));
  raw.push_back(to.position);
  const std::vector<Eigen::Vector3d> dense = ResamplePath(raw, options.resample_spacing);

  const Blocker blocker(map, from, to, options);
  auto enters_blocked = [&](const std::vector<Eigen::Vector3d>& path) {
    for (const Eigen::Vector3d& p : path) {
      if (auto v = grid.VoxelOf(p); v && blocker.Blocked(*v)) return true;
    }
    return false;
  };
  int window = options.smoothing_window;
  std::vector<Eigen::Vector3d> smooth = SmoothPath(dense, window);
  while (window > 1 && enters_blocked(smooth)) {
    window = std::max(1, (window / 2) | 1);  // halve, staying odd
    smooth = SmoothPath(dense, window);
  }
  plan.smoothing_window = window;
  plan.path = ResamplePath(smooth, options.resample_spacing);
  plan.poses = PosesAlongPath(plan.path, from.orientation, to.orientation, options.num_poses);
  plan.status = ChainingStatus::kOk;
  plan.message =
      fmt::format("{} chaining poses along a {:.3f} m path ({}: {} voxels{}{})", plan.poses.size(),
                  PathLength(plan.path), plan.search, found.voxels.size(),
                  found.straight_finish ? ", straight from a local minimum" : "",
                  plan.search == "a_star" ? "; greedy: " + why : "");
  plan.path_seconds = Seconds(t0);
  return plan;
}

std::vector<motion::KeyframeAction> ChainingActions(const std::vector<Pose>& poses,
                                                    bool gripper_open) {
  std::vector<motion::KeyframeAction> actions;
  actions.reserve(poses.size());
  for (const Pose& pose : poses) {
    actions.push_back(
        {pose, gripper_open, /*ignore_collisions=*/false, motion::MotionMode::kPlanned});
  }
  return actions;
}

ChainingResult ExecuteChaining(motion::KeyframeExecutor& executor, const ChainingPlan& plan,
                               const ChainingExecutionOptions& options,
                               const robot::StepObserver& observer) {
  ChainingResult result;
  result.plan = plan;
  const bool gripper_open = executor.controller().gripper_commanded_open();
  std::vector<motion::KeyframeAction> actions;
  switch (plan.status) {
    case ChainingStatus::kOk: actions = ChainingActions(plan.poses, gripper_open); break;
    case ChainingStatus::kDisabled: break;
    case ChainingStatus::kNoPath:
      if (!options.direct_when_no_path) {
        result.status = motion::ExecutionStatus::kPlanningTimeout;
        result.message = "chaining found no path: " + plan.message;
        return result;
      }
      result.fell_back_direct = true;
      break;
  }
  const size_t chaining_count = actions.size();
  if (options.move_to_target) {
    actions.push_back({plan.to, gripper_open, false, motion::MotionMode::kPlanned});
  }
  for (size_t i = 0; i < actions.size(); ++i) {
    motion::ExecutionResult move = executor.Execute(actions[i], observer);
    result.moves.push_back(move);
    if (move.ok()) continue;
    const bool intermediate = i < chaining_count;
    const bool refused =
        move.sim_steps == 0 && (move.status == motion::ExecutionStatus::kUnreachable ||
                                move.status == motion::ExecutionStatus::kIkFailure ||
                                move.status == motion::ExecutionStatus::kCollision ||
                                move.status == motion::ExecutionStatus::kPlanningTimeout);
    if (intermediate && refused && options.skip_infeasible_poses) {
      ++result.skipped;
      continue;
    }
    result.status = move.status;
    result.message = fmt::format("{} {}/{} {}: {}: {}", intermediate ? "chaining pose" : "target",
                                 intermediate ? i + 1 : 1, intermediate ? chaining_count : 1,
                                 actions[i].tcp_pose.ToString(),
                                 motion::ExecutionStatusName(move.status), move.message);
    return result;
  }
  result.message = fmt::format(
      "{}{} of {} chaining poses executed{}{}", result.fell_back_direct ? "no path, direct: " : "",
      chaining_count - result.skipped, chaining_count,
      result.skipped ? fmt::format(" ({} infeasible skipped)", result.skipped) : "",
      options.move_to_target ? ", target reached" : "");
  return result;
}

std::vector<int32_t> RobotAndHeldGeoms(const mjModel* model, const std::vector<int>& held_bodies,
                                       const std::string& robot_root) {
  const int root = mj_name2id(model, mjOBJ_BODY, robot_root.c_str());
  if (root < 0) {
    throw std::invalid_argument(
        fmt::format("RobotAndHeldGeoms: the model has no body '{}' (the robot root)", robot_root));
  }
  std::vector<int32_t> geoms = SubtreeGeomIds(model, root);
  for (int body : held_bodies) {
    std::vector<int32_t> held = SubtreeGeomIds(model, body);
    geoms.insert(geoms.end(), held.begin(), held.end());
  }
  std::sort(geoms.begin(), geoms.end());
  geoms.erase(std::unique(geoms.begin(), geoms.end()), geoms.end());
  return geoms;
}

SkillChainer::SkillChainer(const CostMapOptions& map_options, const ChainingOptions& options,
                           const ChainingExecutionOptions& execution)
    : map_(map_options), options_(options), execution_(execution) {
  Validate(options_);
}

ChainingPlan SkillChainer::Plan(const std::vector<render::CameraFrame>& frames,
                                const std::vector<int32_t>& excluded_geoms, const Pose& from,
                                const Pose& to) {
  return PlanWith(options_, frames, excluded_geoms, from, to);
}

ChainingPlan SkillChainer::PlanWith(const ChainingOptions& options,
                                    const std::vector<render::CameraFrame>& frames,
                                    const std::vector<int32_t>& excluded_geoms, const Pose& from,
                                    const Pose& to) {
  cost_map_seconds_ = 0.0;
  if (options.num_poses > 0) {
    const auto t0 = Clock::now();
    map_.SetObstaclesFromFrames(frames, excluded_geoms);
    cost_map_seconds_ = Seconds(t0);
  }
  return PlanChaining(map_, from, to, options);
}

ChainingResult SkillChainer::Chain(motion::KeyframeExecutor& executor,
                                   const std::vector<render::CameraFrame>& frames, const Pose& from,
                                   const Pose& to, const robot::StepObserver& observer) {
  const std::vector<int> held =
      executor.GripperOpen() ? std::vector<int>{} : executor.GraspedBodies();
  return ChainHolding(executor, frames, held, from, to, observer);
}

ChainingResult SkillChainer::ChainHolding(motion::KeyframeExecutor& executor,
                                          const std::vector<render::CameraFrame>& frames,
                                          const std::vector<int>& held, const Pose& from,
                                          const Pose& to, const robot::StepObserver& observer) {
  const mjModel* model = executor.collision_world().model().get();
  ChainingOptions options = options_;
  options.reach.shoulder = executor.kinematics().ShoulderPosition();
  ChainingPlan plan = PlanWith(options, frames, RobotAndHeldGeoms(model, held), from, to);
  ChainingResult result = ExecuteChaining(executor, plan, execution_, observer);
  result.cost_map_seconds = cost_map_seconds_;
  return result;
}

}  // namespace decobench::deco
