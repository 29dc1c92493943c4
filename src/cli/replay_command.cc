#include <decobench/cli/bounded_option.h>
#include <decobench/cli/replay_command.h>
#include <decobench/config.h>
#include <decobench/decompose/replay.h>

#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <memory>

namespace decobench::cli {

int RunReplay(const ReplayArgs& args) {
  const task::TaskRegistry registry =
      task::TaskRegistry::Load(args.task_dir.empty() ? std::filesystem::path(kTaskDir) : args.task_dir);
  decompose::ReplayOptions options;
  options.max_episodes = args.episodes;
  options.video_dir = args.video_dir;
  options.video_episodes = args.video_episodes;
  if (!options.video_dir.empty()) render::RequireFfmpeg();  // named before any work
  const auto files = decompose::ListAtomicDatasets(args.in_dir, args.task);
  int n = 0;
  const decompose::ReplayReport report =
      decompose::ReplayDatasets(files, registry, options, [&](const decompose::ReplayOutcome& o) {
        ++n;
        std::cerr << fmt::format("{} episode {}: {}{}\n", o.task, o.episode, o.success ? "ok" : "FAILED ",
                                 o.success ? "" : o.failure);
      });
  const std::string md = report.ToMarkdown(args.command_line);
  std::cout << md;
  if (!args.report.empty()) {
    if (!args.report.parent_path().empty()) std::filesystem::create_directories(args.report.parent_path());
    std::ofstream(args.report) << md;
  }
  return 0;
}

void AddReplayCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ReplayArgs>();
  CLI::App* sub = app.add_subcommand(
      "replay", "Re-execute atomic episodes from their recorded start states; success per atomic task");
  sub->add_option("--in", args->in_dir, "Folder of atomic datasets (the output of decompose)")->required();
  sub->add_option("--task", args->task, "Only this atomic dataset (file stem)");
  AddBounded(sub, "--episodes", args->episodes, "At most this many episodes per dataset",
             {1, 100000, true, "episodes"});
  sub->add_option("--report", args->report, "Also write the Markdown table to this file");
  sub->add_option("--video", args->video_dir,
                  "Write an MP4 (four cameras, instruction, skill, keyframe, verdict; needs "
                  "ffmpeg) of the first --video-episodes episodes of each dataset here: "
                  "<dir>/<dataset>/ep<K>.mp4");
  AddBounded(sub, "--video-episodes", args->video_episodes,
             "With --video: the first N episodes of each dataset (default 1)",
             {0, 100000, true, "episodes"});
  sub->add_option("--tasks-dir", args->task_dir, "Task folder (default: the shipped tasks/)");
  sub->callback([args, sub, &exit_code] {
    args->command_line = "decobench replay";
    for (const auto& o : sub->get_options()) {
      if (o->count() == 0 || o->get_name() == "--help") continue;
      args->command_line += " " + o->get_name();
      for (const auto& r : o->results()) args->command_line += " " + r;
    }
    exit_code = RunReplay(*args);
  });
}

}  // namespace decobench::cli
