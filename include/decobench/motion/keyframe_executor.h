// The action interface every policy uses: move the TCP to a keyframe pose, then set the gripper.
// IK -> collision-checked path (Cartesian line for short moves, RRT-Connect otherwise) ->
// minimum-jerk tracking with the joint servos -> gripper actuation, each wait on a step budget.
#pragma once

#include <decobench/motion/collision_world.h>
#include <decobench/motion/joint_planner.h>
#include <decobench/robot/controller.h>
#include <decobench/robot/kinematics.h>
#include <decobench/robot/trajectory.h>
#include <decobench/sim/pose.h>
#include <decobench/sim/simulation.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace decobench::motion {

enum class MotionMode {
  kAuto,     // Cartesian line when the move is short, else a planned joint path
  kLinear,   // straight line of the TCP in Cartesian space
  kPlanned,  // joint-space path (RRT-Connect unless collisions are ignored)
};

// One keyframe action, as RLBench keyframe policies emit it.
struct KeyframeAction {
  Pose tcp_pose;                   // target TCP pose in the world frame
  bool gripper_open = true;        // gripper state to reach after the move
  bool ignore_collisions = false;  // skip collision checking for this move (contact-rich moves)
  MotionMode mode = MotionMode::kAuto;
};

enum class ExecutionStatus {
  kReached,          // TCP within tolerance and gripper in the commanded state
  kUnreachable,      // target beyond the arm's reach
  kIkFailure,        // IK found no configuration within tolerance
  kPlanningTimeout,  // no collision-free path within the planning budget
  kCollision,        // every goal configuration or the only path collides; nothing was executed
  kDidNotSettle,     // the arm or gripper did not reach its target within the step budget
  kInvalidAction,    // NaN, non-unit quaternion, ...; nothing was executed
};

// Name of a status, e.g. "planning_timeout".
const char* ExecutionStatusName(ExecutionStatus status);

struct ExecutionResult {
  ExecutionStatus status = ExecutionStatus::kInvalidAction;
  std::string message;
  double position_error = 0.0;   // metres, final TCP vs target
  double rotation_error = 0.0;   // radians
  int sim_steps = 0;             // physics steps taken
  double planning_time_s = 0.0;  // wall-clock time in IK + planning
  std::string path_kind;         // "linear", "planned", "direct" or "" if nothing was executed
  bool ok() const { return status == ExecutionStatus::kReached; }
};

struct ExecutorOptions {
  double position_tolerance = 0.005;  // metres, for kReached
  double rotation_tolerance = 3.0 * M_PI / 180.0;
  double speed_scale = 1.0;            // fraction of the Panda's joint velocity limits
  double linear_speed = 0.5;           // m/s cap along Cartesian lines
  double auto_linear_distance = 0.12;  // kAuto uses a Cartesian line below this distance
  double cartesian_step = 0.005;       // metres between IK waypoints of a Cartesian line
  // Planning budget: state checks decide (the same on a busy machine as on an idle one); the
  // wall-clock limit only guards against hangs.
  long planning_max_checks = 40000;
  double planning_timeout_s = 30.0;
  double settle_budget_s = 1.0;   // extra time to settle after the trajectory
  double gripper_budget_s = 1.5;  // time allowed for the fingers to open/close
  std::uint64_t seed = 1;         // planner seed; reused every call, so results are reproducible
  CollisionWorldOptions collision;
  // Clearance kept from the scene by planned (RRT) paths, so that tracking error cannot graze an
  // obstacle; a planned move whose start or goal lies within it falls back to zero clearance.
  double planning_clearance = 0.01;
};

// Executes keyframe actions on one Simulation. Not thread-safe; one per simulation.
class KeyframeExecutor {
 public:
  // Binds to `sim` (which must outlive the executor); throws if the scene has no Panda.
  explicit KeyframeExecutor(sim::Simulation& sim, ExecutorOptions options = {});
  ~KeyframeExecutor();

  // Moves to the action's pose and sets its gripper state; `observer` sees every physics step.
  ExecutionResult Execute(const KeyframeAction& action,
                          const robot::StepObserver& observer = nullptr);
  // Holds the current set-points for `steps` physics steps.
  void Idle(int steps, const robot::StepObserver& observer = nullptr);
  // Re-reads the simulation (call after restoring a state): servos hold the restored pose.
  void ResetToSimulation();

  // Free bodies currently held between both fingers (judged from contacts).
  std::vector<int> GraspedBodies() const;
  // Current TCP pose in the world frame.
  Pose TcpPose() const;
  // True when the fingers are open beyond RLBench's 0.9 threshold.
  bool GripperOpen() const;

  robot::Controller& controller() { return controller_; }
  robot::Kinematics& kinematics() { return kinematics_; }
  CollisionWorld& collision_world() { return world_; }
  const ExecutorOptions& options() const { return options_; }

 private:
  struct Path {
    std::vector<robot::ArmConfig> waypoints;
    std::string kind;
    double min_duration = 0.1;
  };
  std::optional<ExecutionResult> CheckAction(const KeyframeAction& action) const;
  // The current arm configuration clamped into the joint limits (where paths start).
  robot::ArmConfig ArmWithinLimits() const;
  void SyncWorld();
  ExecutionResult PlanPath(const KeyframeAction& action, Path& path);
  bool LinearPath(const Pose& from, const Pose& to, bool check_collisions, Path& path,
                  std::string& why);
  void Track(const Path& path, const robot::StepObserver& observer, int& steps);
  bool Settle(const robot::ArmConfig& goal, const robot::StepObserver& observer, int& steps);
  bool ActuateGripper(bool open, const robot::StepObserver& observer, int& steps);

  sim::Simulation& sim_;
  ExecutorOptions options_;
  robot::Controller controller_;
  robot::Kinematics kinematics_;
  CollisionWorld world_;
  JointPlanner planner_;
  CollisionWorld padded_world_;
  JointPlanner padded_planner_;
};

}  // namespace decobench::motion
