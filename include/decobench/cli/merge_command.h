// `decobench merge`: joins the outputs of a sharded `generate` or `eval` (the shard-I-of-N
// folders under one --out) into one dataset folder or one episode log, as one process would have
// written them, refusing mixed, duplicated or incomplete shards with a message that says how to
// fix them.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>

namespace decobench::cli {

struct MergeArgs {
  std::filesystem::path in_dir;       // holds shard-I-of-N folders
  std::filesystem::path out_dir;      // "" = in_dir
  std::filesystem::path tables_stem;  // eval: also write the tables ("" = none)
  std::filesystem::path task_dir;     // eval tables: the task folder ("" = the shipped tasks/)
  bool allow_incomplete = false;
};

// Merges the shards of `args.in_dir` (their kind read from shard.json); returns the exit code.
// Throws std::runtime_error with the reason and the fix when the shards cannot be merged.
int RunMerge(const MergeArgs& args);

// Registers the `merge` subcommand on `app`; `exit_code` receives the command's result.
void AddMergeCommand(CLI::App& app, int& exit_code);

}  // namespace decobench::cli
