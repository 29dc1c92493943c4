#include <decobench/deco/symbolic_planner.h>
#include <decobench/deco/vlm_planner.h>
#include <decobench/demo/generator.h>
#include <decobench/eval/analysis.h>
#include <decobench/eval/evaluator.h>
#include <decobench/learn/learned_policy.h>
#include <decobench/parallel/worker_pool.h>
#include <decobench/policy/oracle_policy.h>
#include <decobench/policy/remote_policy.h>
#include <decobench/provenance/output_lock.h>
#include <decobench/provenance/provenance.h>
#include <decobench/provenance/shard_manifest.h>
#include <decobench/render/video_writer.h>
#include <fmt/format.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

extern char** environ;

namespace decobench::eval {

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
  std::vector<std::filesystem::path> written;
  const std::pair<task::TaskKind, const char*> tables[] = {
      {task::TaskKind::kLongHorizon, "Table II: long-horizon tasks (success %, mean ± std over seeds)"},
      {task::TaskKind::kAtomic, "Table I: atomic tasks (success %, mean ± std over seeds)"}};
  std::set<std::string> present;
  for (const EpisodeRecord& r : records) present.insert(r.task);
  // One table per kind of the main benchmark, then one per suite: <stem>_<kind>, <stem>_<suite>.
  struct Table {
    std::string title, name;
    std::function<bool(const task::TaskSpec&)> shows;
  };
  std::vector<Table> list;
  for (const auto& [kind, title] : tables) {
    list.push_back({title, task::TaskKindName(kind), [kind = kind](const task::TaskSpec& spec) {
                      return spec.suite.empty() && spec.kind == kind;
                    }});
  }
  std::set<std::string> suites;
  for (const task::TaskSpec& spec : registry.tasks()) {
    if (!spec.suite.empty() && present.count(spec.id)) suites.insert(spec.suite);
  }
  for (const std::string& suite : suites) {
    list.push_back({fmt::format("Suite '{}' (success %, mean ± std over seeds)", suite), suite,
                    [suite](const task::TaskSpec& spec) { return spec.suite == suite; }});
  }
  for (const Table& table : list) {
    TableOptions options;
    options.title = table.title;
    for (const task::TaskSpec& spec : registry.tasks()) {
      if (!table.shows(spec) || !present.count(spec.id)) continue;
      options.tasks.push_back(spec.id);
      if (!spec.paper_task) options.non_paper_tasks.insert(spec.id);
    }
    if (options.tasks.empty()) continue;
    // The table's own records, in log order: it states their commands only.
    const std::set<std::string> rows(options.tasks.begin(), options.tasks.end());
    std::vector<EpisodeRecord> shown;
    std::copy_if(records.begin(), records.end(), std::back_inserter(shown),
                 [&](const EpisodeRecord& r) { return rows.count(r.task) > 0; });
    options.created_by = ProducedBy(shown, created_by);
    std::filesystem::path file = stem;
    file += "_" + table.name;
    // Columns: the configurations that ran this table's tasks (a log may hold other runs too).
    WriteTables(Aggregate(shown), options, file);
    for (const char* ext : {".md", ".csv", ".tex", ".svg"}) written.push_back(file.string() + ext);
    // Next to it: failures, partial progress, intervals, paired comparison (analysis.h).
    for (const auto& f : WriteAnalysis(Analyse(shown), options, file)) written.push_back(f);
  }
  return written;
}

std::string PolicyLabel(const std::string& policy) { return policy.substr(0, policy.find(':')); }

