// Perceived versus ground-truth scene facts, and the time of planning including perception.
// Over the main benchmark's tasks (not suites such as robustness):
//  1. The seeded initial state of every task variation x N seeds (from 1000): the perceived facts
//     of the first observation (with the variation's instructions in turn, for presuppositions)
//     against the simulator's.
//  2. The state after every skill of oracle + DeCo episodes (perceived facts) of every
//     long-horizon task: the episode's perception (with its memory) against the simulator.
//  3. Planning including perception (ScenePerception::Update + SymbolicPlanner::Plan) on the
//     initial observations of the long-horizon tasks: the median per plan.
// Writes a Markdown report with the agreement, every disagreement category (count, example)
// and the command that made it.
//
//   build/bench/perception_bench --seeds 20 --episodes 3 --out results/facts_agreement.md
#include <decobench/config.h>
#include <decobench/deco/facts_agreement.h>
#include <decobench/deco/scene_facts.h>
#include <decobench/deco/scene_perception.h>
#include <decobench/deco/symbolic_planner.h>
#include <decobench/demo/generator.h>
#include <decobench/eval/episode_runner.h>
#include <decobench/eval/evaluator.h>
#include <decobench/policy/observation.h>
#include <decobench/render/renderer.h>
#include <decobench/robot/controller.h>
#include <decobench/task/task_spec.h>
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <vector>

