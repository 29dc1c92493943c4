// Task specifications loaded strictly from YAML (tasks/**/*.yaml): scene, variations, seeded
// initial states, instructions and success predicates evaluated on the simulation.
// The schema is documented in docs/tasks.md.
#pragma once

#include <decobench/sim/simulation.h>
#include <decobench/task/predicate.h>
#include <decobench/task/strict_yaml.h>
#include <decobench/task/task_error.h>
#include <decobench/task/template.h>

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

namespace decobench::task {

enum class TaskKind { kAtomic, kSource, kLongHorizon };
// "atomic", "source" or "long_horizon".
const char* TaskKindName(TaskKind kind);

// One variation: a name and the template fields it binds ({o}, {g}, {o0}, {o1}, ...).
struct Variation {
  std::string name;
  Fields fields;
};

// One step of a source or long-horizon task's atomic chain: the atomic task and the fields it is
// given (its variation fields, plus any of its params overridden, e.g. object: block_b).
struct ChainStep {
  std::string task;  // an atomic task id
  Fields fields;
  bool operator==(const ChainStep& other) const = default;
};

// A chain step resolved against the registry: which variation of the atomic task it runs and the
// atomic task's complete fields (variation fields + params, overrides applied).
struct AtomicStep {
  std::string task;
  int variation = -1;
  Fields fields;
};

// The parsed initial state of a task file (templates unexpanded).
struct InitialStateSpec {
  struct Fixture {
    LocatedString body;
    std::optional<RangeSpec> x, y, yaw;  // absent: keep the model's value
  };
  struct Joint {
    LocatedString joint;
    RangeSpec value;
  };
  struct Object {
    LocatedString body;
    LocatedString region;
    double margin = 0.0;
    std::optional<double> min_distance;  // overrides initial_state.min_distance for this object
    RangeSpec yaw;
    SourceMark mark;   // of the object's map
    std::string path;  // "initial_state.objects[0]"
  };
  SourceMark mark;  // of the initial_state key
  std::vector<Fixture> fixtures;
  std::vector<Joint> joints;
  std::vector<Object> objects;
  double min_distance = 0.0;
  std::vector<LocatedString> park;
};

// A scripted disturbance of an episode as written in a task file (`perturbations:`): one trigger
// (after the k-th completed DeCo skill, or at a simulated time) and one effect. docs/tasks.md,
// "Perturbations".
struct PerturbationSpec {
  enum class Trigger { kAfterSkill, kAtTime };
  enum class Effect { kSetJoint, kMoveBody, kOpenGripper };
  Trigger trigger = Trigger::kAfterSkill;
  int after_skill = 0;  // kAfterSkill: fires once this many DeCo skills have completed (>= 1)
  double at_time = 0;   // kAtTime: simulated seconds after the episode's start
  Effect effect = Effect::kSetJoint;
  LocatedString joint;   // kSetJoint: a one-dof joint, driven to `value`
  RangeSpec value;       // kSetJoint: metres or radians (a range is sampled per episode)
  LocatedString body;    // kMoveBody: a free body, put at a free spot of `region`
  LocatedString region;  // kMoveBody: a box site
  std::string description;  // "" or the file's own words, logged with the event
  SourceMark mark;
  std::string path;  // "perturbations[0]"
};

// A chain step as written (templates unexpanded), with file positions.
struct ChainStepSpec {
  LocatedString task;
  std::map<std::string, LocatedString> fields;   // every key but "task"
  std::map<std::string, SourceMark> key_marks;   // where each key is written
  SourceMark mark;
  std::string path;  // "chain[2]"
};

// A task specification, unbound (templates unexpanded) as loaded from its file.
struct TaskSpec {
  std::string id;
  TaskKind kind = TaskKind::kAtomic;
  std::string domain;
  std::string scene;  // name of assets/scenes/<scene>.xml
  std::string description;
  std::filesystem::path file;
  std::vector<Variation> variations;
  Fields params;                          // fields with defaults a chain step may override
  std::vector<std::string> instructions;  // templates, e.g. "open the {o} drawer"
  // Atomic tasks: one instruction per gripper-interaction half, in order (e.g. "grasp the {o}
  // drawer handle", "pull the {o} drawer open"); empty when not given.
  std::vector<std::string> half_instructions;
  std::string skill;                      // scripted skill id (atomic tasks)
  // One of the paper's DeCoBench tasks (YAML `paper_task`, default true). Tables showing other
  // tasks too add an average over the paper's tasks alone, comparable with the paper's.
  bool paper_task = true;
  // The suite the task belongs to (YAML `suite`; "" = the main benchmark). Task kinds select
  // only main-benchmark tasks; a suite is selected by its name (e.g. --tasks robustness) and
  // gets its own table.
  std::string suite;
  std::vector<ChainStep> chain;           // unexpanded templates (source / long-horizon)
  // Parsed initial state, success and chain with file positions, kept for binding.
  struct Detail {
    SourceMark id_mark, scene_mark;
    InitialStateSpec initial_state;
    std::vector<PredicateSpec> success;
    std::vector<ChainStepSpec> chain;
    std::vector<PerturbationSpec> perturbations;
  };
  std::shared_ptr<const Detail> detail;