nlohmann::ordered_json RecordConfig(const task::TaskRegistry& registry,
                                    const EvalOptions& options, bool deco) {
  nlohmann::ordered_json c = nlohmann::ordered_json::object();
  if (options.config.is_object() && !options.config.empty()) {
    for (auto it = options.config.begin(); it != options.config.end(); ++it) {
      const auto& skip = options.deco_only_fields;
      if (deco || std::find(skip.begin(), skip.end(), it.key()) == skip.end()) {
        c[it.key()] = it.value();
      }
    }
  } else {  // a caller without a command line: the options the evaluator knows change results
    c["policy"] = options.policy;
    c["policy-name"] = options.policy_label;
    c["variant"] = options.variant;
    c["oracle-in-step"] = options.oracle_in_step;
    if (deco) {
      c["planner"] = options.planner;
      c["chaining-poses"] = options.runner.chaining.num_poses;
      c["skill-budget"] = options.runner.skill_keyframe_budget;
      c["replan"] = options.runner.max_replans;
      c["closed-loop"] = options.runner.closed_loop;
      c["granularity"] = options.runner.half_interactions ? "half" : "full";
    }
  }
  if (options.policy.rfind("learned:", 0) == 0) {
    c["policy-model"] = provenance::FileSha256(options.policy.substr(8));
  }
  if (deco) {
    c["goal-library"] =
        options.goal_library.empty() ? "" : provenance::FileSha256(options.goal_library);
    if (options.planner == "vlm") {
      // The VLM backend is configured from the environment; the API key is no result's cause.
      std::map<std::string, std::string> settings;
      for (char** e = environ; e && *e; ++e) {
        const std::string entry = *e;
        const size_t eq = entry.find('=');
        const std::string name = entry.substr(0, eq);
        if (name.rfind("DECOBENCH_VLM_", 0) == 0 && name != "DECOBENCH_VLM_API_KEY") {
          settings[name] = eq == std::string::npos ? "" : entry.substr(eq + 1);
        }
      }
      c["vlm"] = settings;
    }
  }
  nlohmann::ordered_json files = nlohmann::ordered_json::object();
  for (const task::TaskSpec& spec : registry.tasks()) {
    files[spec.id] = provenance::FileSha256(spec.file);
  }
  c["task-files"] = files;
  c["code"] = provenance::CodeVersion();
  return c;
}

namespace {

// One episode of the evaluation grid.
struct EvalJob {
  int task = 0;  // index into the resolved task ids
  bool deco = false;
  std::uint64_t seed = 0;
  int episode = 0;
};

}  // namespace

namespace {

// Why a record of the grid cannot be resumed by this configuration.
std::string ConflictMessage(const EvalOptions& options, const ConfigStore& store,
                            const EpisodeRecord& r, const nlohmann::ordered_json& current) {
  const std::string episode = fmt::format(
      "{}: episode {} of task {}, seed {}, policy '{}'{}, DeCo {}", options.log.string(),
      r.episode, r.task, r.eval_seed, r.policy,
      r.variant.empty() ? "" : fmt::format(", variant '{}'", r.variant), r.deco ? "on" : "off");
  const std::string advice =
      "An evaluation resumes only its own configuration: write this one into another --out "
      "folder, or give it its own --variant label to keep both in this log";
  if (r.config.empty()) {
    return fmt::format(
        "{} was recorded without provenance (an older log, record version 1), so its "
        "configuration cannot be checked. {} (--tables-only still rebuilds the old log's tables)",
        episode, advice);
  }
  auto it = store.configs.find(r.config);
  if (it == store.configs.end()) {
    return fmt::format("{} was recorded under configuration {}, which {} does not hold. {}",
                       episode, r.config, store.path.string(), advice);
  }
  const std::optional<provenance::Difference> d = provenance::FirstDifference(it->second, current);
  return fmt::format("{} is already recorded under another configuration: {}. {}", episode,
                     d ? provenance::DescribeDifference(*d) : "(same fields, other id)", advice);
}

// True when configuration `id` of the store has the same fields and values as `current` (an id
// can differ for equal values written differently, e.g. 20 and 20.0).
bool SameConfig(const ConfigStore& store, const std::string& id,
                const nlohmann::ordered_json& current) {
  auto it = store.configs.find(id);
  return it != store.configs.end() && !provenance::FirstDifference(it->second, current);
}

}  // namespace

