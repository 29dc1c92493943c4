// Joins the episode logs of a sharded evaluation (`decobench eval --shard I/N --out DIR` wrote
// DIR/shard-I-of-N/) into one log folder, as one process would have written it: refusing shards
// of different commands or configurations, duplicated episodes and (unless asked) incomplete
// shards, each with a message that names the shard and how to fix it.
#pragma once

#include <decobench/eval/results.h>

#include <filesystem>
#include <string>
#include <vector>

namespace decobench::eval {

struct EvalMergeSummary {
  int shards = 0;
  long long expected = 0;              // episodes the shards own (their manifests)
  long long results = 0;               // of them, episodes with a result
  std::string command;                 // the shards' common command (without --shard)
  std::vector<EpisodeRecord> records;  // the merged log, shard by shard in log order
  std::vector<std::string> warnings;   // e.g. a truncated last line dropped from a shard's log
};

// The file `decobench merge` leaves in its output folder: what it merged (a later merge may
// replace a folder holding it; a folder with an episode log but without it is refused).
inline constexpr const char* kMergeManifestName = "merge.json";

// Merges the eval shards under `dir` into `out` (episodes.jsonl, configs.jsonl, merge.json; each
// written atomically; `out` may be `dir`). Holds the lock of every shard folder and of `out`
// meanwhile, so a shard still running is reported, not read half-way. Throws std::runtime_error
// with the reason and the fix; with `allow_incomplete` shards with missing episodes are merged
// (and counted in the summary) instead of refused.
EvalMergeSummary MergeEvalShards(const std::filesystem::path& dir, const std::filesystem::path& out,
                                 bool allow_incomplete = false);

}  // namespace decobench::eval
