// `decobench generate` (scripted demonstrations into HDF5, resumable, in parallel worker
// processes; --check for success rates) and `decobench tasks` (the task registry).
#pragma once

#include <decobench/dataset/dataset_writer.h>
#include <decobench/parallel/shard.h>

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace decobench::cli {

struct GenerateArgs {
  std::vector<std::string> tasks;  // task ids, or kinds: "atomic", "source", "long_horizon", "all"
  int episodes = 10;               // per task (generate) or per variation (check)
  std::uint64_t seed = 0;
  std::filesystem::path out_dir = "out/demos";
  std::string images = "all";      // all | keyframes | none
  int width = 128, height = 128;
  double rate_hz = 20.0;
  int compression_level = dataset::kDefaultCompressionLevel;  // deflate level of image chunks
  // Worker processes: 1 = generate in this process, 0 = one per core. Episode k is the same
  // whatever the number of workers.
  int workers = 1;
  bool check = false;              // only run and judge; print a success table
  std::filesystem::path report;    // --check: also write the table here (Markdown)
  std::filesystem::path task_dir;  // defaults to the shipped tasks/
  // Rollout videos of the first `video_episodes` episodes of every task made now, as
  // <video_dir>/<task>/ep<K>.mp4 (render/episode_video.h; empty: none). They change no episode.
  std::filesystem::path video_dir;
  int video_episodes = 1;
  // The command line recorded in the datasets (created_by), without --workers: how many
  // processes made a dataset does not change its content.
  std::string command_line;
  // The configuration recorded in (and checked against) the datasets: a JSON object
  // (docs/provenance.md); "" records none.
  std::string provenance;
  // Make only this shard's episodes (item i of the work list, task by task and episode by
  // episode, belongs to shard i mod N), into <out_dir>/shard-I-of-N/ with a shard.json;
  // `decobench merge` joins the shards' datasets.
  parallel::Shard shard;
};

// Generates demonstrations (or checks success rates); returns the process exit code: non-zero
// when a worker process crashed (its finished episodes are kept and merged, the rest are listed).
//
// With workers > 1 the parent prepares each task's dataset (without a GL context), forks the
// workers, each of which builds its own model, simulation and renderer and writes its episodes
// (episode i of the remaining ones goes to worker i mod N) through its own DatasetWriter,
// reports every finished episode over a pipe, and exits; the parent prints the progress, waits
// for all workers and finalizes the dataset once.
//
// Fault injection for tests: with DECOBENCH_GENERATE_CRASH_AFTER=<k> in the environment, the
// worker that makes episode k kills itself (SIGKILL) right after committing it.
int RunGenerate(const GenerateArgs& args);

// Registers `generate` and `tasks` on `app`.
void AddGenerateCommands(CLI::App& app, int& exit_code);

}  // namespace decobench::cli
