// The `decobench` command-line program: argument parsing and subcommand dispatch.
#pragma once

namespace decobench::cli {

// Runs the CLI with the process arguments; returns the process exit code (0 = success).
// Every error is reported on stderr with what to fix; nothing here calls exit().
int Run(int argc, char** argv);

}  // namespace decobench::cli
