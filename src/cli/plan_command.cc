#include <decobench/cli/plan_command.h>
#include <decobench/config.h>
#include <decobench/deco/facts_agreement.h>
#include <decobench/deco/scene_facts.h>
#include <decobench/deco/scene_perception.h>
#include <decobench/deco/skill_model.h>
#include <decobench/eval/episode_runner.h>
#include <decobench/eval/evaluator.h>
#include <decobench/policy/observation.h>
#include <decobench/render/renderer.h>
#include <decobench/robot/controller.h>
#include <decobench/task/task_spec.h>
#include <fmt/format.h>

#include <iostream>
#include <memory>

namespace decobench::cli {
namespace {

// The facts one per line, with how each object's place was obtained when known.
void PrintFacts(std::ostream& out, const std::string& heading, const deco::SceneFacts& facts,
                const std::map<std::string, deco::FactSource>* sources) {
  out << heading << ":\n";
  for (const auto& [drawer, opening] : facts.drawer_opening) {
    out << fmt::format("  drawer {}: {:.3f} m ({})\n", drawer, opening,
                       deco::DrawerStateName(deco::DrawerStateOf(opening)));
  }
  for (const auto& [object, place] : facts.object_place) {
    std::string source;
    if (sources) {
      auto it = sources->find(object);
      if (it != sources->end()) source = fmt::format(" ({})", deco::FactSourceName(it->second));
    }
    out << fmt::format("  {}: {}{}\n", object, place, source);
  }
  out << "  held: " << (facts.held_object.empty() ? "-" : facts.held_object) << "\n";
  if (facts.dirt_total > 0)
    out << fmt::format("  dirt: {}/{} in the dustpan\n", facts.dirt_in_dustpan, facts.dirt_total);
}

}  // namespace

int RunPlan(const PlanArgs& args, std::ostream& out) {
  if (args.instruction.empty()) {
    throw std::invalid_argument("plan: give the instruction to plan as the last argument");
  }
  const std::optional<eval::FactsMode> mode = eval::ParseFactsMode(args.facts);
  if (!mode) {
    throw std::invalid_argument(
        fmt::format("--facts '{}': expected perceived or ground-truth", args.facts));
  }
  const task::TaskRegistry registry = task::TaskRegistry::Load(
      args.task_dir.empty() ? std::filesystem::path(kTaskDir) : args.task_dir);
  const task::TaskSpec& spec = registry.Get(args.task);
  if (args.variation < 0 || args.variation >= spec.num_variations()) {
    throw std::invalid_argument(fmt::format("--variation {}: task '{}' has variations 0..{}",
                                            args.variation, spec.id, spec.num_variations() - 1));
  }
  std::unique_ptr<deco::Planner> planner = eval::MakePlanner(args.planner);

  // The initial state as an episode of the evaluator starts from it.
  sim::ModelPtr model = task::LoadSceneModel(spec, kAssetDir);
  task::BoundTask bound(spec, model);
  sim::Simulation sim(model);
  bound.ApplyInitialState(sim, args.variation, args.seed);
  {
    robot::Controller controller(sim);
    for (int i = 0; i < eval::RunnerOptions{}.settle_steps; ++i) controller.Step();
  }
  render::Renderer renderer(model);
  policy::ObservationSource source(sim, &renderer,
                                   render::RlbenchCameras(args.image_size, args.image_size));
  const policy::Observation observation = source.Capture(true);

  out << fmt::format("task {} variation {} ({}) seed {}\n", spec.id, args.variation,
                     spec.variations[args.variation].name, args.seed);
  out << fmt::format("instruction: \"{}\"\n", args.instruction);
  deco::ScenePerception perception(deco::SegmentationLabels::FromModel(model->get()));
  perception.Reset(args.instruction);
  const deco::SceneFacts perceived = perception.Update(observation);
  PrintFacts(out, "perceived facts", perceived, &perception.sources());
  deco::PlannerObservation planner_observation;
  planner_observation.facts = perceived;
  if (*mode == eval::FactsMode::kGroundTruth) {
    const deco::SceneFacts truth = deco::SceneFactsFromSimulation(sim);
    PrintFacts(out, "ground-truth facts (privileged)", truth, nullptr);
    const deco::FactsComparison comparison = deco::CompareFacts(perceived, truth);
    out << fmt::format("agreement: {}/{} facts\n", comparison.agreed(), comparison.facts);
    for (const deco::FactDisagreement& d : comparison.disagreements)
      out << "  differs: " << d.detail << "\n";
    planner_observation.facts = truth;
  }
  for (const render::CameraFrame& frame : observation.cameras) {
    planner_observation.images.push_back({frame.name, frame.width, frame.height, frame.rgb});
  }
  const deco::PlanResult plan =
      planner->Plan(args.instruction, planner_observation, deco::LibraryFromRegistry(registry));
  out << fmt::format("plan ({}, from {} facts): {}\n", planner->Name(), args.facts,
                     deco::PlanStatusName(plan.status));
  for (size_t i = 0; i < plan.steps.size(); ++i) {
    std::string fields;
    for (const auto& [key, value] : plan.steps[i].fields)
      fields += fmt::format(" {}={}", key, value);
    out << fmt::format("  {}. {}   [{}{}]\n", i + 1, plan.steps[i].instruction, plan.steps[i].task,
                       fields);
  }
  if (!plan.ok()) {
    out << "plan failed: " << deco::PlanStatusName(plan.status) << ": " << plan.detail << "\n";
    return 1;
  }
  return 0;
}

void AddPlanCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* cmd = app.add_subcommand(
      "plan",
      "Show a task's initial state as DeCo's planner sees it and the plan of an instruction");
  cmd->add_option("--task", args->task, "Task id (see decobench tasks)")->required();
  cmd->add_option("--variation", args->variation, "Variation index")->check(CLI::NonNegativeNumber);
  cmd->add_option("--seed", args->seed, "Initial-state seed (default 1000)");
  cmd->add_option("--facts", args->facts,
                  "perceived (default) or ground-truth (also prints the simulator's facts and "
                  "plans from them)")
      ->check(CLI::IsMember({"perceived", "ground-truth"}));
  cmd->add_option("--planner", args->planner, "Planner backend: symbolic (default) or vlm");
  cmd->add_option("--tasks-dir", args->task_dir, "Task folder (default: the shipped tasks/)");
  cmd->add_option("instruction", args->instruction, "The instruction to plan")->required();
  cmd->callback([args, &exit_code] { exit_code = RunPlan(*args, std::cout); });
}

}  // namespace decobench::cli
