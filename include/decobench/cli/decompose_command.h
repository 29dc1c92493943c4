// `decobench decompose`: source demonstrations → atomic datasets + instruction library.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <string>
#include <vector>

namespace decobench::cli {

struct DecomposeArgs {
  std::vector<std::filesystem::path> in;  // dataset folders or files
  std::filesystem::path out_dir;
  std::string granularity = "full";  // full | half
  std::filesystem::path task_dir;    // defaults to the shipped tasks/
  std::filesystem::path report;      // also write the Markdown summary here
  double stop_velocity = 0.1;        // keyframe rule: rad/s
  int stop_buffer = 4;               // keyframe rule: frames
  int min_gripper_run = 4;           // gripper flicker shorter than this is ignored
  bool no_render = false;            // do not render images at discovered keyframes
  bool strict = false;               // exit 1 when any episode or segment is left out
  std::string command_line = "decobench decompose";
};

// Runs the decomposition and prints its summary; returns the process exit code.
int RunDecompose(const DecomposeArgs& args);

// Registers the `decompose` subcommand on `app`.
void AddDecomposeCommand(CLI::App& app, int& exit_code);

}  // namespace decobench::cli
