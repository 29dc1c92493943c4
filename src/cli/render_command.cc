#include <decobench/cli/bounded_option.h>
#include <decobench/cli/render_command.h>
#include <decobench/config.h>
#include <decobench/demo/generator.h>
#include <decobench/task/task_spec.h>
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

namespace {

// The model and the simulation in the state to render: the scene's home keyframe, or a task's
// seeded initial state exactly as the demo generator sets it.
std::pair<sim::ModelPtr, std::unique_ptr<sim::Simulation>> PrepareState(const RenderArgs& args) {
  if (args.task.empty() == args.scene.empty()) {
    throw std::invalid_argument("render: give exactly one of --scene and --task");
  }
  if (!args.task.empty()) {
    const task::TaskRegistry registry = task::TaskRegistry::Load(
        args.task_dir.empty() ? std::filesystem::path(kTaskDir) : args.task_dir);
    const task::TaskSpec& spec = registry.Get(args.task);
    int variation = args.variation;
    std::uint64_t init_seed = args.seed;
    if (args.episode >= 0) {
      const demo::EpisodePlan plan = demo::PlanEpisode(spec, args.episode, args.seed);
      variation = plan.variation;
      init_seed = plan.init_seed;
    }
    if (variation < 0 || variation >= spec.num_variations()) {
      throw std::invalid_argument(fmt::format("--variation {}: task '{}' has variations 0..{}",
                                              variation, spec.id, spec.num_variations() - 1));
    }
    auto model = task::LoadSceneModel(spec, kAssetDir);
    task::BoundTask bound(spec, model);
    auto sim = std::make_unique<sim::Simulation>(model);
    bound.ApplyInitialState(*sim, variation, init_seed);
    return {model, std::move(sim)};
  }
  auto model = sim::Model::FromFile(ResolveScenePath(args.scene));
  auto sim = std::make_unique<sim::Simulation>(model);
  sim->Reset(model->FindId(mjOBJ_KEY, "home"));
  return {model, std::move(sim)};
}

}  // namespace

std::vector<std::filesystem::path> RunRender(const RenderArgs& args) {
  auto [model, sim_ptr] = PrepareState(args);
  sim::Simulation& sim = *sim_ptr;
  const int settle = args.settle_steps >= 0 ? args.settle_steps
                     : args.task.empty()    ? 0
                                            : demo::GeneratorOptions{}.settle_steps;
  if (settle > 0) {
    robot::Controller controller(sim);
    for (int i = 0; i < settle; ++i) controller.Step();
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
  CLI::App* cmd = app.add_subcommand(
      "render", "Render a scene's or a task's initial state's cameras (RGB, depth, mask) to PNG");
  auto* scene = cmd->add_option("--scene", args->scene, "Scene name under assets/scenes/ or an MJCF path");
  auto* task = cmd->add_option("--task", args->task, "Task id: render its seeded initial state");
  scene->excludes(task);
  AddBounded(cmd, "--variation", args->variation, "With --task: the variation index",
             {0, 10000, true, "(and below the task's number of variations)"})
      ->needs(task);
  AddBounded(cmd, "--seed", args->seed, "With --task: the initial-state seed", {0, 1e12, true, ""})
      ->needs(task);
  AddBounded(cmd, "--episode", args->episode,
             "With --task: episode K of --seed as `generate` makes it (sets the variation)",
             {0, 100000, true, ""})
      ->needs(task);
  cmd->add_option("--tasks-dir", args->task_dir, "With --task: task folder (default: tasks/)")->needs(task);
  cmd->add_option("--out", args->out_dir, "Output directory")->required();
  cmd->add_option("--cameras", args->cameras, "Cameras to render")->delimiter(',');
  AddBounded(cmd, "--width", args->width, "Image width", {16, 4096, true, "pixels"});
  AddBounded(cmd, "--height", args->height, "Image height", {16, 4096, true, "pixels"});
  AddBounded(cmd, "--settle-steps", args->settle_steps, "Physics steps before rendering",
             {0, 100000, true, "steps of 2 ms"});
  cmd->callback([args, &exit_code] {
    auto written = RunRender(*args);
    for (const auto& p : written) std::cout << p.string() << "\n";
    std::cout << fmt::format("rendered {} images into {}\n", written.size(), args->out_dir.string());
    exit_code = 0;
  });
}

}  // namespace decobench::cli
