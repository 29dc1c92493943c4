// `decobench train`: atomic datasets → a learned reference policy model (docs/learned_policy.md).
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

namespace decobench::cli {

struct TrainArgs {
  std::filesystem::path data_dir;  // atomic datasets (<task>.hdf5)
  std::filesystem::path out;       // the model file (JSON)
  std::vector<std::string> tasks;  // datasets to train on (default: all)
  int max_episodes = 0;            // per dataset (0: all)
  std::string command_line = "decobench train";
};

// Trains, prints progress and a summary, writes the model; returns the process exit code.
int RunTrain(const TrainArgs& args);

// Registers the `train` subcommand on `app`.
void AddTrainCommand(CLI::App& app, int& exit_code);

}  // namespace decobench::cli
