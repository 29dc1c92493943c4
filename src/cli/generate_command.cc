#include <decobench/cli/bounded_option.h>
#include <decobench/cli/generate_command.h>
#include <decobench/cli/options_config.h>
#include <decobench/config.h>
#include <decobench/dataset/dataset_writer.h>
#include <decobench/debug_switches.h>
#include <decobench/demo/generator.h>
#include <decobench/parallel/worker_pool.h>
#include <decobench/provenance/atomic_file.h>
#include <decobench/provenance/output_lock.h>
#include <decobench/provenance/shard_manifest.h>
#include <decobench/render/video_writer.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>

namespace decobench::cli {
namespace {

using Clock = std::chrono::steady_clock;

double Since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

task::TaskRegistry LoadRegistry(const GenerateArgs& args) {
  return task::TaskRegistry::Load(args.task_dir.empty() ? std::filesystem::path(kTaskDir) : args.task_dir);
}

demo::GeneratorOptions Options(const GenerateArgs& args) {
  demo::GeneratorOptions o;
  o.recorder.rate_hz = args.rate_hz;
  o.recorder.images = demo::ParseImageMode(args.images);
  o.recorder.cameras = render::RlbenchCameras(args.width, args.height);
  // Compress while recording: only compressed chunks are kept, the writer stores them as they are.
  o.recorder.compression_level = args.compression_level;
  o.record = !args.check;
  return o;
}

dataset::WriterOptions WriterOptionsOf(const GenerateArgs& args) {
  dataset::WriterOptions o;
  o.compression_level = args.compression_level;
  return o;
}

// One finished episode, as a worker reports it to the parent.
struct Result {
  int index = 0;
  bool success = false;
  double sim_seconds = 0.0, wall_seconds = 0.0, cpu_seconds = 0.0;
  std::string failure;
};

// One line of the worker protocol: "R <index> <success> <sim> <wall> <cpu> <failure>\n".
std::string EncodeResult(const Result& r) {
  std::string failure = r.failure.substr(0, 2000);  // a line stays below PIPE_BUF
  std::replace(failure.begin(), failure.end(), '\n', ' ');
  return fmt::format("R {} {} {:.6f} {:.6f} {:.6f} {}\n", r.index, r.success ? 1 : 0, r.sim_seconds,
                     r.wall_seconds, r.cpu_seconds, failure);
}

std::optional<Result> DecodeResult(const std::string& line) {
  std::istringstream in(line);
  std::string tag;
  Result r;
  int success = 0;
  if (!(in >> tag >> r.index >> success >> r.sim_seconds >> r.wall_seconds >> r.cpu_seconds) ||
      tag != "R") {
    return std::nullopt;
  }
  r.success = success != 0;
  std::getline(in >> std::ws, r.failure);
  return r;
}

Result ResultOf(const demo::EpisodeOutcome& o) {
  return {o.index, o.success, o.sim_seconds, o.wall_seconds, o.cpu_seconds, o.failure};
}

// Where episode k's video goes (--video, --video-episodes); empty when it gets none.
std::filesystem::path VideoPath(const GenerateArgs& args, const task::TaskSpec& spec, int k) {
  if (args.video_dir.empty() || k >= args.video_episodes) return {};
  return args.video_dir / spec.id / fmt::format("ep{}.mp4", k);
}

// Makes episodes `jobs` of `spec` in this process, writing each through `writer` (null: only run
// and judge); `report` gets every result.
void MakeEpisodes(const GenerateArgs& args, const task::TaskRegistry& registry,
                  const task::TaskSpec& spec, dataset::DatasetWriter* writer,
                  const std::vector<int>& jobs, const std::function<void(const Result&)>& report) {
  demo::DemoGenerator gen(registry, spec, Options(args));
  for (int k : jobs) {
    gen.SetVideo(VideoPath(args, spec, k));
    dataset::Episode episode;
    demo::EpisodeOutcome o = gen.Run(k, args.seed, writer ? &episode : nullptr);
    if (writer) writer->WriteEpisode(episode);
    report(ResultOf(o));
  }
}

using parallel::WorkerFailure;

// Makes `jobs` with `workers` processes (in this process, through `writer`, when 1); in a worker
// each process has its own generator and writer for `info`. Returns the failed workers.
std::vector<WorkerFailure> MakeJobs(const GenerateArgs& args, const task::TaskRegistry& registry,
                                    const task::TaskSpec& spec, const dataset::DatasetInfo* info,
                                    dataset::DatasetWriter* writer, const std::vector<int>& jobs,
                                    int workers, const std::function<void(const Result&)>& on_result,
                                    provenance::OutputLock* lock = nullptr) {
  if (jobs.empty()) return {};
  if (workers <= 1) {
    MakeEpisodes(args, registry, spec, writer, jobs, on_result);
    return {};
  }
  // Worker state, made after the fork: each process has its own GL context and writer.
  std::optional<demo::DemoGenerator> gen;
  std::optional<dataset::DatasetWriter> own_writer;
  const std::optional<int> crash_after = debug::GenerateCrashAfter();  // fault injection (tests)
  parallel::WorkerBody body;
  body.setup = [&] {
    if (lock) lock->CloseInChild();  // the folder's lock ends with the parent, not a worker
    gen.emplace(registry, spec, Options(args));
    if (info) own_writer.emplace(args.out_dir, *info, WriterOptionsOf(args));
  };
  body.run = [&](int k) {
    gen->SetVideo(VideoPath(args, spec, k));
    dataset::Episode episode;
    const demo::EpisodeOutcome o = gen->Run(k, args.seed, own_writer ? &episode : nullptr);
    if (own_writer) own_writer->WriteEpisode(episode);
    return EncodeResult(ResultOf(o));
  };
  body.after_report = [&](int k) {
    if (crash_after && *crash_after == k) ::raise(SIGKILL);
  };
  return parallel::RunInWorkers(jobs, workers, body, [&](int, const std::string& line) {
    if (std::optional<Result> r = DecodeResult(line)) on_result(*r);
  });
}

void ReportFailures(const std::vector<WorkerFailure>& failures) {
  for (const WorkerFailure& f : failures) {
    std::cerr << fmt::format("\ndecobench generate: {}; episodes not made: {}\n", f.description,
                             f.unfinished.empty() ? std::string("none")
                                                  : fmt::format("{}", fmt::join(f.unfinished, ", ")));
  }
}

// One table row per task (and per variation in --check).
struct Tally {
  int ok = 0, total = 0;
  double wall = 0, sim = 0;
  std::map<std::string, int> failures;  // first words of the failure reason
};

int RunCheck(const GenerateArgs& args, const task::TaskRegistry& registry,
             const std::vector<std::string>& ids) {
  std::string md = fmt::format(
      "# Scripted demonstration success\n\nProduced by `{}`.\nEach variation runs {} seeded "
      "episodes; success is judged by the task's own predicates on the final state.\n\n"
      "| task | kind | variation | success | rate | mean sim s | mean wall s | failures |\n"
      "|---|---|---|---|---|---|---|---|\n",
      args.command_line, args.episodes);
  int all_ok = 0, all_total = 0;
  bool crashed = false;
  for (const std::string& id : ids) {
    const task::TaskSpec& spec = registry.Get(id);
    const int variations = std::max(1, spec.num_variations());
    // Episode index k = e * V + v has variation v (see demo::PlanEpisode).
    std::vector<int> jobs;
    for (int e = 0; e < args.episodes; ++e) {
      for (int v = 0; v < variations; ++v) jobs.push_back(e * variations + v);
    }
    std::map<int, Result> results;
    int ok = 0;
    auto on_result = [&](const Result& r) {
      results[r.index] = r;
      ok += r.success;
      if (!r.success) std::cerr << fmt::format("\n  episode {} failed: {}\n", r.index, r.failure);
      std::cerr << fmt::format("\r{}: {}/{} episodes, {} ok   ", id, results.size(), jobs.size(), ok);
    };
    const int workers = parallel::ResolveWorkers(args.workers, static_cast<int>(jobs.size()));
    const auto failures = MakeJobs(args, registry, spec, nullptr, nullptr, jobs, workers, on_result);
    std::cerr << "\n";
    ReportFailures(failures);
    crashed = crashed || !failures.empty();
    for (int v = 0; v < spec.num_variations(); ++v) {
      Tally t;
      for (int e = 0; e < args.episodes; ++e) {
        auto it = results.find(e * variations + v);
        if (it == results.end()) continue;  // lost with a crashed worker
        const Result& r = it->second;
        ++t.total;
        t.ok += r.success;
        t.wall += r.wall_seconds;
        t.sim += r.sim_seconds;
        if (!r.success) ++t.failures[r.failure.substr(0, 60)];
      }
      std::string failure_text;
      for (const auto& [why, count] : t.failures) failure_text += fmt::format("{}× {}; ", count, why);
      md += fmt::format("| {} | {} | {} | {}/{} | {:.0f}% | {:.1f} | {:.2f} | {} |\n", id,
                        task::TaskKindName(spec.kind), spec.variations[v].name, t.ok, t.total,
                        t.total ? 100.0 * t.ok / t.total : 0.0, t.total ? t.sim / t.total : 0.0,
                        t.total ? t.wall / t.total : 0.0, failure_text);
      all_ok += t.ok;
      all_total += t.total;
    }
    // A long check keeps what it has judged so far on disk, in case it is interrupted.
    if (!args.report.empty() && &id != &ids.back()) {
      provenance::WriteFileAtomically(
          args.report, md + fmt::format("\nIncomplete: {} of {} tasks judged so far.\n",
                                        &id - &ids.front() + 1, ids.size()));
    }
  }
  md += fmt::format("\nOverall: {}/{} ({:.1f}%).\n", all_ok, all_total,
                    all_total ? 100.0 * all_ok / all_total : 0.0);
  std::cout << md;
  if (!args.report.empty()) provenance::WriteFileAtomically(args.report, md);
  return crashed ? 1 : 0;
}

int RunDatasets(const GenerateArgs& args, const task::TaskRegistry& registry,
                const std::vector<std::string>& ids) {
  // One run per output folder at a time; released when this process ends, however it ends.
  provenance::OutputLock lock(args.out_dir, "decobench generate");
  if (args.shard.active()) {
    long long items = 0;
    for (size_t t = 0; t < ids.size(); ++t) {
      for (int k = 0; k < args.episodes; ++k) items += args.shard.Owns(t * args.episodes + k);
    }
    provenance::WriteShardManifest(args.out_dir, {"generate", args.shard.index, args.shard.count,
                                                  items, args.command_line, args.provenance});
  }
  int failed = 0;
  bool crashed = false;
  for (const std::string& id : ids) {
    const task::TaskSpec& spec = registry.Get(id);
    // The dataset is described without a renderer, so that no GL context exists before a fork.
    dataset::DatasetInfo info = demo::DescribeDataset(spec, Options(args), args.command_line);
    info.provenance = args.provenance;
    dataset::DatasetWriter writer(args.out_dir, info, WriterOptionsOf(args));
    std::vector<int> todo;
    int owned = 0;  // this shard's episodes of the task (all of them when not sharded)
    for (int k = 0; k < args.episodes; ++k) {
      if (!args.shard.Owns(static_cast<long long>(&id - &ids.front()) * args.episodes + k))
        continue;
      ++owned;
      if (!writer.IsFinished(k)) todo.push_back(k);
    }
    const int skipped = owned - static_cast<int>(todo.size());
    const int workers = parallel::ResolveWorkers(args.workers, static_cast<int>(todo.size()));
    const auto t0 = Clock::now();
    int made = 0, ok = 0;
    auto on_result = [&](const Result& r) {
      ++made;
      ok += r.success;
      if (!r.success) std::cerr << fmt::format("\n  episode {} failed: {}\n", r.index, r.failure);
      std::cerr << fmt::format(
          "\r{}: {}/{} episodes ({} new, {} resumed, {} ok; {} worker{}) {:.1f} s/episode   ", id,
          made + skipped, owned, made, skipped, ok, workers, workers == 1 ? "" : "s",
          Since(t0) / made);
    };
    const auto failures =
        MakeJobs(args, registry, spec, &info, &writer, todo, workers, on_result, &lock);
    std::cerr << "\n";
    ReportFailures(failures);
    crashed = crashed || !failures.empty();
    // Everything finished is merged, including the episodes of a crashed worker.
    std::filesystem::path file = writer.Finalize();
    std::cout << fmt::format(
        "{}: {} of {} episodes in {} ({} generated now, {} resumed, {} failed)\n", id,
        made + skipped, owned, file.string(), made, skipped, made - ok);
    failed += made - ok;
  }
  // Failed demonstrations are kept (success=false, with the reason) and reported above; the run
  // itself succeeded unless a worker crashed.
  if (failed > 0) std::cout << fmt::format("{} demonstration(s) failed; see the lines above\n", failed);
  if (args.shard.active()) {
    std::cout << fmt::format("shard {} done; once every shard is: decobench merge --in {}\n",
                             args.shard.Spec(), args.out_dir.parent_path().string());
  }
  if (crashed) {
    std::cerr << "decobench generate: a worker process crashed (see above); re-run the same "
                 "command to make the missing episodes\n";
  }
  return crashed ? 1 : 0;
}

}  // namespace

int RunGenerate(const GenerateArgs& args) {
  task::TaskRegistry registry = LoadRegistry(args);
  std::vector<std::string> selected = registry.Select(args.tasks, "--task");
  demo::ParseImageMode(args.images);  // fail before any work on a bad value
  parallel::ResolveWorkers(args.workers, 1);
  if (!args.video_dir.empty()) render::RequireFfmpeg();  // named before any work
  return args.check ? RunCheck(args, registry, selected) : RunDatasets(args, registry, selected);
}

void AddGenerateCommands(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* gen = app.add_subcommand("generate", "Generate scripted demonstrations (HDF5), resumable");
  gen->option_defaults()->always_capture_default();  // every option's value goes into provenance
  gen->add_option("--task", args->tasks, "Task ids or kinds (atomic, source, long_horizon, all)")
      ->required()->delimiter(',');
  AddBounded(gen, "--episodes", args->episodes, "Episodes per task (per variation with --check)",
             {1, 100000, true, "episodes"});
  AddBounded(gen, "--seed", args->seed, "Seed: episode k of a seed is always the same",
             {0, 1e12, true, ""});
  gen->add_option("--out", args->out_dir, "Output directory for <task>.hdf5");
  gen->add_option("--images", args->images, "Images to record: all, keyframes or none")
      ->check(CLI::IsMember({"all", "keyframes", "none"}));
  AddBounded(gen, "--width", args->width, "Image width", {16, 2048, true, "pixels"});
  AddBounded(gen, "--height", args->height, "Image height", {16, 2048, true, "pixels"});
  AddBounded(gen, "--rate", args->rate_hz, "Recording rate",
             {0.1, 500, false, "Hz (the physics steps every 2 ms)"});
  AddBounded(gen, "--compression", args->compression_level, "Deflate level of image chunks",
             {0, 9, true, ""});
  AddBounded(gen, "--workers", args->workers,
             "Worker processes (default 1; 0 = one per core); episodes are the same for any number",
             {0, 256, true, "processes"});
  gen->add_option("--video", args->video_dir,
                  "Write an MP4 (four cameras, instruction, skill, keyframe, verdict; needs "
                  "ffmpeg) of the first --video-episodes episodes here: <dir>/<task>/ep<K>.mp4");
  AddBounded(gen, "--video-episodes", args->video_episodes,
             "With --video: the first N episodes of each task (default 1)",
             {0, 100000, true, "episodes"});
  gen->add_flag("--check", args->check, "Only run and judge; print a success-rate table");
  gen->add_option("--report", args->report, "With --check: write the table to this file");
  gen->add_option("--tasks-dir", args->task_dir, "Task folder (default: the shipped tasks/)");
  auto shard = std::make_shared<std::string>();
  gen->add_option("--shard", *shard,
                  "Make only shard I of N of the episodes (I/N, I from 0), into "
                  "<out>/shard-I-of-N; `decobench merge --in <out>` joins the shards");
  gen->callback([args, shard, &exit_code, gen] {
    if (!shard->empty()) {
      if (args->check) {
        throw std::invalid_argument(
            "--shard with --check: a check judges every episode in one "
            "process and prints one table; drop --shard");
      }
      args->shard = parallel::ParseShard(*shard);
      args->out_dir /= args->shard.FolderName();
    }
    // --workers and --shard change how fast, not what: they are left out so that datasets are
    // identical.
    args->command_line = GivenCommandLine(
        "generate", *gen, {"--workers", "--shard", "--video", "--video-episodes"});
    // Provenance: what changes the episodes (not how many, which task, where, how fast); the
    // task folder stands for its files' content hashes.
    provenance::Config config =
        OptionsConfig(*gen, {"--workers", "--out", "--episodes", "--task", "--check", "--report",
                             "--tasks-dir", "--shard", "--video", "--video-episodes"});
    AddTaskFileHashes(config, LoadRegistry(*args));
    AddCodeVersion(config);
    args->provenance = config.dump();
    exit_code = RunGenerate(*args);
  });

  auto dir = std::make_shared<std::filesystem::path>();
  CLI::App* tasks = app.add_subcommand("tasks", "List every task: kind, suite, domain, variations, instruction");
  tasks->add_option("--tasks-dir", *dir, "Task folder (default: the shipped tasks/)");
  tasks->callback([dir, &exit_code] {
    auto registry = task::TaskRegistry::Load(dir->empty() ? std::filesystem::path(kTaskDir) : *dir);
    std::cout << fmt::format("{:<36} {:<13} {:<11} {:<9} {:>4}  {}\n", "task", "kind", "suite",
                             "domain", "vars", "instruction (first variation)");
    for (const auto& t : registry.tasks()) {
      auto instructions = t.num_variations() > 0 ? t.Instructions(0) : std::vector<std::string>{};
      std::cout << fmt::format("{:<36} {:<13} {:<11} {:<9} {:>4}  {}\n", t.id,
                               task::TaskKindName(t.kind), t.suite.empty() ? "-" : t.suite,
                               t.domain, t.num_variations(),
                               instructions.empty() ? "" : instructions[0]);
    }
    exit_code = 0;
  });
}

}  // namespace decobench::cli