EvalSummary RunEvaluation(const task::TaskRegistry& registry, const EvalOptions& options,
                          const EvalProgress& progress) {
  if (options.episodes <= 0 || options.seeds <= 0) {
    throw std::invalid_argument("--episodes and --seeds must be positive");
  }
  if (options.planner != "symbolic" && options.planner != "vlm") {
    // Checked with DeCo off too: a misspelt planner is never silently ignored.
    throw std::invalid_argument(
        fmt::format("--planner '{}': unknown planner; known: symbolic, vlm", options.planner));
  }
  // Checked before anything is simulated: a missing ffmpeg is named at once, not mid-run.
  if (!options.video_dir.empty()) render::RequireFfmpeg();
  // One run per log folder at a time; released when this process ends, however it ends.
  const std::filesystem::path folder =
      options.log.has_parent_path() ? options.log.parent_path() : std::filesystem::path(".");
  provenance::OutputLock lock(folder, "decobench eval");
  const std::vector<std::string> tasks = registry.Select(options.tasks, "--tasks");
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
  ConfigStore store = LoadConfigs(folder);
  std::map<bool, nlohmann::ordered_json> config;
  std::map<bool, std::string> config_id;
  for (bool deco : options.deco) {
    config[deco] = RecordConfig(registry, options, deco);
    config_id[deco] = provenance::ConfigId(config[deco]);
  }
  std::map<std::string, std::vector<size_t>> by_key;  // episode key -> its records
  for (size_t i = 0; i < loaded.records.size(); ++i) {
    by_key[EpisodeKey(loaded.records[i])].push_back(i);
  }
  std::vector<EvalJob> grid;
  long long item = 0;  // position in the whole grid: what a shard owns
  int owned = 0;
  for (size_t t = 0; t < tasks.size(); ++t) {
    for (bool deco : options.deco) {
      for (int s = 0; s < options.seeds; ++s) {
        for (int k = 0; k < options.episodes; ++k) {
          if (!options.shard.Owns(item++)) continue;
          ++owned;
          const EvalJob job{static_cast<int>(t), deco, options.first_seed + s, k};
          bool result = false;
          int infrastructure = 0;
          auto it = by_key.find(EpisodeKey(label, options.variant, deco, tasks[t], job.seed, k,
                                            FactsModeName(options.runner.facts),
                                            options.runner.closed_loop));
          if (it != by_key.end()) {
            for (size_t i : it->second) {
              const EpisodeRecord& r = loaded.records[i];
              if (r.config != config_id[deco] && !SameConfig(store, r.config, config[deco])) {
                throw std::runtime_error(ConflictMessage(options, store, r, config[deco]));
              }
              if (r.infrastructure()) {
                ++infrastructure;
              } else {
                result = true;
              }
            }
          }
          if (result) {
            ++summary.skipped;
          } else if (infrastructure >= kMaxInfrastructureAttempts &&
                     !options.retry_infrastructure) {
            ++summary.gave_up;
          } else {
            grid.push_back(job);
          }
        }
      }
    }
  }
  if (options.shard.active()) {
    provenance::WriteShardManifest(
        folder, {"eval", options.shard.index, options.shard.count, owned, options.created_by, ""});
  }
  if (!grid.empty()) {
    for (bool deco : options.deco) {
      SaveConfig(store, config_id[deco], config[deco], provenance::GitDescribe());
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
    const bool video = !options.video_dir.empty() && job.seed == options.first_seed &&
                       job.episode < options.video_episodes;
    runner->SetVideo(video ? options.video_dir / spec.id / (job.deco ? "deco" : "alone") /
                                 fmt::format("seed{}_ep{}.mp4", job.seed, job.episode)
                           : std::filesystem::path());
    EpisodeRecord record =
        runner->Run(plan.variation, plan.init_seed, instructions.at(plan.instruction_index));
    record.policy = label;
    record.eval_seed = job.seed;
    record.episode = job.episode;
    record.variant = options.variant;
    record.config = config_id.at(job.deco);
    record.command = options.created_by;
    return record;
  };

  JsonlLog log(options.log);
  const int total = static_cast<int>(grid.size()) + summary.skipped;
  auto keep = [&](EpisodeRecord record) {
    log.Append(record);  // durable before the next episode is reported
    loaded.records.push_back(record);
    ++summary.ran;
    if (record.infrastructure()) ++summary.infrastructure;
    if (progress) progress(summary.skipped + summary.ran, total, loaded.records.back());
  };
  std::vector<int> jobs(grid.size());
  for (size_t j = 0; j < grid.size(); ++j) jobs[j] = static_cast<int>(j);
  const int workers = parallel::ResolveWorkers(options.workers, static_cast<int>(jobs.size()));
  if (workers <= 1) {
    for (int j : jobs) keep(run_job(j));
  } else {
    parallel::WorkerBody body;
    body.setup = [&] { lock.CloseInChild(); };  // the lock ends with this process, not a worker
    body.run = [&](int j) { return nlohmann::json(run_job(j)).dump(); };
    summary.worker_failures = parallel::RunInWorkers(
        jobs, workers, body, [&](int, const std::string& text) {
          keep(nlohmann::json::parse(text).get<EpisodeRecord>());
        });
  }

  summary.aggregation = Aggregate(loaded.records);
  if (!options.tables_stem.empty() && !options.shard.active()) {  // a shard's tables are partial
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
