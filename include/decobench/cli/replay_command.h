// `decobench replay`: re-executes atomic episodes from their recorded start states and reports
// the replay success per atomic task.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>

namespace decobench::cli {

struct ReplayArgs {
  std::filesystem::path in_dir;    // a decomposition's output folder
  std::string task;                // only this dataset task ("" = all)
  int episodes = -1;               // per dataset (-1 = all)
  std::filesystem::path report;    // also write the Markdown table here
  std::filesystem::path task_dir;  // defaults to the shipped tasks/
  std::filesystem::path video_dir;  // rollout videos of the first video_episodes per dataset
  int video_episodes = 1;
  std::string command_line = "decobench replay";
};

// Replays and prints the success table; returns the process exit code (0 when every replay ran,
// whatever its outcome).
int RunReplay(const ReplayArgs& args);

// Registers the `replay` subcommand on `app`.
void AddReplayCommand(CLI::App& app, int& exit_code);

}  // namespace decobench::cli
