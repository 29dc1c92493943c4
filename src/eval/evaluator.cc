#include <decobench/deco/symbolic_planner.h>
#include <decobench/deco/vlm_planner.h>
#include <decobench/demo/generator.h>
#include <decobench/eval/evaluator.h>
#include <decobench/learn/learned_policy.h>
#include <decobench/parallel/worker_pool.h>
#include <decobench/policy/oracle_policy.h>
#include <decobench/policy/remote_policy.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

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
                                const deco::InstructionLibrary& library,
                                const policy::OracleOptions& oracle) {
  if (name == "oracle") {
    return [&registry, library, oracle](const sim::Simulation& sim) {
      return std::make_unique<policy::OraclePolicy>(library, registry, sim, oracle);
    };
  }
  if (policy::IsRemoteSpec(name)) {  // a bad URL is reported now, before any episode runs
    const policy::RemotePolicyConfig config = policy::ParseRemoteSpec(name);
    return [config](const sim::Simulation&) {
      return std::make_unique<policy::RemotePolicy>(config);
    };
  }
  if (name.rfind("learned:", 0) == 0) {
    // Loaded once here; every simulation's policy (and every forked worker) shares the model.
    auto model = std::make_shared<const learn::LearnedModel>(learn::LoadModel(name.substr(8)));
    return [model](const sim::Simulation&) { return std::make_unique<learn::LearnedPolicy>(model); };
  }
  throw std::invalid_argument(fmt::format(
      "--policy '{}': unknown policy; known: oracle, learned:MODEL_FILE, "
      "remote:ws://HOST:PORT[?timeout=S&retries=N]",
      name));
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
      if (!present) continue;
      options.tasks.push_back(spec.id);
      if (!spec.paper_task) options.non_paper_tasks.insert(spec.id);
    }
    if (options.tasks.empty()) continue;
    std::filesystem::path file = stem;
    file += std::string("_") + task::TaskKindName(kind);
    WriteTables(aggregation, options, file);
    for (const char* ext : {".md", ".csv", ".tex", ".svg"}) written.push_back(file.string() + ext);
  }
  return written;
}

std::string PolicyLabel(const std::string& policy) { return policy.substr(0, policy.find(':')); }

namespace {

// One episode of the evaluation grid.
struct EvalJob {
  int task = 0;  // index into the resolved task ids
  bool deco = false;
  std::uint64_t seed = 0;
  int episode = 0;
};

}  // namespace

EvalSummary RunEvaluation(const task::TaskRegistry& registry, const EvalOptions& options,
                          const EvalProgress& progress) {
  if (options.episodes <= 0 || options.seeds <= 0) {
    throw std::invalid_argument("--episodes and --seeds must be positive");
  }
  const std::vector<std::string> tasks = ResolveEvalTasks(registry, options.tasks);
  const deco::InstructionLibrary library = deco::LibraryFromRegistry(registry);
  policy::OracleOptions oracle;
  oracle.executor = options.runner.executor;
  const int changes =
      options.runner.half_interactions ? 1 : options.runner.monitor.required_gripper_changes;
  oracle.in_step_gripper_changes = options.oracle_in_step ? changes : 0;
  const PolicyFactory factory = MakePolicyFactory(options.policy, registry, library, oracle);
  const bool any_deco =
      std::find(options.deco.begin(), options.deco.end(), true) != options.deco.end();
  if (any_deco) MakePlanner(options.planner);  // a bad planner fails before any work
  const std::string label =
      options.policy_label.empty() ? PolicyLabel(options.policy) : options.policy_label;

  EvalSummary summary;
  LoadedLog loaded = LoadJsonl(options.log);
  const std::set<std::string> done = CompletedKeys(loaded.records);
  std::vector<EvalJob> grid;
  for (size_t t = 0; t < tasks.size(); ++t) {
    for (bool deco : options.deco) {
      for (int s = 0; s < options.seeds; ++s) {
        for (int k = 0; k < options.episodes; ++k) {
          const EvalJob job{static_cast<int>(t), deco, options.first_seed + s, k};
          if (done.count(EpisodeKey(label, options.variant, deco, tasks[t], job.seed, k,
                                    FactsModeName(options.runner.facts)))) {
            ++summary.skipped;
          } else {
            grid.push_back(job);
          }
        }
      }
    }
  }

  // Each process (the parent with one worker) builds its planner and one runner per (task,
  // DeCo on/off) on the first episode that needs it. An episode depends only on its job, so the
  // log holds the same records whatever the number of workers.
  RunnerOptions base_runner = options.runner;
  if (!options.goal_library.empty()) {
    base_runner.goal_library = std::make_shared<const decompose::InstructionLibraryFile>(
        decompose::ReadInstructionLibrary(options.goal_library));
  }
  std::unique_ptr<deco::Planner> planner;
  std::map<std::pair<int, bool>, std::unique_ptr<EpisodeRunner>> runners;
  auto run_job = [&](int j) {
    const EvalJob& job = grid[j];
    const task::TaskSpec& spec = registry.Get(tasks[job.task]);
    if (job.deco && !planner) planner = MakePlanner(options.planner);
    std::unique_ptr<EpisodeRunner>& runner = runners[{job.task, job.deco}];
    if (!runner) {
      RunnerOptions runner_options = base_runner;
      runner_options.deco = job.deco;
      runner = std::make_unique<EpisodeRunner>(registry, spec, library, factory, planner.get(),
                                               runner_options);
    }
    const demo::EpisodePlan plan = demo::PlanEpisode(spec, job.episode, job.seed);
    const std::vector<std::string> instructions = spec.Instructions(plan.variation);
    const bool pictures = !options.frames_dir.empty() && job.seed == options.first_seed &&
                          job.episode < options.frames_episodes;
    runner->SetFramesDirectory(
        pictures ? options.frames_dir / spec.id / (job.deco ? "deco" : "alone") /
                       fmt::format("seed{}_ep{}", job.seed, job.episode)
                 : std::filesystem::path());
    EpisodeRecord record =
        runner->Run(plan.variation, plan.init_seed, instructions.at(plan.instruction_index));
    record.policy = label;
    record.eval_seed = job.seed;
    record.episode = job.episode;
    record.variant = options.variant;
    return record;
  };

  JsonlLog log(options.log);
  const int total = static_cast<int>(grid.size()) + summary.skipped;
  auto keep = [&](EpisodeRecord record) {
    log.Append(record);  // durable before the next episode is reported
    loaded.records.push_back(record);
    ++summary.ran;
    if (progress) progress(summary.skipped + summary.ran, total, loaded.records.back());
  };
  std::vector<int> jobs(grid.size());
  for (size_t j = 0; j < grid.size(); ++j) jobs[j] = static_cast<int>(j);
  const int workers = parallel::ResolveWorkers(options.workers, static_cast<int>(jobs.size()));
  if (workers <= 1) {
    for (int j : jobs) keep(run_job(j));
  } else {
    parallel::WorkerBody body;
    body.run = [&](int j) { return nlohmann::json(run_job(j)).dump(); };
    summary.worker_failures = parallel::RunInWorkers(
        jobs, workers, body, [&](int, const std::string& text) {
          keep(nlohmann::json::parse(text).get<EpisodeRecord>());
        });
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
