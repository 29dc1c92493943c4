#include <decobench/cli/cli.h>
#include <decobench/cli/decompose_command.h>
#include <decobench/cli/eval_command.h>
#include <decobench/cli/export_command.h>
#include <decobench/cli/generate_command.h>
#include <decobench/cli/merge_command.h>
#include <decobench/cli/plan_command.h>
#include <decobench/cli/render_command.h>
#include <decobench/cli/replay_command.h>
#include <decobench/cli/train_command.h>
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>

namespace decobench::cli {

int Run(int argc, char** argv) {
  CLI::App app{"DeCoBench: compositional long-horizon manipulation benchmark on MuJoCo"};
  app.require_subcommand(1);
  int exit_code = 0;
  AddRenderCommand(app, exit_code);
  AddGenerateCommands(app, exit_code);
  AddDecomposeCommand(app, exit_code);
  AddReplayCommand(app, exit_code);
  AddEvalCommand(app, exit_code);
  AddMergeCommand(app, exit_code);
  AddTrainCommand(app, exit_code);
  AddPlanCommand(app, exit_code);
  AddExportCommand(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    // Subcommand callbacks run inside parse(); their errors end here with a clear message.
    std::cerr << "decobench: error: " << e.what() << "\n";
    return 1;
  }
  return exit_code;
}

}  // namespace decobench::cli
