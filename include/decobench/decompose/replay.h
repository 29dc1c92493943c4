// Replay check of atomic datasets: restore an episode's recorded start state, re-execute its
// keyframes with the keyframe executor and judge the atomic task on the final state.
#pragma once

#include <decobench/dataset/episode.h>
#include <decobench/decompose/atomic_checks.h>
#include <decobench/motion/keyframe_executor.h>
#include <decobench/render/episode_video.h>
#include <decobench/task/task_spec.h>

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace decobench::decompose {

struct ReplayOptions {
  int max_episodes = -1;   // per dataset file; -1 = all
  int settle_steps = 100;  // physics steps after the last keyframe, before judging
  motion::ExecutorOptions executor;
  // Rollout videos (render/episode_video.h) of the first `video_episodes` replayed episodes of
  // every dataset, as <video_dir>/<dataset>/ep<K>.mp4 (K: the episode's index); empty: none.
  std::filesystem::path video_dir;
  int video_episodes = 1;
};

// The outcome of replaying one episode.
struct ReplayOutcome {
  std::string task;  // dataset task id
  int episode = 0;
  std::string source;  // the episode's "source" attribute, if any
  bool success = false;
  std::string failure;  // the failed keyframe and executor status, or the false predicate
  int keyframes = 0;    // keyframes executed
  double sim_seconds = 0.0;
  double wall_seconds = 0.0;
};

// What a replay is judged by: the atomic task, its fields and which half (-1 full, 0 closing,
// 1 opening) — read from a decomposed episode's attributes (atomic_task, fields, half), or for
// an episode of an atomic task itself, its task and variation.
struct ReplayTarget {
  std::string atomic_task;
  task::Fields fields;
  int half = -1;
};
// Throws std::invalid_argument naming the episode and the missing or malformed attribute.
ReplayTarget TargetOfEpisode(const task::TaskRegistry& registry, const dataset::Episode& episode);

// Replays episodes recorded in one scene. Not thread-safe.
class Replayer {
 public:
  // `model` is the episodes' scene (e.g. compiled from the dataset's scene_xml).
  Replayer(const task::TaskRegistry& registry, sim::ModelPtr model, ReplayOptions options = {});
  ~Replayer();

  // Restores the first frame's state, executes every keyframe (a keyframe that ignores
  // collisions moves along a Cartesian line, others as the executor's kAuto), settles and judges:
  // a closing half must end with the target engaged and the task not yet done; a full
  // interaction or an opening half must end with the task's predicates true.
  ReplayOutcome Replay(const dataset::Episode& episode);
  // Records an MP4 of each following replay at `path`; an empty path stops. Changes no outcome.
  void SetVideo(const std::filesystem::path& path);

 private:
  const task::TaskRegistry& registry_;
  ReplayOptions options_;
  std::filesystem::path video_path_;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct ReplayReport {
  std::vector<ReplayOutcome> outcomes;
  double seconds = 0.0;
  // Dataset task id → (successes, episodes).
  std::map<std::string, std::pair<int, int>> PerTask() const;
  // Markdown table of the replay success per atomic dataset, then every failure.
  std::string ToMarkdown(const std::string& command) const;
};

// The atomic datasets to replay: every *.hdf5 in `dir` (sorted), restricted to `task` when it is
// non-empty. Throws std::invalid_argument naming the directory or the task (listing the datasets
// found) when nothing matches.
std::vector<std::filesystem::path> ListAtomicDatasets(const std::filesystem::path& dir,
                                                      const std::string& task = "");

// Replays up to options.max_episodes episodes of every file; `progress` (optional) sees each
// outcome. Throws std::runtime_error naming the file when it cannot be read or its scene does not
// compile.
ReplayReport ReplayDatasets(const std::vector<std::filesystem::path>& files,
                            const task::TaskRegistry& registry, const ReplayOptions& options = {},
                            const std::function<void(const ReplayOutcome&)>& progress = nullptr);

}  // namespace decobench::decompose
