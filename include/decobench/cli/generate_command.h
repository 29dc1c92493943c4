// `decobench generate` (scripted demonstrations into HDF5, resumable; --check for success rates)
// and `decobench tasks` (the task registry).
#pragma once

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
  bool check = false;              // only run and judge; print a success table
  std::filesystem::path report;    // --check: also write the table here (Markdown)
  std::filesystem::path task_dir;  // defaults to the shipped tasks/
  std::string command_line;
};

// Expands task ids and kind names into registry task ids; throws std::invalid_argument for an
// unknown name, listing the known ones.
std::vector<std::string> ResolveTasks(const std::vector<std::string>& names,
                                      const std::vector<std::string>& known_ids,
                                      const std::vector<std::string>& known_kinds);

// Generates demonstrations (or checks success rates); returns the process exit code.
int RunGenerate(const GenerateArgs& args);

// Registers `generate` and `tasks` on `app`.
void AddGenerateCommands(CLI::App& app, int& exit_code);

}  // namespace decobench::cli
