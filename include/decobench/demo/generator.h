// Scripted demonstrations of a task: seeded initial state, the atomic chain run skill by skill,
// success judged by the task's own predicates, recorded into a dataset episode.
#pragma once

#include <decobench/render/episode_video.h>
#include <decobench/dataset/episode.h>
#include <decobench/demo/recorder.h>
#include <decobench/demo/skill.h>
#include <decobench/task/task_spec.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace decobench::demo {

// One step of a demonstration: the atomic task, its scripted skill and bound fields.
struct DemoStep {
  std::string atomic_task;
  std::string skill;
  task::Fields fields;
  std::string instruction;  // the atomic task's first instruction for these fields
};

// The steps a scripted demonstration of variation v of `spec` runs: the task itself for an atomic
// task, its chain otherwise. Throws task::TaskSpecError for an atomic task without a skill.
std::vector<DemoStep> DemoSteps(const task::TaskRegistry& registry, const task::TaskSpec& spec, int v);

// Where episode k of a run with `seed` comes from: its variation and initial-state seed. Depends
// only on (k, seed, number of variations), so episodes can be made in any order.
struct EpisodePlan {
  int variation = 0;
  std::uint64_t init_seed = 0;
  int instruction_index = 0;
};
EpisodePlan PlanEpisode(const task::TaskSpec& spec, int k, std::uint64_t seed);

struct EpisodeOutcome {
  int index = 0;
  int variation = 0;
  bool success = false;
  std::string failure;       // "" on success: the failed skill and keyframe, or the false predicate
  double sim_seconds = 0.0;  // simulated duration
  double wall_seconds = 0.0;
  double cpu_seconds = 0.0;     // CPU time of the calling thread during Run
  double step_seconds = 0.0;    // wall time inside physics stepping (controller steps)
  double plan_seconds = 0.0;    // wall time in skill logic, IK and planning between keyframes
  double record_seconds = 0.0;  // wall time inside the recorder (low-dim state, images)
  double render_seconds = 0.0;  // ... of which rendering images:
  double render_color_seconds = 0.0;         // RGB + depth passes
  double render_segmentation_seconds = 0.0;  // segmentation passes
  double encode_seconds = 0.0;  // ... of which compressing images
  int frames = 0;
  int keyframes = 0;
};

struct GeneratorOptions {
  RecorderOptions recorder;
  int settle_steps = 150;  // physics steps after placing objects, before recording starts
  bool record = true;      // false: only run and judge (success checks), no frames kept
};

// The dataset description of `spec`'s demonstrations recorded with `options` (scene XML,
// cameras, rate), without creating a renderer: a parent process can prepare a dataset before it
// forks the workers that render. Equal to DemoGenerator::Info.
dataset::DatasetInfo DescribeDataset(const task::TaskSpec& spec, const GeneratorOptions& options,
                                     const std::string& created_by);

// Runs demonstrations of one task; owns the simulation, executor and renderer. Not thread-safe.
class DemoGenerator {
 public:
  // Loads the task's scene and binds the task; throws task::TaskSpecError / sim::MujocoError.
  DemoGenerator(const task::TaskRegistry& registry, const task::TaskSpec& spec, GeneratorOptions options);
  ~DemoGenerator();

  // Runs episode k of `seed`; fills `episode` (when non-null and recording) and returns the outcome.
  EpisodeOutcome Run(int k, std::uint64_t seed, dataset::Episode* episode);
  // Records an MP4 of each following episode at `path` (render/episode_video.h: the four
  // cameras, the instruction, the skill being run, the keyframe and the verdict); an empty path
  // stops. Changes no episode. Run() throws render::RenderError when ffmpeg is missing.
  void SetVideo(const std::filesystem::path& path, const render::VideoOptions& options = {});
  // The dataset description (scene XML, cameras, rate) for this task.
  dataset::DatasetInfo Info(const std::string& created_by);

  const task::TaskSpec& spec() const { return spec_; }
  sim::Simulation& simulation() { return *sim_; }

 private:
  const task::TaskRegistry& registry_;
  const task::TaskSpec& spec_;
  GeneratorOptions options_;
  std::unique_ptr<task::BoundTask> bound_;
  std::unique_ptr<sim::Simulation> sim_;
  std::unique_ptr<render::Renderer> renderer_;
  std::unique_ptr<motion::KeyframeExecutor> executor_;
  std::unique_ptr<Recorder> recorder_;
  std::filesystem::path video_path_;  // "" = no video
  render::VideoOptions video_options_;
};

}  // namespace decobench::demo
