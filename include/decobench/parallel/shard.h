// Sharding: a deterministic partition of a command's work list (the episodes of `generate`, the
// episode grid of `eval`) over N independent processes on any machines, e.g. the tasks of a Slurm
// job array. Item i of the work list belongs to shard i mod N, so every shard gets a mix of tasks
// and the shards together make exactly the items one process would.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace decobench::parallel {

struct Shard {
  int index = 0;  // 0 .. count-1
  int count = 1;  // 1: not sharded

  // True when the shard is one of several (count > 1).
  bool active() const { return count > 1; }
  // True when item `item` (0-based position in the full work list) is this shard's.
  bool Owns(long long item) const { return item % count == index; }
  // "I/N".
  std::string Spec() const;
  // The folder a shard writes into under a command's --out: "shard-I-of-N".
  std::string FolderName() const;
  bool operator==(const Shard&) const = default;
};

// Parses "I/N" (0 <= I < N, 1 <= N <= 100000); throws std::invalid_argument naming `option` and
// how to write it (e.g. "--shard 3/2: the index must be below the count: 0/2 .. 1/2").
Shard ParseShard(const std::string& spec, const std::string& option = "--shard");

// Parses a shard folder name "shard-I-of-N"; false when `name` is not one.
bool ParseShardFolderName(const std::string& name, Shard& shard);

// The shard folders under `dir`, by index; throws std::runtime_error naming `dir` when there are
// none, when folders of different counts are mixed, or when a shard of the set is missing.
std::vector<std::filesystem::path> ShardFolders(const std::filesystem::path& dir);

}  // namespace decobench::parallel
