#include <decobench/cli/render_command.h>
#include <decobench/config.h>
#include <decobench/render/png_io.h>
#include <decobench/render/renderer.h>
#include <decobench/robot/controller.h>
#include <decobench/sim/simulation.h>

#include <fmt/format.h>

#include <iostream>
#include <memory>

namespace decobench::cli {

std::filesystem::path ResolveScenePath(const std::string& scene) {
  std::filesystem::path as_path(scene);
  if (std::filesystem::is_regular_file(as_path)) return as_path;
  std::filesystem::path shipped = std::filesystem::path(kAssetDir) / "scenes" / (scene + ".xml");
  if (std::filesystem::is_regular_file(shipped)) return shipped;
  std::string known;
  for (const auto& entry : std::filesystem::directory_iterator(shipped.parent_path())) {
    if (entry.path().extension() == ".xml") known += " " + entry.path().stem().string();
  }
  throw std::invalid_argument(fmt::format(
      "--scene '{}': no such file and no shipped scene of that name (shipped:{})", scene, known));
}

std::vector<std::filesystem::path> RunRender(const RenderArgs& args) {
  auto model = sim::Model::FromFile(ResolveScenePath(args.scene));
  sim::Simulation sim(model);
  int home = model->FindId(mjOBJ_KEY, "home");
  sim.Reset(home);
  if (args.settle_steps > 0) {
    robot::Controller controller(sim);
    for (int i = 0; i < args.settle_steps; ++i) controller.Step();
  }
  render::Renderer renderer(model);
  std::vector<render::CameraSpec> specs;
  for (const auto& name : args.cameras) specs.push_back({name, args.width, args.height});
  // Render everything first so that a bad camera name fails before any file is written.
  std::vector<render::CameraFrame> frames = renderer.RenderAll(sim.d(), specs);
  std::vector<std::filesystem::path> written;
  for (const auto& frame : frames) {
    render::FramePngPaths paths = render::WriteFramePngs(frame, args.out_dir);
    for (const auto& p : {paths.rgb, paths.depth, paths.mask}) {
      if (!p.empty()) written.push_back(p);
    }
  }
  return written;
}

void AddRenderCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "Render a scene's cameras (RGB, depth, mask) to PNG");
  cmd->add_option("--scene", args->scene, "Scene name under assets/scenes/ or an MJCF path")->required();
  cmd->add_option("--out", args->out_dir, "Output directory")->required();
  cmd->add_option("--cameras", args->cameras, "Cameras to render")->delimiter(',');
  cmd->add_option("--width", args->width, "Image width")->check(CLI::PositiveNumber);
  cmd->add_option("--height", args->height, "Image height")->check(CLI::PositiveNumber);
  cmd->add_option("--settle-steps", args->settle_steps, "Physics steps before rendering")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([args, &exit_code] {
    auto written = RunRender(*args);
    for (const auto& p : written) std::cout << p.string() << "\n";
    std::cout << fmt::format("rendered {} images into {}\n", written.size(), args->out_dir.string());
    exit_code = 0;
  });
}

}  // namespace decobench::cli
