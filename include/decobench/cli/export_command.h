// `decobench export --format rlbench`: HDF5 datasets → RLBench's folder layout (docs/export.md).
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

namespace decobench::cli {

struct ExportArgs {
  std::string format;                         // only "rlbench"
  std::vector<std::filesystem::path> inputs;  // dataset files or folders
  std::filesystem::path out_dir;
  int png_level = 6;
  std::string variations = "separate";  // or "all": PerAct's all_variations folder
  std::filesystem::path task_dir;       // task files for the instructions (default: shipped tasks/)
};

// Runs the export, prints one line per episode and a summary; returns the process exit code.
int RunExport(const ExportArgs& args);

// Registers the `export` subcommand on `app`.
void AddExportCommand(CLI::App& app, int& exit_code);

}  // namespace decobench::cli
