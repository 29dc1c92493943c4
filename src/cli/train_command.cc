#include <decobench/cli/bounded_option.h>
#include <decobench/cli/train_command.h>
#include <decobench/learn/trainer.h>

#include <fmt/format.h>

#include <chrono>
#include <iostream>
#include <memory>

namespace decobench::cli {

int RunTrain(const TrainArgs& args) {
  learn::TrainOptions options;
  options.tasks = args.tasks;
  options.max_episodes = args.max_episodes;
  options.created_by = args.command_line;
  const auto t0 = std::chrono::steady_clock::now();
  const learn::LearnedModel model = learn::Train(args.data_dir, options, [](const std::string& line) {
    std::cout << "train: " << line << std::endl;
  });
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!args.out.parent_path().empty()) std::filesystem::create_directories(args.out.parent_path());
  learn::SaveModel(model, args.out);
  int instructions = 0, episodes = 0, steps = 0;
  for (const learn::SkillModel& s : model.skills) {
    instructions += static_cast<int>(s.instructions.size());
    episodes += s.episodes;
    steps += static_cast<int>(s.steps.size());
  }
  std::cout << learn::DescribeModel(model);
  std::cout << fmt::format(
      "train: {} skills, {} instructions, {} episodes, {} keyframe steps in {:.1f} s -> {}\n",
      model.skills.size(), instructions, episodes, steps, seconds, args.out.string());
  return 0;
}

void AddTrainCommand(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<TrainArgs>();
  CLI::App* sub = app.add_subcommand(
      "train", "Train the learned reference policy on atomic datasets (decobench decompose)");
  sub->add_option("--data", args->data_dir, "Folder of atomic datasets (<task>.hdf5)")->required();
  sub->add_option("--out", args->out, "Model file to write (JSON)")->required();
  sub->add_option("--tasks", args->tasks, "Datasets to train on (default: every one)")
      ->delimiter(',');
  AddBounded(sub, "--max-episodes", args->max_episodes, "Episodes per dataset (0: all)",
             {0, 100000, true, "episodes"});
  sub->callback([args, sub, &exit_code] {
    std::string line = "decobench train";
    for (const auto& o : sub->get_options()) {
      if (o->count() == 0 || o->get_name() == "--help") continue;
      std::string joined;
      for (const auto& r : o->results()) joined += (joined.empty() ? "" : ",") + r;
      line += " " + o->get_name() + " " + joined;
    }
    args->command_line = line;
    exit_code = RunTrain(*args);
  });
}

}  // namespace decobench::cli
