#include <decobench/cli/bounded_option.h>
#include <decobench/cli/export_command.h>
#include <decobench/config.h>
#include <decobench/export/rlbench_export.h>
#include <decobench/task/task_spec.h>
#include <fmt/format.h>

#include <chrono>
#include <iostream>
#include <memory>
#include <stdexcept>

namespace decobench::cli {

int RunExport(const ExportArgs& args) {
  if (args.format != "rlbench") {
    throw std::invalid_argument(
        fmt::format("export: unknown --format '{}'; the formats are: rlbench", args.format));
  }
  exporter::RlbenchExportOptions options;
  options.inputs = args.inputs;
  options.out_dir = args.out_dir;
  options.png_level = args.png_level;
  options.all_variations = args.variations == "all";
  const task::TaskRegistry registry = task::TaskRegistry::Load(
      args.task_dir.empty() ? std::filesystem::path(kTaskDir) : args.task_dir);
  options.registry = &registry;
  const auto t0 = std::chrono::steady_clock::now();
  const exporter::RlbenchExportSummary s = exporter::ExportRlbench(
      options, [](const std::string& line) { std::cout << "export: " << line << std::endl; });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << fmt::format(
      "export: {} tasks, {} variations, {} episodes, {} frames, {:.1f} MB in {:.1f} s -> {}\n",
      s.tasks, s.variations, s.episodes, s.frames, s.bytes / 1e6, seconds, args.out_dir.string());
  if (s.skipped_unsuccessful > 0) {
    std::cout << fmt::format(
        "export: {} unsuccessful episodes left out (RLBench keeps successful demonstrations "
        "only)\n",
        s.skipped_unsuccessful);
  }
  return 0;
}

void AddExportCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* sub = app.add_subcommand(
      "export", "Export HDF5 datasets into another layout (--format rlbench: RLBench's folders)");
  sub->add_option("--format", args->format, "Output layout: rlbench")->required();
  sub->add_option("--in", args->inputs,
                  "Dataset files or folders of <task>.hdf5 (generate or decompose output)")
      ->required();
  sub->add_option("--out", args->out_dir, "Export folder (must not exist, or be empty)")
      ->required();
  AddBounded(sub, "--png-level", args->png_level,
             "zlib level of the PNGs (6 = PIL's default, as RLBench saves)", {0, 9, true, ""});
  sub->add_option("--variations", args->variations,
                  "separate: <task>/variation<N>/episodes (RLBench's generator); all: "
                  "<task>/all_variations/episodes (PerAct's pre-generated data, read by RVT-2)")
      ->check(CLI::IsMember({"separate", "all"}));
  sub->add_option("--tasks-dir", args->task_dir,
                  "Task folder whose instructions describe the variations (default: the shipped "
                  "tasks/)");
  sub->callback([args, &exit_code] { exit_code = RunExport(*args); });
}

}  // namespace decobench::cli
