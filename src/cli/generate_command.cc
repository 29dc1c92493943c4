#include <decobench/cli/generate_command.h>
#include <decobench/config.h>
#include <decobench/dataset/dataset_writer.h>
#include <decobench/demo/generator.h>

#include <fmt/format.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

namespace decobench::cli {
namespace {

using Clock = std::chrono::steady_clock;

task::TaskRegistry LoadRegistry(const GenerateArgs& args) {
  return task::TaskRegistry::Load(args.task_dir.empty() ? std::filesystem::path(kTaskDir) : args.task_dir);
}

demo::GeneratorOptions Options(const GenerateArgs& args) {
  demo::GeneratorOptions o;
  o.recorder.rate_hz = args.rate_hz;
  o.recorder.images = demo::ParseImageMode(args.images);
  o.recorder.cameras = render::RlbenchCameras(args.width, args.height);
  o.record = !args.check;
  return o;
}

// One table row per task (and per variation in --check).
struct Tally {
  int ok = 0, total = 0;
  double wall = 0, sim = 0;
  std::map<std::string, int> failures;  // first words of the failure reason
};

void AtomicWrite(const std::filesystem::path& path, const std::string& text) {
  if (!path.parent_path().empty()) std::filesystem::create_directories(path.parent_path());
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  std::ofstream(tmp) << text;
  std::filesystem::rename(tmp, path);
}

int RunCheck(const GenerateArgs& args, const task::TaskRegistry& registry,
             const std::vector<std::string>& ids) {
  std::string md = fmt::format(
      "# Scripted demonstration success\n\nProduced by `{}`.\nEach variation runs {} seeded "
      "episodes; success is judged by the task's own predicates on the final state.\n\n"
      "| task | kind | variation | success | rate | mean sim s | mean wall s | failures |\n"
      "|---|---|---|---|---|---|---|---|\n",
      args.command_line, args.episodes);
  int all_ok = 0, all_total = 0;
  for (const std::string& id : ids) {
    const task::TaskSpec& spec = registry.Get(id);
    demo::DemoGenerator gen(registry, spec, Options(args));
    for (int v = 0; v < spec.num_variations(); ++v) {
      Tally t;
      for (int e = 0; e < args.episodes; ++e) {
        // Episode index k = e * V + v has variation v (see demo::PlanEpisode).
        const int k = e * spec.num_variations() + v;
        demo::EpisodeOutcome o = gen.Run(k, args.seed, nullptr);
        ++t.total;
        t.ok += o.success;
        t.wall += o.wall_seconds;
        t.sim += o.sim_seconds;
        if (!o.success) {
          ++t.failures[o.failure.substr(0, 60)];
          std::cerr << fmt::format("\n  episode {} failed: {}\n", k, o.failure);
        }
        std::cerr << fmt::format("\r{} [{}] {}/{} ok {}   ", id, spec.variations[v].name, e + 1,
                                 args.episodes, t.ok);
      }
      std::string failures;
      for (const auto& [why, n] : t.failures) failures += fmt::format("{}× {}; ", n, why);
      md += fmt::format("| {} | {} | {} | {}/{} | {:.0f}% | {:.1f} | {:.2f} | {} |\n", id,
                        task::TaskKindName(spec.kind), spec.variations[v].name, t.ok, t.total,
                        100.0 * t.ok / t.total, t.sim / t.total, t.wall / t.total, failures);
      all_ok += t.ok;
      all_total += t.total;
      std::cerr << "\n";
    }
  }
  md += fmt::format("\nOverall: {}/{} ({:.1f}%).\n", all_ok, all_total,
                    all_total ? 100.0 * all_ok / all_total : 0.0);
  std::cout << md;
  if (!args.report.empty()) AtomicWrite(args.report, md);
  return 0;
}

int RunDatasets(const GenerateArgs& args, const task::TaskRegistry& registry,
                const std::vector<std::string>& ids) {
  int failed = 0;
  for (const std::string& id : ids) {
    const task::TaskSpec& spec = registry.Get(id);
    demo::DemoGenerator gen(registry, spec, Options(args));
    dataset::DatasetWriter writer(args.out_dir, gen.Info(args.command_line));
    const auto t0 = Clock::now();
    int made = 0, skipped = 0, ok = 0;
    for (int k = 0; k < args.episodes; ++k) {
      if (writer.IsFinished(k)) {
        ++skipped;
        continue;
      }
      dataset::Episode episode;
      demo::EpisodeOutcome o = gen.Run(k, args.seed, &episode);
      writer.WriteEpisode(episode);
      ++made;
      ok += o.success;
      if (!o.success) std::cerr << fmt::format("\n  episode {} failed: {}\n", k, o.failure);
      const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
      std::cerr << fmt::format("\r{}: episode {}/{} ({} new, {} resumed, {} ok) {:.1f} s/episode   ",
                               id, k + 1, args.episodes, made, skipped, ok, elapsed / made);
    }
    std::cerr << "\n";
    std::filesystem::path file = writer.Finalize();
    std::cout << fmt::format("{}: {} episodes in {} ({} generated now, {} resumed, {} failed)\n",
                             id, args.episodes, file.string(), made, skipped, made - ok);
    failed += made - ok;
  }
  // Failed demonstrations are kept (success=false, with the reason) and reported above; the run
  // itself succeeded.
  if (failed > 0) std::cout << fmt::format("{} demonstration(s) failed; see the lines above\n", failed);
  return 0;
}

}  // namespace

std::vector<std::string> ResolveTasks(const std::vector<std::string>& names,
                                      const std::vector<std::string>& known_ids,
                                      const std::vector<std::string>& known_kinds) {
  std::vector<std::string> out;
  for (const std::string& name : names) {
    bool matched = false;
    for (size_t i = 0; i < known_ids.size(); ++i) {
      if (name == known_ids[i] || name == "all" || name == known_kinds[i]) {
        out.push_back(known_ids[i]);
        matched = true;
      }
    }
    if (!matched) {
      std::string known;
      for (const auto& id : known_ids) known += " " + id;
      throw std::invalid_argument(fmt::format(
          "--task '{}': no such task or kind (kinds: all atomic source long_horizon; tasks:{})",
          name, known));
    }
  }
  return out;
}

int RunGenerate(const GenerateArgs& args) {
  task::TaskRegistry registry = LoadRegistry(args);
  std::vector<std::string> ids, kinds;
  for (const auto& t : registry.tasks()) {
    ids.push_back(t.id);
    kinds.push_back(task::TaskKindName(t.kind));
  }
  std::vector<std::string> selected = ResolveTasks(args.tasks, ids, kinds);
  demo::ParseImageMode(args.images);  // fail before any work on a bad value
  return args.check ? RunCheck(args, registry, selected) : RunDatasets(args, registry, selected);
}

void AddGenerateCommands(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<GenerateArgs>();
  CLI::App* gen = app.add_subcommand("generate", "Generate scripted demonstrations (HDF5), resumable");
  gen->add_option("--task", args->tasks, "Task ids or kinds (atomic, source, long_horizon, all)")
      ->required()->delimiter(',');
  gen->add_option("--episodes", args->episodes, "Episodes per task (per variation with --check)")
      ->check(CLI::PositiveNumber);
  gen->add_option("--seed", args->seed, "Seed: episode k of a seed is always the same");
  gen->add_option("--out", args->out_dir, "Output directory for <task>.hdf5");
  gen->add_option("--images", args->images, "Images to record: all, keyframes or none");
  gen->add_option("--width", args->width, "Image width")->check(CLI::PositiveNumber);
  gen->add_option("--height", args->height, "Image height")->check(CLI::PositiveNumber);
  gen->add_option("--rate", args->rate_hz, "Recording rate in Hz")->check(CLI::PositiveNumber);
  gen->add_flag("--check", args->check, "Only run and judge; print a success-rate table");
  gen->add_option("--report", args->report, "With --check: write the table to this file");
  gen->add_option("--tasks-dir", args->task_dir, "Task folder (default: the shipped tasks/)");
  gen->callback([args, &exit_code, &app] {
    args->command_line = "decobench generate";
    for (const auto& o : app.get_subcommand("generate")->get_options()) {
      if (o->count() > 0 && o->get_name() != "--help") {
        args->command_line += " " + o->get_name();
        if (o->get_expected_max() > 0) {
          std::string joined;
          for (const auto& r : o->results()) joined += (joined.empty() ? "" : ",") + r;
          args->command_line += " " + joined;
        }
      }
    }
    exit_code = RunGenerate(*args);
  });

  auto dir = std::make_shared<std::filesystem::path>();
  CLI::App* tasks = app.add_subcommand("tasks", "List every task: domain, variations, instruction");
  tasks->add_option("--tasks-dir", *dir, "Task folder (default: the shipped tasks/)");
  tasks->callback([dir, &exit_code] {
    auto registry = task::TaskRegistry::Load(dir->empty() ? std::filesystem::path(kTaskDir) : *dir);
    std::cout << fmt::format("{:<28} {:<13} {:<9} {:>4}  {}\n", "task", "kind", "domain", "vars",
                             "instruction (first variation)");
    for (const auto& t : registry.tasks()) {
      auto instructions = t.num_variations() > 0 ? t.Instructions(0) : std::vector<std::string>{};
      std::cout << fmt::format("{:<28} {:<13} {:<9} {:>4}  {}\n", t.id, task::TaskKindName(t.kind),
                               t.domain, t.num_variations(), instructions.empty() ? "" : instructions[0]);
    }
    exit_code = 0;
  });
}

}  // namespace decobench::cli