  // Number of variations.
  int num_variations() const { return static_cast<int>(variations.size()); }
  // Index of the variation called `name`; throws std::out_of_range listing the names.
  int VariationIndex(const std::string& name) const;
  // Params with variation v's fields on top (the fields every template of v sees).
  Fields FieldsOf(int v) const;
  // Instructions of variation v with its fields substituted.
  std::vector<std::string> Instructions(int v) const;
  // Instructions with arbitrary fields substituted (e.g. a chain step's).
  std::vector<std::string> InstructionsFor(const Fields& fields) const;
  // Half-interaction instructions with arbitrary fields substituted.
  std::vector<std::string> HalfInstructionsFor(const Fields& fields) const;
  // Chain of variation v with fields substituted.
  std::vector<ChainStep> Chain(int v) const;
};

// Loads the compiled scene model <asset_dir>/scenes/<spec.scene>.xml; a missing file raises
// TaskSpecError at the task's `scene` field.
sim::ModelPtr LoadSceneModel(const TaskSpec& spec, const std::filesystem::path& asset_dir);

// The initial state of one variation, resolved to model ids.
struct BoundInitialState {
  struct Range {
    double min = 0.0, max = 0.0;
  };
  struct Fixture {
    int body = -1;
    int mocap = -1;
    std::optional<Range> x, y, yaw;
  };
  struct Joint {
    int joint = -1;
    Range value;
  };
  struct Object {
    int body = -1;
    int region = -1;  // box site
    double margin = 0.0;
    double min_distance = 0.0;  // kept from every object placed before it
    Range yaw;
    double bottom_offset = 0.0;  // distance from the body origin down to its lowest point
  };
  int home_key = -1;
  std::vector<Fixture> fixtures;
  std::vector<Joint> joints;
  std::vector<Object> objects;
  double min_distance = 0.0;
  std::vector<int> park;  // free bodies
};

// A perturbation resolved to model ids (see PerturbationSpec).
struct BoundPerturbation {
  PerturbationSpec::Trigger trigger = PerturbationSpec::Trigger::kAfterSkill;
  int after_skill = 0;
  double at_time = 0;
  PerturbationSpec::Effect effect = PerturbationSpec::Effect::kSetJoint;
  int joint = -1;                   // kSetJoint
  BoundInitialState::Range value;   // kSetJoint
  int body = -1;                    // kMoveBody
  int region = -1;                  // kMoveBody: box site
  double bottom_offset = 0.0;       // kMoveBody: the body's origin above its lowest point
  std::string description;          // what the event log says, e.g. "set drawer_top_joint to 0"
};

// Placed and parked bodies start this far above their supporting face and settle onto it (a
// box exactly touching a box makes MuJoCo 2.2's box-box collider report spurious deep contacts).
inline constexpr double kDropClearance = 0.001;

// A uniform draw in [lo, hi) from the raw 64-bit stream (std::uniform_real_distribution is
// implementation-defined, so it could differ between standard libraries); lo when lo == hi.
double UniformDraw(std::mt19937_64& rng, double lo, double hi);
// True for a body with exactly one joint, a free joint.
bool IsFreeBody(const mjModel* m, int body);
// Writes a free body's pose (position, wxyz quaternion) and zeroes its velocity.
void SetFreePose(const mjModel* m, mjData* d, int body, const double pos[3], const double quat[4]);
// The world point at (u, v) in the box site's frame, `height` above its bottom face (mjData's
// current site pose).
Eigen::Vector3d RegionPoint(const mjData* d, const mjModel* m, int site, double u, double v,
                            double height);

// Where parked body number k (in park order) is put: on the floor, out of the cameras' view.
Eigen::Vector2d ParkingSpot(int k);

// The 64-bit seed of the episode RNG for (task id, variation name, episode seed) (FNV-1a).
std::uint64_t EpisodeSeed(const std::string& task_id, const std::string& variation,
                          std::uint64_t seed);

// Distance from a body's frame origin down to the lowest point of its collision geoms along the
// body's z axis (boxes, spheres, capsules, cylinders, ellipsoids; other shapes by bounding sphere).
double BottomOffset(const mjModel* m, int body);

// A task bound to one compiled scene model: its variations' predicates and initial states.
class BoundTask {
 public:
  // Resolves every joint, body and site named by the spec in `model` for every variation; throws
  // TaskSpecError naming file, line and field for an unknown or unsuitable name.
  BoundTask(const TaskSpec& spec, sim::ModelPtr model);
  ~BoundTask();
  BoundTask(BoundTask&&) noexcept;
  BoundTask& operator=(BoundTask&&) noexcept;

