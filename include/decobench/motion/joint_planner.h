// Joint-space motion planning for the Panda arm: OMPL RRT-Connect on the 7 arm joints with state
// validity from a CollisionWorld, followed by deterministic shortcutting and re-validation.
#pragma once

#include <decobench/motion/collision_world.h>

#include <cstdint>
#include <string>
#include <vector>

namespace decobench::motion {

enum class PlanStatus {
  kSolved,        // `waypoints` is a collision-free path from start to goal
  kInvalidStart,  // the start configuration is in collision (message names the pair)
  kInvalidGoal,   // the goal configuration is in collision (message names the pair)
  kOutOfBounds,   // start or goal violates a joint limit (message names the joint)
  kTimeout,       // no path found before the deadline
  kFailed,        // internal failure (e.g. the simplified path failed re-validation twice)
};

// Name of a status, e.g. "kTimeout".
const char* PlanStatusName(PlanStatus status);

struct PlanResult {
  PlanStatus status = PlanStatus::kFailed;
  // Joint-space waypoints; first == start and last == goal exactly. Consecutive waypoints are
  // joined by straight joint-space segments that were checked at the planner's resolution.
  // Empty unless status == kSolved.
  std::vector<JointVector> waypoints;
  // Wall-clock time spent in Plan(), validation and simplification included.
  double planning_time_s = 0.0;
  std::string message;
};

struct JointPlannerOptions {
  // No point of the robot (or of an attached body) moves more than this between two checked
  // states of a segment. The per-segment step count is derived from CollisionWorld::SweepBound()
  // (a conservative bound), so a 1 cm obstacle cannot be passed through unseen by any geom.
  double max_step_m = 0.01;
  // RRT-Connect extension length in joint-space L2 (radians); <= 0 uses OMPL's default
  // (20% of the joint-space diagonal).
  double range = 0.0;
  // Start/goal may violate a joint limit by up to this much (radians, e.g. simulator limit
  // penetration): the planner then plans from/to the clamped value and keeps the exact start/goal
  // as the end waypoints. Larger violations give kOutOfBounds.
  double bounds_tolerance = 1e-3;
  // Maximum number of random shortcut attempts during simplification, after the greedy vertex
  // reduction pass (0: greedy pass only).
  int shortcut_iterations = 20;
};

// Per-call planning parameters.
struct PlanRequest {
  // Wall-clock budget for the whole call (search + simplification): a guard against hangs. The
  // final re-validation of the returned path runs after it and is bounded by the path length.
  double timeout_s = 1.0;
  // Budget of state checks for the search (0: none). Unlike the wall-clock budget it does not
  // depend on the machine's load, so a search that ends by it ends the same way on every run.
  long max_checks = 0;
  // Seed of every random choice (sampling and shortcutting). Same seed, same world state and same
  // start/goal give the same path, unless the wall-clock deadline interrupts the search or
  // simplification (max_checks never makes a difference between runs).
  std::uint64_t seed = 1;
  // Run shortcutting after the search.
  bool simplify = true;
};

// RRT-Connect planner over a CollisionWorld. Holds a reference to the world, which must outlive
// it; the planner sees the world's current synced scene, attachments and point cloud at each call.
//
// Determinism: OMPL's global seed (ompl::RNG::setSeed) can only be set once per process and every
// RNG created afterwards draws a new seed from a global sequence, so it is not used. Instead each
// Plan() call installs a state sampler driven by its own std::mt19937_64 seeded from
// PlanRequest::seed, uses linear (exact, RNG-free) nearest-neighbour search in RRT-Connect, and
// shortcuts with our own seeded routine instead of ompl::geometric::PathSimplifier (whose RNG is
// private). No other OMPL randomness is involved in RRT-Connect.
//
// Not thread-safe (the CollisionWorld is not); use one world + planner per thread.
// The first JointPlanner constructed raises OMPL's global log level to LOG_WARN (OMPL otherwise
// prints INFO lines on every plan); set ompl::msg::setLogLevel() afterwards to change it.
class JointPlanner {
 public:
  // Creates a planner over `world` with the world's arm joint limits; throws std::invalid_argument
  // for non-positive max_step_m.
  explicit JointPlanner(const CollisionWorld& world, JointPlannerOptions options = {});
  ~JointPlanner();
  JointPlanner(const JointPlanner&) = delete;
  JointPlanner& operator=(const JointPlanner&) = delete;

  // Plans a collision-free joint path from `start` to `goal`. A straight segment is tried first.
  // Overruns the request's timeout by at most one segment check plus the final path validation.
  PlanResult Plan(const JointVector& start, const JointVector& goal,
                  const PlanRequest& request = {}) const;

  // True when the straight joint-space segment a -> b stays within the joint limits and is
  // collision-free at the planner's resolution (both endpoints included).
  bool SegmentValid(const JointVector& a, const JointVector& b) const;
  // True when every consecutive segment of `path` is valid (see SegmentValid); a single
  // configuration is checked as a point. Use it for Cartesian paths sampled into joint space.
  bool PathValid(const std::vector<JointVector>& path) const;
  // Number of intermediate checks SegmentValid() uses between a and b (>= 1).
  int SegmentSteps(const JointVector& a, const JointVector& b) const;
  // True when q is within the joint limits (no tolerance) and collision-free.
  bool StateValid(const JointVector& q) const;

  // The options the planner was built with.
  const JointPlannerOptions& options() const { return options_; }
  // The collision world the planner checks against.
  const CollisionWorld& world() const { return world_; }

 private:
  const CollisionWorld& world_;
  JointPlannerOptions options_;
};

}  // namespace decobench::motion
