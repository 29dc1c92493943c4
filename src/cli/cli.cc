#include <decobench/cli/cli.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <exception>
#include <iostream>

namespace decobench::cli {

int Run(int argc, char** argv) {
  CLI::App app{"DeCoBench: compositional long-horizon manipulation benchmark on MuJoCo"};
  app.require_subcommand(1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return 0;
}

}  // namespace decobench::cli
