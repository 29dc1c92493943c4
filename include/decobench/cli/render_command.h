// `decobench render`: writes every camera's RGB, depth and segmentation PNGs of a scene.
#pragma once

#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace decobench::cli {

struct RenderArgs {
  std::string scene;              // a name under assets/scenes/ or a path to an MJCF file
  std::filesystem::path out_dir;  // where the PNGs go
  std::vector<std::string> cameras = {"front", "left_shoulder", "right_shoulder", "wrist"};
  int width = 128;
  int height = 128;
  int settle_steps = 0;  // physics steps (servos holding the start pose) before rendering
};

// Resolves a scene argument: an existing file path, or assets/scenes/<name>.xml.
// Throws std::invalid_argument listing the shipped scenes when neither exists.
std::filesystem::path ResolveScenePath(const std::string& scene);

// Renders the scene's cameras into args.out_dir; returns the written file paths.
std::vector<std::filesystem::path> RunRender(const RenderArgs& args);

// Registers the `render` subcommand on `app`; `exit_code` receives the command's result.
void AddRenderCommand(CLI::App& app, int& exit_code);

}  // namespace decobench::cli
