#include <decobench/cli/bounded_option.h>
#include <decobench/cli/decompose_command.h>
#include <decobench/config.h>
#include <decobench/decompose/decomposer.h>

#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <memory>

namespace decobench::cli {

namespace {

// The subcommand's command line as given (option names and values), for created_by.
std::string CommandLine(const std::string& name, CLI::App* sub) {
  std::string line = "decobench " + name;
  for (const auto& o : sub->get_options()) {
    if (o->count() == 0 || o->get_name() == "--help") continue;
    line += " " + o->get_name();
    if (o->get_expected_max() > 0) {
      std::string joined;
      for (const auto& r : o->results()) joined += (joined.empty() ? "" : ",") + r;
      line += " " + joined;
    }
  }
  return line;
}

}  // namespace

int RunDecompose(const DecomposeArgs& args) {
  const task::TaskRegistry registry =
      task::TaskRegistry::Load(args.task_dir.empty() ? std::filesystem::path(kTaskDir) : args.task_dir);
  decompose::DecomposeOptions options;
  options.granularity = decompose::ParseGranularity(args.granularity);
  options.keyframes.stop_velocity = args.stop_velocity;
  options.keyframes.stop_buffer = args.stop_buffer;
  options.keyframes.min_gripper_run = args.min_gripper_run;
  options.render_missing_images = !args.no_render;
  options.created_by = args.command_line;
  const auto inputs = decompose::ListInputs(args.in);
  const decompose::DecomposeReport report = decompose::Decompose(inputs, args.out_dir, registry, options);
  std::string md = fmt::format("Produced by `{}`.\n\n", args.command_line) + report.ToMarkdown();
  md += fmt::format("\nInstruction library: {}\n", report.library.string());
  std::cout << md;
  if (!args.report.empty()) {
    if (!args.report.parent_path().empty()) std::filesystem::create_directories(args.report.parent_path());
    std::ofstream(args.report) << md;
  }
  const int left_out = report.NumSegments() - report.NumValidSegments() + report.NumRejectedEpisodes();
  if (left_out > 0) {
    std::cerr << fmt::format(
        "decobench decompose: {} of {} segments and {} episodes left out (listed above)\n",
        report.NumSegments() - report.NumValidSegments(), report.NumSegments(), report.NumRejectedEpisodes());
  }
  return args.strict && left_out > 0 ? 1 : 0;
}

void AddDecomposeCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<DecomposeArgs>();
  CLI::App* sub = app.add_subcommand(
      "decompose", "Split source demonstrations into checked atomic datasets and an instruction library");
  sub->add_option("--in", args->in, "Demonstration folders (every *.hdf5 in them) or files")
      ->required()
      ->delimiter(',');
  sub->add_option("--out", args->out_dir, "Output folder for <atomic task>.hdf5 and instruction_library.json")
      ->required();
  sub->add_option("--granularity", args->granularity, "full (open-closed-open) or half (one gripper change)")
      ->check(CLI::IsMember({"full", "half"}));
  sub->add_option("--tasks-dir", args->task_dir, "Task folder (default: the shipped tasks/)");
  sub->add_option("--report", args->report, "Also write the Markdown summary to this file");
  AddBounded(sub, "--stop-velocity", args->stop_velocity,
             "Keyframe rule: joint speed counted as stopped", {1e-6, 10, false, "rad/s"});
  AddBounded(sub, "--stop-buffer", args->stop_buffer,
             "Keyframe rule: frames between two stop keyframes", {0, 1000, true, "frames"});
  AddBounded(sub, "--min-gripper-run", args->min_gripper_run,
             "Gripper states lasting fewer frames are flicker (0 keeps every change)",
             {0, 1000, true, "frames"});
  sub->add_flag("--no-render", args->no_render,
                "Do not render images at discovered keyframes that a keyframes-only source lacks");
  sub->add_flag("--strict", args->strict, "Exit 1 when any episode or segment is left out");
  sub->callback([args, sub, &exit_code] {
    args->command_line = CommandLine("decompose", sub);
    exit_code = RunDecompose(*args);
  });
}

}  // namespace decobench::cli
