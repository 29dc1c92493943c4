// `decobench render`: writes every camera's RGB, depth and segmentation PNGs of a scene, or of a
// task's seeded initial state.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace decobench::cli {

struct RenderArgs {
  std::string scene;              // a name under assets/scenes/ or a path to an MJCF file
  std::string task;               // instead of a scene: a task id, rendered in its initial state
  int variation = 0;              // with `task`: the variation
  std::uint64_t seed = 0;         // with `task`: the initial-state seed
  int episode = -1;               // with `task`: episode k of `seed` as `generate` makes it
                                  // (its variation and initial state); -1 = use variation/seed
  std::filesystem::path task_dir; // with `task`: task folder (default: the shipped tasks/)
  std::filesystem::path out_dir;  // where the PNGs go
  std::vector<std::string> cameras = {"front", "left_shoulder", "right_shoulder", "wrist"};
  int width = 128;
  int height = 128;
  int settle_steps = -1;  // physics steps (servos holding the start pose) before rendering;
                          // -1: 0 for a scene, the generator's settling for a task
};

// Resolves a scene argument: an existing file path, or assets/scenes/<name>.xml.
// Throws std::invalid_argument listing the shipped scenes when neither exists.
std::filesystem::path ResolveScenePath(const std::string& scene);

// Renders the scene's (or the task's initial state's) cameras into args.out_dir; returns the
// written file paths. Throws std::invalid_argument for a bad scene, task or variation.
std::vector<std::filesystem::path> RunRender(const RenderArgs& args);

// Registers the `render` subcommand on `app`; `exit_code` receives the command's result.
void AddRenderCommand(CLI::App& app, int& exit_code);

}  // namespace decobench::cli
