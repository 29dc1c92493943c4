// The composition evaluator: runs a policy alone and/or with DeCo over tasks × eval seeds ×
// episodes from seeded initial states, logs every episode to a JSON-lines file (resumable) and
// writes the paper-shaped success tables from that log.
#pragma once

#include <decobench/eval/episode_runner.h>
#include <decobench/eval/results.h>
#include <decobench/parallel/shard.h>
#include <decobench/parallel/worker_pool.h>
#include <decobench/policy/oracle_policy.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace decobench::eval {

struct EvalOptions {
  std::vector<std::string> tasks = {"long_horizon"};  // task ids or kinds (atomic, long_horizon)
  std::vector<bool> deco = {false, true};             // configurations to run
  int episodes = 20;                                  // per task and eval seed
  int seeds = 3;                                      // eval seeds first_seed .. first_seed+seeds-1
  std::uint64_t first_seed = 1;  // demonstrations use seed 0: evaluation starts from unseen ones
  std::string policy = "oracle";       // policy spec: oracle, learned:MODEL, remote:URL
  std::string policy_label;            // its name in the log and tables ("": the spec's kind)
  int workers = 1;                     // worker processes (0 = one per core)
  std::string planner = "symbolic";
  std::string variant;                 // free label of the configuration (e.g. "K=0")
  std::filesystem::path log;           // the JSONL log (appended; resumed from)
  std::filesystem::path tables_stem;   // <stem>_long_horizon.{md,csv,tex}, <stem>_atomic...
  std::string created_by;              // the command line, stated in every table
  // The decomposition's instruction_library.json: goal poses for the skill monitor when the
  // policy predicts none (empty: none).
  std::filesystem::path goal_library;
  // Front-camera pictures (a PNG per keyframe and a contact sheet) of the first
  // `frames_episodes` episodes of the first seed of every task and configuration, in
  // <frames_dir>/<task>/<deco|alone>/seed<S>_ep<K>/ (empty: none).
  std::filesystem::path frames_dir;
  int frames_episodes = 1;
  // Rollout videos (render/episode_video.h: the four cameras, instruction, skill, keyframe and
  // verdict, H.264 through ffmpeg) of the first `video_episodes` episodes of the first seed of
  // every task and configuration, as <video_dir>/<task>/<deco|alone>/seed<S>_ep<K>.mp4 (empty:
  // none). They change no record.
  std::filesystem::path video_dir;
  int video_episodes = 1;
  // The oracle runs each skill in step with the robot (false: privately first, then replays it:
  // every keyframe simulated twice; the benchmarks' baseline). Same records either way.
  bool oracle_in_step = true;
  RunnerOptions runner;
  // Provenance (docs/provenance.md). `config`: the options that change an episode's result, as
  // the command set them (the CLI serialises every option of `eval` but those documented as not
  // changing results); empty: the evaluator lists the ones it knows. The evaluator adds the
  // content hashes of the learned model, the goal library and every task file, the VLM
  // planner's settings and the code version; fields named in `deco_only_fields` are left out of
  // the configuration of DeCo-off records. Every record carries its configuration's id and
  // `created_by`; resume refuses an episode recorded under another configuration, naming the
  // first differing field.
  nlohmann::ordered_json config;
  std::vector<std::string> deco_only_fields;
  // Also re-run episodes that already ended kMaxInfrastructureAttempts times on infrastructure.
  bool retry_infrastructure = false;
  // Run only this shard's episodes of the grid (parallel::Shard: item i of the grid in the order
  // task, DeCo off/on, seed, episode belongs to shard i mod N). A sharded run writes
  // <log folder>/shard.json (eval/shard_merge.h) and no tables; `decobench merge` joins the shards.
  parallel::Shard shard;
};

// Progress of a running evaluation: called after every episode with (done, total, record).
using EvalProgress = std::function<void(int done, int total, const EpisodeRecord& record)>;

struct EvalSummary {
  int ran = 0;      // episodes run now
  int skipped = 0;  // episodes already in the log (resumed)
  int infrastructure = 0;  // episodes run now that ended without a result (infrastructure)
  // Episodes not run because they already ended kMaxInfrastructureAttempts times on
  // infrastructure (--retry-infrastructure runs them again).
  int gave_up = 0;
  Aggregation aggregation;  // of the whole log
  // Workers that crashed; their unfinished episodes are not in the log (a re-run makes them).
  std::vector<parallel::WorkerFailure> worker_failures;
  std::vector<std::filesystem::path> tables;  // written files
};

// The kind of a policy spec: "learned" for "learned:MODEL", the spec itself when it has no ':'.
std::string PolicyLabel(const std::string& policy);

// Makes a policy by name for one simulation ("oracle", "learned:MODEL", "remote:URL"; `oracle`
// configures the oracle); throws std::invalid_argument listing the known names.
PolicyFactory MakePolicyFactory(const std::string& name, const task::TaskRegistry& registry,
                                const deco::InstructionLibrary& library,
                                const policy::OracleOptions& oracle = {});

// Makes a planner by name ("symbolic", "vlm" — configured from the environment).
std::unique_ptr<deco::Planner> MakePlanner(const std::string& name);

// The configuration of the records of one DeCo setting (see EvalOptions::config), with the
// content hashes and the code version; throws std::runtime_error for an unreadable model file.
nlohmann::ordered_json RecordConfig(const task::TaskRegistry& registry,
                                    const EvalOptions& options, bool deco);

// Runs the evaluation (skipping episodes already in the log with a result of the same
// configuration, retrying infrastructure failures) and writes the tables. Holds the lock of the
// log's folder (provenance::OutputLock) while it runs; throws std::runtime_error when another
// run holds it or when the log holds an episode of this grid from another configuration.
EvalSummary RunEvaluation(const task::TaskRegistry& registry, const EvalOptions& options,
                          const EvalProgress& progress = nullptr);

// Rebuilds the tables from a log alone (no simulation). Each table states the commands of its
// own records (ProducedBy); `created_by` stands for records that have none (older logs).
std::vector<std::filesystem::path> WriteEvalTables(const task::TaskRegistry& registry,
                                                   const std::vector<EpisodeRecord>& records,
                                                   const std::filesystem::path& stem,
                                                   const std::string& created_by);

}  // namespace decobench::eval
