// Checks of atomic-task labels on a simulator state: the atomic task's success predicates (bound
// for a chain step's fields), the gripper engaging the body the skill acts on (the sound check of
// a closing half interaction), and the frame goal poses are expressed in.
#pragma once

#include <decobench/robot/panda.h>
#include <decobench/sim/pose.h>
#include <decobench/sim/simulation.h>
#include <decobench/task/task_spec.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace decobench::decompose {

// What an atomic task's hand acts on (docs/decomposition.md lists the choice per task).
struct InteractionTarget {
  // Body (template over the task's fields) the closed gripper must engage, e.g. "drawer_{o}"
  // (whose geoms include the handle), "{object}", "{g}", "broom".
  std::string body;
  // true: both fingers touch `body` once the fingers have settled; false (pushing with a closed
  // hand, as close_drawer does): the TCP is within `near_distance` of one of `body`'s geoms.
  bool grasp = true;
  double near_distance = 0.05;
  // Goal poses are stored relative to this site or body (template), read from the state at the
  // segment's last keyframe.
  bool frame_is_site = true;
  std::string frame;
};

// The interaction target of an atomic task; throws std::invalid_argument listing the tasks that
// have one when `atomic_task` has none.
const InteractionTarget& TargetOf(const std::string& atomic_task);
// Atomic task ids with a declared interaction target, sorted.
std::vector<std::string> TasksWithTargets();

// The result of one check: ok, or why not.
struct CheckResult {
  bool ok = true;
  std::string reason;
};

// Distance from `point` (world) to the nearest geom of body `body` (0 inside): exact for boxes,
// spheres and capsules, bounding spheres for other geom types. Positions must be current.
double DistanceToBody(const mjModel* m, const mjData* d, int body, const Eigen::Vector3d& point);

// Binds atomic tasks to one compiled scene model, lazily and cached. Not thread-safe.
class AtomicChecks {
 public:
  // Every atomic task of `registry` may be checked on `model` (bound on first use).
  AtomicChecks(const task::TaskRegistry& registry, sim::ModelPtr model);
  ~AtomicChecks();

  // The model the checks are bound to.
  const sim::ModelPtr& model() const { return model_; }

  // True when every success predicate of `atomic_task` (bound for `fields`) holds in `sim`'s
  // current state; `explain` (optional) receives one line per predicate with its value. Throws
  // task::TaskSpecError when the task cannot be bound to this scene.
  bool Succeeded(const sim::Simulation& sim, const std::string& atomic_task, const task::Fields& fields,
                 std::string* explain = nullptr);

  // The closing half is right: the gripper is closed and engages the task's target body (see
  // InteractionTarget) in `sim`'s current state.
  CheckResult Engaged(const sim::Simulation& sim, const std::string& atomic_task, const task::Fields& fields);

  // The world pose of the task's goal frame in `sim`'s current state, and its name.
  Pose GoalFrame(const sim::Simulation& sim, const std::string& atomic_task, const task::Fields& fields,
                 std::string* name = nullptr);

 private:
  struct Bound;
  Bound& Get(const std::string& atomic_task, const task::Fields& fields);

  const task::TaskRegistry& registry_;
  sim::ModelPtr model_;
  robot::PandaHandles handles_;
  std::map<std::string, std::unique_ptr<task::BoundTask>> tasks_;
  std::map<std::string, std::unique_ptr<Bound>> bound_;  // by task id + fields
};

}  // namespace decobench::decompose
