// The manifest a sharded run leaves in its shard folder (<out>/shard-I-of-N/shard.json): which
// command and which share of its work list the folder holds, so that `decobench merge` can check
// that the shards belong together and are complete before it joins them.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace decobench::provenance {

inline constexpr const char* kShardManifestName = "shard.json";

struct ShardManifest {
  std::string kind;     // "eval" or "generate": the command that wrote the folder
  int index = 0;        // this shard, 0 .. count-1
  int count = 1;        // shards of the run
  long long items = 0;  // items of the work list this shard owns (episodes)
  // The command without --shard: the same for every shard of one run.
  std::string command;
  // The configuration the items are made under (provenance::Config, dumped; "" for eval, whose
  // records carry their own).
  std::string config;
};

// Writes <folder>/shard.json atomically.
void WriteShardManifest(const std::filesystem::path& folder, const ShardManifest& manifest);

// Reads <folder>/shard.json; throws std::runtime_error naming the file and the field.
ShardManifest ReadShardManifest(const std::filesystem::path& folder);

// The manifests of the shard folders of one run (shard-I-of-N, in order), each checked to be of
// `kind`, to say the index and count its folder is named after, and to state the same command as
// the first; throws std::runtime_error naming the shard and the fix.
std::vector<ShardManifest> ReadShardSet(const std::vector<std::filesystem::path>& folders,
                                        const std::string& kind);

}  // namespace decobench::provenance