  // The bound specification.
  const TaskSpec& spec() const { return spec_; }
  // The scene model the task is bound to.
  const sim::ModelPtr& model() const;
  // Sets the initial state of variation v for episode seed `seed`, deterministically in (task id,
  // variation, seed): home keyframe, fixtures, joints, forward, objects, park, forward. Throws
  // std::runtime_error naming task, variation, seed and object when placement fails, and
  // std::invalid_argument when `sim` runs another model.
  void ApplyInitialState(sim::Simulation& sim, int v, std::uint64_t seed) const;
  // The bound initial state of variation v.
  const BoundInitialState& InitialState(int v) const;
  // The success predicates of variation v (all must hold).
  const std::vector<std::unique_ptr<Predicate>>& Success(int v) const;
  // The perturbations of variation v, in file order (empty for most tasks).
  const std::vector<BoundPerturbation>& Perturbations(int v) const;
  // Binds the success predicates for arbitrary fields (e.g. a chain step's overrides).
  std::vector<std::unique_ptr<Predicate>> BindSuccess(const Fields& fields) const;
  // True when every success predicate of variation v holds.
  bool Succeeded(const sim::Simulation& sim, int v) const;
  // One line per predicate with its measured value.
  std::string ExplainSuccess(const sim::Simulation& sim, int v) const;

 private:
  struct Impl;
  TaskSpec spec_;
  std::unique_ptr<Impl> impl_;
};

// Binds only the success predicates of `spec` with `fields` in any model that has the bodies,
// joints and sites they name (e.g. an atomic step's success in a cross-domain scene, where the
// atomic task's own initial state does not apply); throws TaskSpecError like BoundTask.
std::vector<std::unique_ptr<Predicate>> BindSuccessIn(const TaskSpec& spec, const sim::Model& model,
                                                      const Fields& fields);

// All task files under one or more folders (recursively) or files, loaded strictly; ids must be
// unique and every chain step must resolve to a variation of an atomic task.
class TaskRegistry {
 public:
  // Loads every *.yaml under dir (sorted); throws TaskSpecError for the first bad file.
  static TaskRegistry Load(const std::filesystem::path& dir);
  // Loads folders (recursively, sorted) and single files in the given order.
  static TaskRegistry Load(const std::vector<std::filesystem::path>& paths);
  // Loads one task file strictly (checks that need other tasks are left to the registry).
  static TaskSpec LoadFile(const std::filesystem::path& file);
  // Parses task YAML text; `label` stands for the file in errors and the id/file-name check.
  static TaskSpec LoadText(const std::string& text, const std::filesystem::path& label);
  // The task with this id; throws TaskSpecError listing known ids when absent.
  const TaskSpec& Get(const std::string& id) const;
  // The task with this id or nullptr.
  const TaskSpec* Find(const std::string& id) const;
  // Expands the names a user gives (`option` names the option in errors, e.g. "--tasks") into
  // task ids, each once, in the order given: a task id; a kind (atomic, source, long_horizon)
  // or "all", the main benchmark's tasks of that kind or every one (suites' tasks excluded); a
  // suite's name, its tasks. Throws std::invalid_argument for an unknown name, with the closest
  // id and the kinds and suites.
  std::vector<std::string> Select(const std::vector<std::string>& names,
                                  const std::string& option = "--tasks") const;
  // The atomic steps of variation v of a source or long-horizon task (empty for atomic tasks).
  std::vector<AtomicStep> Steps(const TaskSpec& spec, int v) const;
  // Every loaded task, in load order.
  const std::vector<TaskSpec>& tasks() const { return tasks_; }

 private:
  std::vector<TaskSpec> tasks_;
};

}  // namespace decobench::task
