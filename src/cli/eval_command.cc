#include <decobench/cli/eval_command.h>
#include <decobench/config.h>
#include <decobench/eval/evaluator.h>

#include <fmt/format.h>

#include <iostream>
#include <memory>

namespace decobench::cli {
namespace {

struct EvalArgs {
  eval::EvalOptions options;
  std::string deco = "both";
  int chaining_poses = 6;
  std::filesystem::path out_dir = "out/eval";
  std::filesystem::path task_dir;
  bool tables_only = false;
};

// The command line that reproduces this evaluation, stated in every table.
std::string Reproduce(const EvalArgs& a) {
  std::string tasks;
  for (const std::string& t : a.options.tasks) tasks += (tasks.empty() ? "" : ",") + t;
  return fmt::format(
      "decobench eval --policy {} --deco {} --tasks {} --episodes {} --seeds {} --first-seed {} "
      "--planner {} --chaining-poses {}{}",
      a.options.policy, a.deco, tasks, a.options.episodes, a.options.seeds, a.options.first_seed,
      a.options.planner, a.chaining_poses,
      a.options.variant.empty() ? "" : " --variant " + a.options.variant);
}

}  // namespace

void AddEvalCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<EvalArgs>();
  args->options.tables_stem = "results/eval";
  CLI::App* cmd = app.add_subcommand(
      "eval", "Evaluate a policy alone and with DeCo; resumable; writes success tables");
  cmd->add_option("--policy", args->options.policy, "Policy: oracle or remote:ws://HOST:PORT");
  cmd->add_option("--deco", args->deco, "DeCo on, off or both")
      ->check(CLI::IsMember({"on", "off", "both"}));
  cmd->add_option("--tasks", args->options.tasks,
                  "Task ids or kinds (long_horizon, atomic); default long_horizon")
      ->delimiter(',');
  cmd->add_option("--episodes", args->options.episodes, "Episodes per task and seed")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seeds", args->options.seeds, "Number of evaluation seeds")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--first-seed", args->options.first_seed,
                  "First evaluation seed (demonstrations use 0)");
  cmd->add_option("--planner", args->options.planner, "Planner backend: symbolic or vlm");
  cmd->add_option("--chaining-poses", args->chaining_poses, "K chaining poses (0 disables)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--skill-budget", args->options.runner.skill_keyframe_budget,
                  "Keyframes per skill before it counts as stuck")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--variant", args->options.variant, "Label of this configuration (e.g. K=0)");
  cmd->add_option("--out", args->out_dir, "Folder of the episode log (episodes.jsonl)");
  cmd->add_option("--tables", args->options.tables_stem,
                  "Table path stem: <stem>_long_horizon.{md,csv,tex}, <stem>_atomic...");
  cmd->add_flag("--tables-only", args->tables_only, "Only rebuild the tables from the log");
  cmd->add_option("--tasks-dir", args->task_dir, "Task folder (default: the shipped tasks/)");
  cmd->callback([args, &exit_code] {
    eval::EvalOptions& o = args->options;
    if (o.created_by.empty()) o.created_by = Reproduce(*args);
    o.deco = args->deco == "on" ? std::vector<bool>{true}
             : args->deco == "off" ? std::vector<bool>{false}
                                   : std::vector<bool>{false, true};
    o.runner.chaining.num_poses = args->chaining_poses;
    o.log = args->out_dir / "episodes.jsonl";
    const task::TaskRegistry registry = task::TaskRegistry::Load(
        args->task_dir.empty() ? std::filesystem::path(kTaskDir) : args->task_dir);
    if (args->tables_only) {
      const eval::LoadedLog loaded = eval::LoadJsonl(o.log);
      for (const std::string& w : loaded.warnings) std::cerr << "warning: " << w << "\n";
      for (const auto& f : eval::WriteEvalTables(registry, loaded.records, o.tables_stem,
                                                 o.created_by)) {
        std::cout << "wrote " << f.string() << "\n";
      }
      exit_code = 0;
      return;
    }
    const eval::EvalSummary summary = eval::RunEvaluation(
        registry, o, [](int done, int total, const eval::EpisodeRecord& r) {
          std::cout << fmt::format("[{:>4}/{}] {} [{}] seed {} ep {} {}: {} ({} keyframes, "
                                   "{:.1f} s sim, {:.1f} s wall){}\n",
                                   done, total, r.task, r.variation_name, r.eval_seed, r.episode,
                                   r.deco ? "+DeCo" : "alone", r.success ? "success" : "failure",
                                   r.keyframes, r.sim_seconds, r.wall_seconds,
                                   r.success ? "" : " — " + r.failure_reason.substr(0, 160))
                    << std::flush;
        });
    std::cout << fmt::format("ran {} episodes, {} already in {}\n", summary.ran, summary.skipped,
                             o.log.string());
    for (const eval::ConfigSummary& c : summary.aggregation.configs) {
      std::cout << fmt::format("  {:<28} average {:6.2f} ± {:.2f} over {} tasks\n", c.Label(),
                               c.average, c.average_std, c.tasks.size());
    }
    for (const auto& f : summary.tables) std::cout << "wrote " << f.string() << "\n";
    exit_code = 0;
  });
}

}  // namespace decobench::cli