namespace {

using namespace decobench;
using Clock = std::chrono::steady_clock;

struct Tally {
  int states = 0, facts = 0, agreed = 0;
  int determinable = 0, determinable_agreed = 0;  // facts an observation can determine
  struct Category {
    int count = 0;
    std::string example;
  };
  std::map<std::string, Category> categories;
  void Add(const deco::FactsComparison& c, const std::string& where) {
    ++states;
    facts += c.facts;
    agreed += c.agreed();
    determinable += c.determinable_facts();
    determinable_agreed += c.determinable_agreed();
    for (const deco::FactDisagreement& d : c.disagreements) {
      Category& cat = categories[d.category];
      if (cat.count++ == 0) cat.example = where + ": " + d.detail;
    }
  }
  std::string Markdown(const std::string& heading) const {
    std::string out = fmt::format("## {}\n\n{} states, {} facts, {} agree: **{:.2f} %**", heading,
                                  states, facts, agreed, facts ? 100.0 * agreed / facts : 0.0);
    if (determinable < facts) {
      out += fmt::format("; of the {} facts an observation can determine, {} agree: {:.2f} %",
                         determinable, determinable_agreed,
                         determinable ? 100.0 * determinable_agreed / determinable : 0.0);
    }
    out += "\n\n";
    if (categories.empty()) return out + "No disagreement.\n\n";
    out += "| disagreement (truth -> perceived) | count | example |\n|---|---|---|\n";
    for (const auto& [name, cat] : categories)
      out += fmt::format("| {} | {} | {} |\n", name, cat.count, cat.example);
    return out + "\n";
  }
};

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 20, episodes = 3;
  std::filesystem::path out;
  std::string command = "build/bench/perception_bench";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* name) -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "perception_bench: " << name << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (arg == "--seeds") {
      seeds = std::atoi(value("--seeds").c_str());
    } else if (arg == "--episodes") {
      episodes = std::atoi(value("--episodes").c_str());
    } else if (arg == "--out") {
      out = value("--out");
    } else {
      std::cerr << "perception_bench: unknown option '" << arg
                << "' (options: --seeds N, --episodes N, --out FILE)\n";
      return 2;
    }
    command +=
        " " + arg +
        (arg == "--out" || arg == "--seeds" || arg == "--episodes" ? " " + std::string(argv[i])
                                                                   : "");
  }
  if (seeds < 1 || episodes < 0) {
    std::cerr << "perception_bench: --seeds must be >= 1 and --episodes >= 0\n";
    return 2;
  }

  const task::TaskRegistry registry = task::TaskRegistry::Load(kTaskDir);
  const deco::InstructionLibrary library = deco::LibraryFromRegistry(registry);
  deco::SymbolicPlanner planner;
  Tally initial, after_skills;
  std::map<std::string, Tally> by_kind;  // initial states by task kind
  std::vector<double> plan_ms, perceive_ms;

  // The main benchmark's tasks (suites, such as the perturbed robustness variants, are not).
  std::vector<const task::TaskSpec*> benchmark;
  for (const std::string& id : registry.Select({"all"})) benchmark.push_back(&registry.Get(id));

  // 1 and 3: initial states.
  for (const task::TaskSpec* task : benchmark) {
    const task::TaskSpec& spec = *task;
    sim::ModelPtr model = task::LoadSceneModel(spec, kAssetDir);
    task::BoundTask bound(spec, model);
    sim::Simulation sim(model);
    render::Renderer renderer(model);
    policy::ObservationSource source(sim, &renderer, render::RlbenchCameras(128, 128));
    deco::ScenePerception perception(deco::SegmentationLabels::FromModel(model->get()));
    for (int v = 0; v < spec.num_variations(); ++v) {
      const std::vector<std::string> instructions = spec.Instructions(v);
      for (int s = 0; s < seeds; ++s) {
        const std::uint64_t seed = 1000 + s;
        bound.ApplyInitialState(sim, v, seed);
        robot::Controller controller(sim);
        for (int k = 0; k < eval::RunnerOptions{}.settle_steps; ++k) controller.Step();
        const policy::Observation obs = source.Capture(true);
        const std::string& instruction = instructions[s % instructions.size()];
        const auto t0 = Clock::now();
        perception.Reset(instruction);
        deco::PlannerObservation planner_observation;
        planner_observation.facts = perception.Update(obs);
        const auto t1 = Clock::now();
        if (spec.kind == task::TaskKind::kLongHorizon) {
          planner.Plan(instruction, planner_observation, library);
          const auto t2 = Clock::now();
          perceive_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
          plan_ms.push_back(std::chrono::duration<double, std::milli>(t2 - t0).count());
        }
        const deco::FactsComparison comparison =
            deco::CompareFacts(planner_observation.facts, deco::SceneFactsFromSimulation(sim),
                               perception.undetermined());
        const std::string where =
            fmt::format("{}/{} seed {}", spec.id, spec.variations[v].name, seed);
        initial.Add(comparison, where);
        by_kind[task::TaskKindName(spec.kind)].Add(comparison, where);
      }
    }
    std::cerr << fmt::format("{}: {} initial states, {:.2f} % so far\n", spec.id,
                             spec.num_variations() * seeds,
                             100.0 * initial.agreed / std::max(1, initial.facts));
  }

  // 2: after every skill of oracle + DeCo episodes.
  int successes = 0, ran = 0;
  policy::OracleOptions oracle;
  const eval::PolicyFactory factory = eval::MakePolicyFactory("oracle", registry, library, oracle);
  for (const task::TaskSpec* task : benchmark) {
    const task::TaskSpec& spec = *task;
    if (spec.kind != task::TaskKind::kLongHorizon || episodes == 0) continue;
    eval::RunnerOptions options;
    eval::EpisodeRunner runner(registry, spec, library, factory, &planner, options);
    std::string where;
    runner.SetSkillObserver([&](int skill, const std::string& task,
                                const deco::SceneFacts& perceived, const deco::SceneFacts& truth) {
      after_skills.Add(deco::CompareFacts(perceived, truth),
                       fmt::format("{} after skill {} ({})", where, skill, task));
    });
    for (int k = 0; k < episodes; ++k) {
      const demo::EpisodePlan plan = demo::PlanEpisode(spec, k, 1000);
      where = fmt::format("{} episode {} (seed 1000)", spec.id, k);
      const eval::EpisodeRecord record =
          runner.Run(plan.variation, plan.init_seed,
                     spec.Instructions(plan.variation).at(plan.instruction_index));
      ++ran;
      successes += record.success ? 1 : 0;
      if (!record.success) std::cerr << where << ": " << record.failure_reason << "\n";
    }
    std::cerr << fmt::format("{}: {} episodes, {:.2f} % of facts after skills so far\n", spec.id,
                             episodes,
                             100.0 * after_skills.agreed / std::max(1, after_skills.facts));
  }

  const int facts = initial.facts + after_skills.facts;
  const int agreed = initial.agreed + after_skills.agreed;
  const int determinable = initial.determinable + after_skills.determinable;
  const int determinable_agreed = initial.determinable_agreed + after_skills.determinable_agreed;
  const int undetermined = facts - determinable;
  std::string report = "# Perceived versus ground-truth scene facts\n\n";
  report += fmt::format("Produced by `{}`.\n\n", command);
  report += fmt::format(
      "Perceived facts (deco::ScenePerception: cameras' RGB-D with instance masks, "
      "proprioception and the scene map; docs/perception.md) compared fact by fact with the "
      "simulator's (deco::SceneFactsFromSimulation): each drawer's state, each object's place, "
      "the held object, the dirt in the dustpan and the dirt total.\n\n"
      "**Overall: {} of {} facts agree, {:.2f} %** (target >= 99 %).\n\n",
      agreed, facts, facts ? 100.0 * agreed / facts : 0.0);
  report += fmt::format(
      "**Facts an observation can determine: {} of {} agree, {:.2f} %.** The other {} facts "
      "({} of them agree) are the places of objects whose identity nothing observable settles "
      "(ScenePerception::undetermined()): never seen by any camera, and presupposed by an "
      "instruction phrase that fits several of them, e.g. \"take the item out of the top "
      "drawer\" with the red and the blue block both out of view (one in the closed drawer, one "
      "parked). There perception can only guess which is which, and no guess is right for "
      "every variation.\n\n",
      determinable_agreed, determinable,
      determinable ? 100.0 * determinable_agreed / determinable : 0.0, undetermined,
      agreed - determinable_agreed);
  report += initial.Markdown(fmt::format(
      "Initial states: every task variation x {} seeds (1000-{}), settled as the evaluator does",
      seeds, 999 + seeds));
  report +=
      "Initial states by task kind:\n\n| kind | states | facts | agree |\n|---|---|---|---|\n";
  for (const auto& [kind, tally] : by_kind) {
    report += fmt::format("| {} | {} | {} | {:.2f} % |\n", kind, tally.states, tally.facts,
                          tally.facts ? 100.0 * tally.agreed / tally.facts : 0.0);
  }
  report += "\n";
  report += after_skills.Markdown(fmt::format(
      "After every skill: oracle + DeCo (perceived facts), {} episodes (seed 1000) of every "
      "long-horizon task; {} of {} episodes succeeded",
      episodes, successes, ran));
  report += fmt::format(
      "## Planning including perception\n\nOn the {} initial observations of the long-horizon "
      "tasks: perception (ScenePerception::Update) median **{:.2f} ms**; perception + symbolic "
      "plan median **{:.2f} ms** per plan (target <= 5 ms; rendering the cameras is the "
      "observation's, not counted).\n",
      plan_ms.size(), Median(perceive_ms), Median(plan_ms));
  std::cout << report;
  std::cout << fmt::format(
      "Summary: agreement {:.2f} % (determinable facts {:.2f} %), perception + plan median "
      "{:.2f} ms\n",
      facts ? 100.0 * agreed / facts : 0.0,
      determinable ? 100.0 * determinable_agreed / determinable : 0.0, Median(plan_ms));
  if (!out.empty()) {
    const std::filesystem::path tmp = out.string() + ".tmp";
    {
      std::ofstream file(tmp);
      file << report;
      if (!file) {
        std::cerr << "perception_bench: cannot write " << tmp << "\n";
        return 1;
      }
    }
    std::filesystem::rename(tmp, out);
  }
  return 0;
}
