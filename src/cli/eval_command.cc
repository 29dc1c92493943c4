#include <decobench/cli/bounded_option.h>
#include <decobench/cli/eval_command.h>
#include <decobench/cli/options_config.h>
#include <decobench/config.h>
#include <decobench/eval/evaluator.h>
#include <decobench/parallel/shard.h>
#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <stdexcept>
#include <vector>

namespace decobench::cli {
namespace {

struct EvalArgs {
  eval::EvalOptions options;
  std::string deco = "both";
  int chaining_poses = 6;
  std::string granularity = "full";
  std::string facts = "perceived";
  std::filesystem::path out_dir = "out/eval";
  std::filesystem::path task_dir;
  bool tables_only = false;
  std::string shard;  // "I/N" or ""
};

// Options that do not change an episode's result, left out of its configuration (provenance):
// how fast (--workers), where (--out, --tables), which episodes of the grid (--tasks,
// --episodes, --seeds, --first-seed, --deco: every record names its own; --shard), pictures
// and videos (--frames, --frames-episodes, --video, --video-episodes), what to do
// (--tables-only, --retry-infrastructure); --tasks-dir and --goal-library stand for the content
// hashes of their files, which the evaluator adds.
const std::set<std::string> kNotResults = {"--workers",
                                           "--out",
                                           "--tables",
                                           "--tables-only",
                                           "--tasks",
                                           "--episodes",
                                           "--seeds",
                                           "--first-seed",
                                           "--deco",
                                           "--frames",
                                           "--frames-episodes",
                                           "--video",
                                           "--video-episodes",
                                           "--retry-infrastructure",
                                           "--tasks-dir",
                                           "--goal-library",
                                           "--shard"};
// Options that only change DeCo episodes: left out of the configuration of DeCo-off records.
const std::vector<std::string> kDecoOnly = {"planner", "chaining-poses", "skill-budget",
                                            "granularity", "replan", "facts", "closed-loop"};
// Re-plans closed-loop DeCo may make when --replan is not given.
constexpr int kClosedLoopDefaultReplans = 3;
// Options Reproduce() states itself (the rest of the given ones are appended as given).
const std::set<std::string> kReproduced = {"--policy",
                                           "--deco",
                                           "--tasks",
                                           "--episodes",
                                           "--seeds",
                                           "--first-seed",
                                           "--planner",
                                           "--chaining-poses",
                                           "--goal-library",
                                           "--replan",
                                           "--policy-name",
                                           "--variant",
                                           "--granularity",
                                           "--workers",
                                           "--out",
                                           "--tables",
                                           "--tables-only",
                                           "--frames",
                                           "--frames-episodes",
                                           "--video",
                                           "--video-episodes",
                                           "--retry-infrastructure",
                                           "--facts",
                                           "--closed-loop",
                                           "--shard"};

// The command line that reproduces this evaluation, stated in every table: the main options
// (with their defaults), then every other option given, as given.
std::string Reproduce(const EvalArgs& a, const CLI::App& cmd) {
  std::string tasks;
  for (const std::string& t : a.options.tasks) tasks += (tasks.empty() ? "" : ",") + t;
  return fmt::format(
      "decobench eval --policy {} --deco {} --tasks {} --episodes {} --seeds {} --first-seed {} "
      "--planner {} --chaining-poses {}{}{}{}{}{}{}{}",
      a.options.policy, a.deco, tasks, a.options.episodes, a.options.seeds, a.options.first_seed,
      a.options.planner, a.chaining_poses, a.options.runner.closed_loop ? " --closed-loop" : "",
      a.options.goal_library.empty() ? "" : " --goal-library " + a.options.goal_library.string(),
      a.options.runner.max_replans == 0 ? "" : fmt::format(" --replan {}", a.options.runner.max_replans),
      a.options.policy_label.empty() ? "" : " --policy-name " + a.options.policy_label,
      a.options.variant.empty() ? "" : " --variant " + a.options.variant,
      a.granularity == "full" ? "" : " --granularity " + a.granularity,
      a.facts == "perceived" ? "" : " --facts " + a.facts) +
         GivenCommandLine("", cmd, kReproduced).substr(std::string("decobench ").size());
}

// The commands that wrote into a log folder, one per line of <out>/commands.txt, in order.
std::vector<std::string> LogCommands(const std::filesystem::path& out_dir) {
  std::vector<std::string> commands;
  std::ifstream in(out_dir / "commands.txt");
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) commands.push_back(line);
  }
  return commands;
}

// The commands as the one shell line that reproduces their log: what the tables state.
std::string ShellLine(const std::vector<std::string>& commands) {
  std::string line;
  for (const std::string& c : commands) line += (line.empty() ? "" : " && ") + c;
  return line;
}

}  // namespace

void AddEvalCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<EvalArgs>();
  args->options.tables_stem = "results/eval";
  CLI::App* cmd = app.add_subcommand(
      "eval", "Evaluate a policy alone and with DeCo; resumable; writes success tables");
  cmd->option_defaults()->always_capture_default();  // every option's value goes into provenance
  cmd->add_option("--policy", args->options.policy,
                  "Policy: oracle, learned:MODEL or remote:ws://HOST:PORT");
  cmd->add_option("--policy-name", args->options.policy_label,
                  "Name of the policy in the log and tables (default: the kind of --policy)");
  args->options.workers = 0;
  AddBounded(cmd, "--workers", args->options.workers,
             "Worker processes (default 0 = one per core); results are the same for any number",
             {0, 256, true, "processes"});
  cmd->add_option("--deco", args->deco, "DeCo on, off or both")
      ->check(CLI::IsMember({"on", "off", "both"}));
  cmd->add_option("--tasks", args->options.tasks,
                  "Task ids or kinds (long_horizon, atomic); default long_horizon")
      ->delimiter(',');
  AddBounded(cmd, "--episodes", args->options.episodes, "Episodes per task and seed",
             {1, 10000, true, "episodes"});
  AddBounded(cmd, "--seeds", args->options.seeds, "Number of evaluation seeds",
             {1, 1000, true, "seeds"});
  AddBounded(cmd, "--first-seed", args->options.first_seed,
             "First evaluation seed (demonstrations use 0)", {0, 1e12, true, ""});
  cmd->add_option("--planner", args->options.planner, "Planner backend: symbolic or vlm")
      ->check(CLI::IsMember({"symbolic", "vlm"}));
  AddBounded(cmd, "--chaining-poses", args->chaining_poses, "K chaining poses (0 disables)",
             {0, 32, true, "poses"});
  AddBounded(cmd, "--skill-budget", args->options.runner.skill_keyframe_budget,
             "Keyframes per skill before it counts as stuck", {1, 200, true, "keyframes"});
  cmd->add_option("--variant", args->options.variant, "Label of this configuration (e.g. K=0)");
  cmd->add_option("--granularity", args->granularity,
                  "DeCo's skills: full interactions (open-closed-open, default) or half (one "
                  "gripper change each: the planned steps' half instructions)")
      ->check(CLI::IsMember({"full", "half"}));
  cmd->add_option("--facts", args->facts,
                  "DeCo's scene facts: perceived from the observation (default) or ground-truth "
                  "read from the simulator (privileged)")
      ->check(CLI::IsMember({"perceived", "ground-truth"}));
  cmd->add_option("--goal-library", args->options.goal_library,
                  "instruction_library.json of a decomposition: goal poses for the skill monitor "
                  "when the policy predicts none")
      ->check(CLI::ExistingFile);
  AddBounded(cmd, "--replan", args->options.runner.max_replans,
             fmt::format("Re-plan from the current state after a failed skill (and, with "
                         "--closed-loop, after a skill whose effect is not perceived), at most N "
                         "times (default 0; {} with --closed-loop)",
                         kClosedLoopDefaultReplans),
             {0, 10, true, "re-plans"});
  cmd->add_flag("--closed-loop", args->options.runner.closed_loop,
                "DeCo perceives the scene again after every skill and re-plans when it differs "
                "from what the plan expected (default off: the paper's open-loop protocol)");
  cmd->add_option("--frames", args->options.frames_dir,
                  "Save front-camera PNGs of every keyframe (and a contact sheet) of chosen episodes "
                  "here");
  AddBounded(cmd, "--frames-episodes", args->options.frames_episodes,
             "With --frames: the first N episodes of the first seed of each task (default 1)",
             {0, 10000, true, "episodes"});
  cmd->add_option("--video", args->options.video_dir,
                  "Write an MP4 (four cameras, instruction, skill, keyframe, verdict; needs "
                  "ffmpeg) of chosen episodes here: <dir>/<task>/<deco|alone>/seed<S>_ep<K>.mp4");
  AddBounded(cmd, "--video-episodes", args->options.video_episodes,
             "With --video: the first N episodes of the first seed of each task (default 1)",
             {0, 10000, true, "episodes"});
  cmd->add_option("--out", args->out_dir, "Folder of the episode log (episodes.jsonl)");
  cmd->add_option("--tables", args->options.tables_stem,
                  "Table path stem: <stem>_long_horizon.{md,csv,tex,svg}, <stem>_atomic...");
  cmd->add_flag("--tables-only", args->tables_only, "Only rebuild the tables from the log");
  cmd->add_flag("--retry-infrastructure", args->options.retry_infrastructure,
                fmt::format("Also retry episodes that already ended {} times without a result "
                            "because a server could not be used",
                            eval::kMaxInfrastructureAttempts));
  cmd->add_option("--tasks-dir", args->task_dir, "Task folder (default: the shipped tasks/)");
  cmd->add_option("--shard", args->shard,
                  "Run only shard I of N of the episode grid (I/N, I from 0), into "
                  "<out>/shard-I-of-N; `decobench merge --in <out>` joins the shards");
  cmd->callback([args, cmd, &exit_code] {
    eval::EvalOptions& o = args->options;
    if (!args->shard.empty()) {
      o.shard = parallel::ParseShard(args->shard);
      args->out_dir /= o.shard.FolderName();
    }
    o.deco = args->deco == "on" ? std::vector<bool>{true}
             : args->deco == "off" ? std::vector<bool>{false}
                                   : std::vector<bool>{false, true};
    o.runner.chaining.num_poses = args->chaining_poses;
    o.runner.half_interactions = args->granularity == "half";
    o.runner.facts = *eval::ParseFactsMode(args->facts);  // checked by IsMember
    o.log = args->out_dir / "episodes.jsonl";
    const task::TaskRegistry registry = task::TaskRegistry::Load(
        args->task_dir.empty() ? std::filesystem::path(kTaskDir) : args->task_dir);
    if (args->tables_only) {
      if (!std::filesystem::exists(o.log)) {
        throw std::runtime_error(fmt::format(
            "--tables-only: there is no episode log {} to build tables from (run the evaluation "
            "first, or give the --out folder of an earlier one)",
            o.log.string()));
      }
      // Older logs whose records lack their command: the commands recorded beside the log.
      std::string fallback = ShellLine(LogCommands(args->out_dir));
      if (fallback.empty()) {
        fallback = fmt::format("decobench eval --out {} (the log's commands were not recorded)",
                               args->out_dir.string());
      }
      const eval::LoadedLog loaded = eval::LoadJsonl(o.log);
      for (const std::string& w : loaded.warnings) std::cerr << "warning: " << w << "\n";
      if (loaded.records.empty()) {
        throw std::runtime_error(fmt::format("--tables-only: {} holds no episode records",
                                             o.log.string()));
      }
      for (const auto& f : eval::WriteEvalTables(registry, loaded.records, o.tables_stem,
                                                 fallback)) {
        std::cout << "wrote " << f.string() << "\n";
      }
      exit_code = 0;
      return;
    }
    registry.Select(o.tasks, "--tasks");  // a bad --tasks fails before anything is written
    o.created_by = Reproduce(*args, *cmd);
    if (o.runner.closed_loop && cmd->count("--replan") == 0) {
      o.runner.max_replans = kClosedLoopDefaultReplans;
    }
    o.config = OptionsConfig(*cmd, kNotResults);
    o.config["replan"] = o.runner.max_replans;  // the bound in force, given or defaulted
    o.deco_only_fields = kDecoOnly;
    const eval::EvalSummary summary = eval::RunEvaluation(
        registry, o, [](int done, int total, const eval::EpisodeRecord& r) {
          std::cout << fmt::format("[{:>4}/{}] {} [{}] seed {} ep {} {}: {} ({} keyframes, "
                                   "{:.1f} s sim, {:.1f} s wall){}\n",
                                   done, total, r.task, r.variation_name, r.eval_seed, r.episode,
                                   r.deco ? "+DeCo" : "alone", r.status, r.keyframes,
                                   r.sim_seconds, r.wall_seconds,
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
    if (o.shard.active()) {
      std::cout << fmt::format(
          "shard {} done; once every shard is: decobench merge --in {} --tables {}\n",
          o.shard.Spec(), args->out_dir.parent_path().string(), o.tables_stem.string());
    }
    for (const parallel::WorkerFailure& f : summary.worker_failures) {
      std::cerr << fmt::format("decobench eval: {}; {} episodes not run (re-run the same command "
                               "to run them)\n",
                               f.description, f.unfinished.size());
    }
    if (summary.infrastructure > 0) {
      std::cerr << fmt::format(
          "decobench eval: {} episode{} could not be run: the policy or planner server was "
          "unreachable, disconnected, timed out or answered HTTP 5xx (see the lines above). They "
          "are recorded as 'infrastructure', not as failures, and left out of the rates; once "
          "the server works, re-run the same command to run them (up to {} attempts each)\n",
          summary.infrastructure, summary.infrastructure == 1 ? "" : "s",
          eval::kMaxInfrastructureAttempts);
    }
    if (summary.gave_up > 0) {
      std::cerr << fmt::format(
          "decobench eval: {} episode{} not run: each already ended {} times without a result "
          "because a server could not be used; fix the server, then add --retry-infrastructure "
          "to try them again\n",
          summary.gave_up, summary.gave_up == 1 ? "" : "s", eval::kMaxInfrastructureAttempts);
    }
    const bool complete =
        summary.worker_failures.empty() && summary.infrastructure == 0 && summary.gave_up == 0;
    exit_code = complete ? 0 : 1;
  });
}

}  // namespace decobench::cli
