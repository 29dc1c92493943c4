#include <decobench/deco/symbolic_planner.h>
#include <decobench/deco/vlm_planner.h>
#include <decobench/demo/generator.h>
#include <decobench/eval/evaluator.h>
#include <decobench/learn/learned_policy.h>
#include <decobench/policy/oracle_policy.h>

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <stdexcept>

namespace decobench::eval {

std::vector<std::string> ResolveEvalTasks(const task::TaskRegistry& registry,
                                          const std::vector<std::string>& names) {
  std::vector<std::string> ids;
  auto add = [&](const std::string& id) {
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
  };
  for (const std::string& name : names) {
    bool kind = false;
    for (const task::TaskSpec& spec : registry.tasks()) {
      if (name == task::TaskKindName(spec.kind)) {
        add(spec.id);
        kind = true;
      }
    }
    if (kind) continue;
    if (registry.Find(name) == nullptr) {
      throw std::invalid_argument(fmt::format(
          "--tasks: '{}' is neither a task id nor a kind (atomic, source, long_horizon); "
          "`decobench tasks` lists the ids", name));
    }
    add(name);
  }
  return ids;
}

PolicyFactory MakePolicyFactory(const std::string& name, const task::TaskRegistry& registry,
                                const deco::InstructionLibrary& library) {
  if (name == "oracle") {
    return [&registry, library](const sim::Simulation& sim) {
      return std::make_unique<policy::OraclePolicy>(library, registry, sim);
    };
  }
  if (name.rfind("learned:", 0) == 0) {
    // Loaded once here; every simulation's policy shares the model.
    auto model = std::make_shared<const learn::LearnedModel>(learn::LoadModel(name.substr(8)));
    return [model](const sim::Simulation&) { return std::make_unique<learn::LearnedPolicy>(model); };
  }
  throw std::invalid_argument(
      fmt::format("--policy '{}': unknown policy; known: oracle, learned:MODEL_FILE", name));
}

std::unique_ptr<deco::Planner> MakePlanner(const std::string& name) {
  if (name == "symbolic") return std::make_unique<deco::SymbolicPlanner>();
  if (name == "vlm") return std::make_unique<deco::VlmPlanner>(deco::VlmPlannerConfig::FromEnvironment());
  throw std::invalid_argument(
      fmt::format("--planner '{}': unknown planner; known: symbolic, vlm", name));
}

std::vector<std::filesystem::path> WriteEvalTables(const task::TaskRegistry& registry,
                                                   const std::vector<EpisodeRecord>& records,
                                                   const std::filesystem::path& stem,
                                                   const std::string& created_by) {
  const Aggregation aggregation = Aggregate(records);
  std::vector<std::filesystem::path> written;
  const std::pair<task::TaskKind, const char*> tables[] = {
      {task::TaskKind::kLongHorizon, "Table II: long-horizon tasks (success %, mean ± std over seeds)"},
      {task::TaskKind::kAtomic, "Table I: atomic tasks (success %, mean ± std over seeds)"}};
  for (const auto& [kind, title] : tables) {
    TableOptions options;
    options.title = title;
    options.created_by = created_by;
    for (const task::TaskSpec& spec : registry.tasks()) {
      if (spec.kind != kind) continue;
      const bool present = std::any_of(records.begin(), records.end(),
                                       [&](const EpisodeRecord& r) { return r.task == spec.id; });
      if (present) options.tasks.push_back(spec.id);
    }
    if (options.tasks.empty()) continue;
    std::filesystem::path file = stem;
    file += std::string("_") + task::TaskKindName(kind);
    WriteTables(aggregation, options, file);
    for (const char* ext : {".md", ".csv", ".tex"}) written.push_back(file.string() + ext);
  }
  return written;
}

EvalSummary RunEvaluation(const task::TaskRegistry& registry, const EvalOptions& options,
                          const EvalProgress& progress) {
  if (options.episodes <= 0 || options.seeds <= 0) {
    throw std::invalid_argument("--episodes and --seeds must be positive");
  }
  const std::vector<std::string> tasks = ResolveEvalTasks(registry, options.tasks);
  const deco::InstructionLibrary library = deco::LibraryFromRegistry(registry);
  const PolicyFactory factory = MakePolicyFactory(options.policy, registry, library);
  std::unique_ptr<deco::Planner> planner;
  if (std::find(options.deco.begin(), options.deco.end(), true) != options.deco.end()) {
    planner = MakePlanner(options.planner);
  }

  EvalSummary summary;
  LoadedLog loaded = LoadJsonl(options.log);
  std::set<std::string> done = CompletedKeys(loaded.records);
  JsonlLog log(options.log);
  const int total = static_cast<int>(tasks.size() * options.deco.size()) * options.seeds *
                    options.episodes;
  int count = 0;
  for (const std::string& id : tasks) {
    const task::TaskSpec& spec = registry.Get(id);
    for (bool deco : options.deco) {
      std::unique_ptr<EpisodeRunner> runner;  // built on the first episode that must run
      for (int s = 0; s < options.seeds; ++s) {
        const std::uint64_t seed = options.first_seed + s;
        for (int k = 0; k < options.episodes; ++k, ++count) {
          const std::string key =
              EpisodeKey(options.policy, options.variant, deco, id, seed, k);
          if (done.count(key)) {
            ++summary.skipped;
            continue;
          }
          if (!runner) {
            RunnerOptions runner_options = options.runner;
            runner_options.deco = deco;
            runner = std::make_unique<EpisodeRunner>(registry, spec, library, factory,
                                                     planner.get(), runner_options);
          }
          const demo::EpisodePlan plan = demo::PlanEpisode(spec, k, seed);
          const std::vector<std::string> instructions = spec.Instructions(plan.variation);
          EpisodeRecord record =
              runner->Run(plan.variation, plan.init_seed, instructions.at(plan.instruction_index));
          record.eval_seed = seed;
          record.episode = k;
          record.variant = options.variant;
          log.Append(record);
          loaded.records.push_back(record);
          ++summary.ran;
          if (progress) progress(count + 1, total, record);
        }
      }
    }
  }
  summary.aggregation = Aggregate(loaded.records);
  if (!options.tables_stem.empty()) {
    // Only the tasks of this command: a table states the command that produced it, so the
    // tables of other tasks in the same log are left as their own commands wrote them.
    std::vector<EpisodeRecord> evaluated;
    for (const EpisodeRecord& r : loaded.records) {
      if (std::find(tasks.begin(), tasks.end(), r.task) != tasks.end()) evaluated.push_back(r);
    }
    summary.tables = WriteEvalTables(registry, evaluated, options.tables_stem, options.created_by);
  }
  return summary;
}

}  // namespace decobench::eval
