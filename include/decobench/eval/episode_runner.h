// Runs evaluation episodes of one task: the policy alone (it is given the task's instruction) or
// the policy with DeCo (planner → atomic instructions, scheduler with the skill monitor, and
// spatially-aware chaining between skills). Success is judged only by the task's own predicates
// on the final state.
#pragma once

#include <decobench/deco/chaining.h>
#include <decobench/deco/planner.h>
#include <decobench/decompose/instruction_library.h>
#include <decobench/render/episode_video.h>
#include <decobench/eval/results.h>
#include <decobench/eval/skill_monitor.h>
#include <decobench/motion/keyframe_executor.h>
#include <decobench/policy/policy.h>
#include <decobench/task/task_spec.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>

namespace decobench::eval {

// Where DeCo's planner and chaining get the scene facts from.
enum class FactsMode {
  kPerceived,    // from the observation (deco::ScenePerception): the default
  kGroundTruth,  // from the simulator's state (deco::SceneFactsFromSimulation): privileged
};
// "perceived" or "ground-truth" (the --facts values and the records' "facts" field).
const char* FactsModeName(FactsMode mode);
// The mode named `name`, or nullopt for any other word.
std::optional<FactsMode> ParseFactsMode(const std::string& name);

struct RunnerOptions {
  bool deco = true;
  // DeCo's scene facts for planning and for chaining's held-object exclusion.
  FactsMode facts = FactsMode::kPerceived;
  // DeCo: keyframes a skill may take before it is declared stuck (budget_exhausted).
  int skill_keyframe_budget = 20;
  // Policy alone: keyframes per step of the task's reference chain (the policy is not told the
  // chain; this only sizes its budget like DeCo's).
  int keyframes_per_chain_step = 20;
  MonitorOptions monitor;
  // The decomposition's instruction library (decobench decompose): when the policy predicts no
  // goal pose, the monitor's goal is the library's goal pose relative to the skill's object
  // (tolerances widened to twice the library's spread). Null: only the policy's goal counts.
  std::shared_ptr<const decompose::InstructionLibraryFile> goal_library;
  // Re-planning from the current state after a failed skill (and, closed-loop, after a skill
  // whose predicted effect is not perceived), at most this many times (0: off, the paper's
  // protocol).
  int max_replans = 0;
  // Closed-loop DeCo: after every completed skill the scene is perceived again and compared with
  // what the plan expected (deco::PlanMonitor); on a difference DeCo re-plans from the perceived
  // facts (within max_replans). Off: the paper's open-loop protocol.
  bool closed_loop = false;
  // DeCo with half interactions (the paper's p^half ablation): every planned atomic step runs
  // as its two half skills (the atomic task's half_instructions: open → closed, closed → open),
  // each complete after one gripper change and its goal pose.
  bool half_interactions = false;
  deco::ChainingOptions chaining;  // chaining.num_poses = K (0 disables chaining)
  int settle_steps = 150;          // physics steps after the initial state is applied
  int image_size = 128;            // camera resolution of the observations
  motion::ExecutorOptions executor;
};

// Called after every completed DeCo skill with the perceived facts of a fresh observation and the
// simulator's (for measuring perception; see SetSkillObserver).
using SkillObserver = std::function<void(int skill, const std::string& task,
                                         const deco::SceneFacts& perceived,
                                         const deco::SceneFacts& truth)>;

// Builds the policy for one task's simulation (the oracle reads it; other policies ignore it).
using PolicyFactory = std::function<std::unique_ptr<policy::Policy>(const sim::Simulation& sim)>;

class EpisodeRunner {
 public:
  // Loads the task's scene and binds the task; `planner` (needed when options.deco) must
  // outlive the runner. Throws task::TaskSpecError / std::invalid_argument for a bad task.
  EpisodeRunner(const task::TaskRegistry& registry, const task::TaskSpec& spec,
                const deco::InstructionLibrary& library, const PolicyFactory& make_policy,
                deco::Planner* planner, RunnerOptions options);
  ~EpisodeRunner();

  // Runs one episode of variation `variation` from initial-state seed `init_seed`, conditioned
  // on `instruction`. The returned record has task, variation, instruction, policy, deco,
  // planner, plan, per-skill outcomes, success and timings filled in (the caller sets the eval
  // seed, episode index and variant).
  EpisodeRecord Run(int variation, std::uint64_t init_seed, const std::string& instruction);

  // Saves the front camera at every keyframe of the following episodes as PNGs, plus a contact
  // sheet (sheet.png), into `directory`; an empty path stops saving.
  void SetFramesDirectory(const std::filesystem::path& directory);

  // Records an MP4 of each following episode at `path` (render/episode_video.h: the four cameras at
  // options.rate_hz of simulated time, rendered at RunnerOptions::image_size, with the
  // instruction, skill, keyframe and verdict); an empty path stops. Changes no episode outcome.
  // Run() throws render::RenderError when ffmpeg is missing or encoding fails.
  void SetVideo(const std::filesystem::path& path, const render::VideoOptions& options = {});

  // After every completed skill of the following DeCo episodes, captures an observation, updates
  // the episode's perception with it and calls `observer`; null stops. The extra observations
  // change no episode outcome.
  void SetSkillObserver(SkillObserver observer);

  // The simulation episodes run in (e.g. to render a picture of the final state).
  const sim::Simulation& simulation() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace decobench::eval
